"""The CCTV evaluation against a real qstrrd: a car on a lane under two ceiling cameras is seen
under each for the time its length overlaps the camera's footprint, blind between and around;
as a Gantt chart and SVG from the command line."""

import datetime
import math
import xml.etree.ElementTree as ET

import grpc
import pytest

import qstrr

T0 = datetime.datetime(2026, 12, 12, 2, 0, 0)
DOWN = (math.cos(math.pi / 4), 0.0, math.sin(math.pi / 4), 0.0)  # +x turned to -z (about y)
W = 3 * math.tan(math.pi / 6)  # the footprint's half-length on the floor


def at(seconds):
    return T0 + datetime.timedelta(seconds=seconds)


@pytest.fixture
def lane(kb):
    """Cameras 3 m up at x = -10 and x = 10 looking down (60 degree fields of view, far plane on
    the floor); a 4 x 2 m car driving from x = -20 to 20 at 10 m/s, sampled every second."""
    earlier = T0 - datetime.timedelta(days=1)
    for name, x in (("cam-west", -10), ("cam-east", 10)):
        kb.create_entity("CameraRangeSpace", id=name, valid_time=earlier,
                         shape=qstrr.frustum(math.pi / 3, math.pi / 3, 0.5, 3, apex=(x, 0, 3),
                                             orientation=DOWN))
    kb.create_entity("Car", id="car", shape=qstrr.box((-2, -1, 0), (2, 1, 1.5)), valid_time=earlier)
    kb.append_poses([qstrr.PoseSample("car", at(s), (-20 + 10 * s, 0, 0)) for s in range(5)])
    return kb


def seconds(t):
    return (t.ns - qstrr.to_ns(T0)) / 1e9


def test_visible_spans_and_blind_spots(lane):
    cov = lane.coverage("car", T0, at(4))
    assert set(cov.visible) == {"cam-west", "cam-east"}
    ((b, e),) = cov.visible["cam-west"]
    assert seconds(b) == pytest.approx((10 - W - 2) / 10, abs=1e-3)
    assert seconds(e) == pytest.approx((10 + W + 2) / 10, abs=1e-3)
    ((b, e),) = cov.visible["cam-east"]
    assert seconds(b) == pytest.approx((30 - W - 2) / 10, abs=1e-3)
    blind = [(seconds(b), seconds(e)) for b, e in cov.blind]
    assert len(blind) == 3 and blind[0][0] == 0 and blind[2][1] == 4
    assert blind[1] == pytest.approx(((10 + W + 2) / 10, (30 - W - 2) / 10), abs=1e-3)
    # One camera only: blind wherever it does not see.
    only = lane.coverage("car", T0, at(4), range_spaces=["cam-east"])
    assert list(only.visible) == ["cam-east"] and len(only.blind) == 2


def test_bad_requests(lane):
    with pytest.raises(qstrr.QstrrError) as e:
        lane.coverage("car", at(4), T0)
    assert e.value.code == grpc.StatusCode.INVALID_ARGUMENT and "window" in e.value.message
    with pytest.raises(qstrr.QstrrError) as e:
        lane.coverage("car", T0, at(4), range_spaces=["ghost"])
    assert e.value.code == grpc.StatusCode.NOT_FOUND and "range_space_ids[0]" in e.value.message
    lane.create_entity("Person", id="nobody-shaped", valid_time=T0 - datetime.timedelta(days=1))
    with pytest.raises(qstrr.QstrrError) as e:
        lane.coverage("nobody-shaped", T0, at(4))
    assert e.value.code == grpc.StatusCode.INVALID_ARGUMENT and "no shape" in e.value.message


def test_the_gantt_chart_and_svg(lane, qstrrd, qstrr_bin, tmp_path):
    from test_cli import Cli

    cli = Cli(qstrr_bin, qstrrd.address)
    svg = tmp_path / "coverage.svg"
    out = cli.out("coverage", "car", "--from", "2026-12-12T02:00:00Z", "--to",
                  "2026-12-12T02:00:04Z", "--width", "40", "--svg", str(svg))
    lines = out.splitlines()
    assert lines[0].startswith("coverage of car from 2026-12-12T02:00:00Z")
    rows = {line.split()[0]: line for line in lines[1:4]}
    assert set(rows) == {"cam-west", "cam-east", "blind"}
    bar = rows["cam-west"].split("|")[1]
    assert len(bar) == 40 and "\u2588" in bar[:16] and "\u2588" not in bar[20:]
    assert rows["blind"].split("|")[1].startswith("\u2588")
    root = ET.parse(svg).getroot()
    assert root.tag.endswith("svg")
    assert len([r for r in root.iter() if r.tag.endswith("rect")]) >= 3 + 4  # rows and spans
    assert "window" in cli.error("coverage", "car", "--from", "2026-12-12T02:00:04Z", "--to",
                                 "2026-12-12T02:00:00Z")


def test_blind_spots_only_within_the_area_watched(lane, qstrrd, qstrr_bin):
    """The lane's garage begins at x = 0: the car is in it once its front passes there (1.8 s).
    Before, unseen on the ramp, it is not a blind spot; from Python, the CLI and a bad request."""
    from test_cli import Cli

    lane.create_entity("Garage", id="garage", shape=qstrr.box((0, -5, 0), (30, 5, 3)),
                       valid_time=T0 - datetime.timedelta(days=1))
    cov = lane.coverage("car", T0, at(4), area="garage")
    assert [(seconds(b), seconds(e)) for b, e in cov.in_area] == [
        pytest.approx((1.8, 4), abs=1e-3)]
    blind = [(seconds(b), seconds(e)) for b, e in cov.blind]
    assert blind == [pytest.approx((1.8, (30 - W - 2) / 10), abs=1e-3),
                     pytest.approx(((30 + W + 2) / 10, 4), abs=1e-3)]
    assert cov.visible == lane.coverage("car", T0, at(4)).visible  # what is seen is the same
    out = Cli(qstrr_bin, qstrrd.address).out(
        "coverage", "car", "--from", "2026-12-12T02:00:00Z", "--to", "2026-12-12T02:00:04Z",
        "--area", "garage")
    spans = [line.split() for line in out.splitlines() if line.startswith("blind ") and ".." in line]
    assert [(s[1], s[4]) for s in spans] == [("1.800", "2.627"), ("3.373", "4.000")], out
    with pytest.raises(qstrr.QstrrError) as e:
        lane.coverage("car", T0, at(4), area="hangar")
    assert e.value.code == grpc.StatusCode.NOT_FOUND and "area_id" in e.value.message
    lane.create_entity("Building", id="depot", valid_time=T0 - datetime.timedelta(days=1))
    lane.create_entity("Garage", id="depot-garage", building="depot",
                       shape=qstrr.box((0, -5, 0), (30, 5, 3)),
                       valid_time=T0 - datetime.timedelta(days=1))
    with pytest.raises(qstrr.QstrrError) as e:
        lane.coverage("car", T0, at(4), area="depot-garage")
    assert e.value.code == grpc.StatusCode.INVALID_ARGUMENT and "building 'depot'" in e.value.message


def test_dori_levels_cut_each_camera_at_its_pixel_density(kb, qstrrd, qstrr_bin):
    """A camera 1 m up looking down a corridor (+x): 60 degree lens, 1000 x 600 px, so a level of
    L px/m holds up to 1000 / (2 L tan 30) m: 34.6 m detection, 14.0 m observation, 6.9 m
    recognition, 3.5 m identification. A car drives away from it, its back from x = 3 m at
    10 m/s: seen at a level while its back is nearer than that depth."""
    from test_cli import Cli

    earlier = T0 - datetime.timedelta(days=1)
    kb.create_entity("CameraRangeSpace", id="cam", valid_time=earlier,
                     shape=qstrr.frustum(math.pi / 3, math.radians(40), 0.5, 30, apex=(0, 0, 1),
                                         pixels=(1000, 600)))
    kb.create_entity("Car", id="car", shape=qstrr.box((-2, -1, 0), (2, 1, 1.5)), valid_time=earlier)
    kb.append_poses([qstrr.PoseSample("car", at(s), (5 + 10 * s, 0, 0)) for s in range(5)])
    k = 1000 / (2 * math.tan(math.pi / 6))
    for level, px in (("observation", 62), ("recognition", 125), ("identification", 250)):
        cov = kb.coverage("car", T0, at(4), level=level)
        ((b, e),) = cov.visible["cam"]
        assert seconds(b) == 0 and seconds(e) == pytest.approx((k / px - 3) / 10, abs=1e-3), level
    # Detection reaches past the far plane (30 m): the whole frustum, as without a level.
    assert kb.coverage("car", T0, at(4), level="detection").visible == \
        kb.coverage("car", T0, at(4)).visible
    out = Cli(qstrr_bin, qstrrd.address).out(
        "coverage", "car", "--from", "2026-12-12T02:00:00Z", "--to", "2026-12-12T02:00:04Z",
        "--level", "recognition")
    spans = [line.split() for line in out.splitlines() if line.startswith("cam ") and ".." in line]
    assert [(s[1], s[4]) for s in spans] == [("0.000", f"{(k / 125 - 3) / 10:.3f}")], out
    # A camera without its sensor's resolution has no DORI zones; a level that is not one.
    kb.create_entity("CameraRangeSpace", id="old-cam", valid_time=earlier,
                     shape=qstrr.frustum(math.pi / 3, math.radians(40), 0.5, 30, apex=(0, 5, 1)))
    with pytest.raises(qstrr.QstrrError) as e:
        kb.coverage("car", T0, at(4), level="recognition")
    assert e.value.code == grpc.StatusCode.INVALID_ARGUMENT
    assert "'old-cam'" in e.value.message and "sensor resolution" in e.value.message
    err = Cli(qstrr_bin, qstrrd.address).error(
        "coverage", "car", "--from", "2026-12-12T02:00:00Z", "--to", "2026-12-12T02:00:04Z",
        "--level", "identify", rc=2)
    assert "not a DORI level" in err, err
    with pytest.raises(qstrr.QstrrError) as e:
        kb.create_entity("CameraRangeSpace", id="bad-cam", valid_time=earlier,
                         shape=qstrr.frustum(1, 1, 0.5, 30, pixels=(1000, 0)))
    assert e.value.code == grpc.StatusCode.INVALID_ARGUMENT and "give both" in e.value.message


def test_occlusion_no_camera_sees_through_a_wall(kb, qstrrd, qstrr_bin):
    """A camera in an office looks at its wall (x = 5); a person walks along the corridor behind
    it (x = 7). Unoccluded, the camera 'sees' the person through the wall; with occlusion, only
    through the doorway, while the person crosses the part of the corridor it frames."""
    from test_cli import Cli

    earlier = T0 - datetime.timedelta(days=1)
    kb.create_entity("CameraRangeSpace", id="office-cam", valid_time=earlier,
                     shape=qstrr.frustum(math.pi / 2, math.pi / 3, 0.3, 10, apex=(2, 2, 1.5)))
    for name, lo, hi in (("wall-south", (5, -20, 0), (5.2, 1.5, 10)),
                         ("wall-north", (5, 2.5, 0), (5.2, 20, 10)),
                         ("lintel", (5, 1.5, 2.2), (5.2, 2.5, 10))):
        kb.create_entity("Wall", id=name, shape=qstrr.box(lo, hi), valid_time=earlier)
    kb.create_entity("Person", id="visitor", shape=qstrr.box((-0.25, -0.25, 0), (0.25, 0.25, 1.8)),
                     valid_time=earlier)
    kb.append_poses([qstrr.PoseSample("visitor", at(s), (7, -6 + s, 0)) for s in range(17)])
    end = at(16)
    through = kb.coverage("visitor", T0, end)
    ((b, e),) = through.visible["office-cam"]
    b, e = seconds(b), seconds(e)
    assert e - b > 8  # the whole frustum, through the wall
    occluded = kb.coverage("visitor", T0, end, occlusion=True)
    ((ob, oe),) = occluded.visible["office-cam"]
    ob, oe = seconds(ob), seconds(oe)
    # Through the 1 m doorway (y 1.5 to 2.5 at x = 5.2, the camera at y = 2): at x = 7 the view
    # is about 1.5 m wide around y = 2, and the person 0.5 m wide: seen for about 2 s around
    # t = 8 s (y = 2), a part of the unoccluded span.
    assert b <= ob and oe <= e
    assert 1 < oe - ob < 3 and ob < 8 < oe, (ob, oe)
    out = Cli(qstrr_bin, qstrrd.address).out(
        "coverage", "visitor", "--from", "2026-12-12T02:00:00Z", "--to", "2026-12-12T02:00:16Z",
        "--occlusion")
    spans = [line.split() for line in out.splitlines()
             if line.startswith("office-cam ") and ".." in line]
    assert len(spans) == 1 and abs(float(spans[0][1]) - ob) < 1e-3, out
    # The doorway closed: the camera sees no one in the corridor.
    kb.create_entity("Door", id="door", shape=qstrr.box((5, 1.5, 0), (5.2, 2.5, 2.2)),
                     valid_time=earlier)
    closed = kb.coverage("visitor", T0, end, occlusion=True)
    assert closed.visible["office-cam"] == [] and len(closed.blind) == 1
