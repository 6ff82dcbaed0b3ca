"""Floor coverage against a real qstrrd (issue 15): what the cameras see of a floor at a height,
past walls and pillars, at DORI levels; from the command line (tables, --json, the SVG plan) and
from Python. The numbers are computed by hand here; tests/floor_coverage_test.cc holds the raster
cross-check."""

import datetime
import math
import xml.etree.ElementTree as ET

import pytest

import qstrr
from test_cli import Cli

HOUSE = "/usr/share/assimp/models/IFC/AC14-FZK-Haus.ifc"
T0 = datetime.datetime(2026, 12, 12, 2, 0, 0, tzinfo=datetime.timezone.utc)
DOWN = (math.cos(math.pi / 4), 0.0, math.sin(math.pi / 4), 0.0)  # +x turned to -z (about y)
SVG = "{http://www.w3.org/2000/svg}"


@pytest.fixture
def cli(qstrrd, qstrr_bin):
    return Cli(qstrr_bin, qstrrd.address)


def yaw_pitch(yaw_deg, pitch_deg):
    """The quaternion (w, x, y, z) of a camera looking along yaw, pitched down (about its y)."""
    cy, sy = math.cos(math.radians(yaw_deg) / 2), math.sin(math.radians(yaw_deg) / 2)
    cp, sp = math.cos(math.radians(pitch_deg) / 2), math.sin(math.radians(pitch_deg) / 2)
    return (cy * cp, -sy * sp, cy * sp, sy * cp)


@pytest.fixture
def room(kb):
    """A 20 x 20 m room, a pillar beside the foot of a camera 3 m up that looks straight down with
    120 degree fields of view and 1280 x 1280 pixels: at 1 m it sees a square of 48 m^2, less the
    wedge of 5.5 m^2 the pillar hides (tests/floor_coverage_test.cc computes it)."""
    kb.create_entity("Room", id="room", shape=qstrr.box((0, 0, 0), (20, 20, 3)), valid_time=T0)
    kb.create_entity("Pillar", id="pillar", shape=qstrr.box((11, 9.5, 0), (12, 10.5, 3)),
                     valid_time=T0)
    kb.create_entity("CameraRangeSpace", id="cam", valid_time=T0,
                     shape=qstrr.frustum(math.radians(120), math.radians(120), 0.1, 10,
                                         apex=(10, 10, 3), orientation=DOWN, pixels=(1280, 1280)))
    return kb


def test_the_floor_a_camera_sees_past_a_pillar(room):
    at = T0 + datetime.timedelta(seconds=1)
    cov = room.floor_coverage("room", valid_time=at)
    assert cov.z == pytest.approx(1.0)
    assert cov.floor_area == pytest.approx(399)  # the pillar's section is no floor
    assert [c.range_space for c in cov.cameras] == ["cam"]
    assert cov.cameras[0].area == pytest.approx(42.5)
    assert cov.cameras[0].center == pytest.approx((10, 10, 3))
    assert cov.seen_area == pytest.approx(42.5)
    assert cov.blind_area == pytest.approx(399 - 42.5)
    assert cov.seen_fraction == pytest.approx(42.5 / 399)
    assert cov.redundant_area == pytest.approx(0)
    assert cov.parts == {("cam",): pytest.approx(42.5)}
    (part,) = cov.part_regions[("cam",)]  # one polygon: the square less the wedge
    assert len(part) == 1 and len(part[0]) >= 5, part
    assert [(r.id, r.area, r.seen_area) for r in cov.rooms] == [
        ("room", pytest.approx(399), pytest.approx(42.5))]
    assert list(cov.obstacles) == ["pillar"]
    # The polygons: the blind floor is the room less the square, with the wedge back in it.
    (outer, *holes), = cov.blind
    assert len(holes) == 1, cov.blind

    assert room.floor_coverage("room", valid_time=at, occlusion=False).seen_area == \
        pytest.approx(47)
    assert room.floor_coverage("room", valid_time=at, level="recognition").seen_area == \
        pytest.approx(42.5)
    assert room.floor_coverage("room", valid_time=at, level="identification").seen_area == 0
    # At 2 m the plane is 1 m under the camera: the square is a quarter, 12 m^2, and the wedge
    # from x = 11 to 10 + tan 60 holds (3 - 1) / 2 = 1 m^2.
    assert room.floor_coverage("room", height=2.0, valid_time=at).seen_area == \
        pytest.approx(12 - 1)


def test_what_the_cameras_saw_at_a_valid_time(room):
    """The camera turned away later: the floor it saw before stays as it was."""
    later = T0 + datetime.timedelta(hours=1)
    room.update_entity("cam", valid_time=later,
                       shape=qstrr.frustum(math.radians(60), math.radians(60), 0.1, 10,
                                           apex=(10, 10, 3), orientation=DOWN))
    before = room.floor_coverage("room", valid_time=T0 + datetime.timedelta(seconds=1))
    after = room.floor_coverage("room", valid_time=later + datetime.timedelta(seconds=1))
    assert before.seen_area == pytest.approx(42.5)
    # 60 degrees: a square of side 2 * 2 tan 30 = 2.309 m, to x = 10 + 2 tan 30 = 11.155, so
    # the pillar at x = 11 still hides the wedge's first (4 tan^2 30 - 1) / 2 m^2.
    h = 2 * math.tan(math.pi / 6)
    assert after.seen_area == pytest.approx((2 * h) ** 2 - (h * h - 1) / 2)


def test_bad_floor_coverage_requests_say_what_is_wrong(room):
    at = T0 + datetime.timedelta(seconds=1)
    with pytest.raises(qstrr.QstrrError) as e:
        room.floor_coverage("nowhere", valid_time=at)
    assert e.value.code.name == "NOT_FOUND" and "region_id" in str(e.value)
    with pytest.raises(qstrr.QstrrError) as e:
        room.floor_coverage("room", height=3.5, valid_time=at)
    assert e.value.code.name == "INVALID_ARGUMENT"
    assert "height: 3.5 m is not within 'room'" in str(e.value)
    with pytest.raises(qstrr.QstrrError) as e:
        room.floor_coverage("room", range_spaces=["pillar"], valid_time=at)
    assert "range_space_ids[0]: 'pillar' is not a camera's frustum" in str(e.value)
    room.create_entity("Building", id="elsewhere", valid_time=T0)
    room.create_entity("CameraRangeSpace", id="far-cam", building="elsewhere", valid_time=T0,
                       shape=qstrr.frustum(1, 1, 0.1, 5, apex=(0, 0, 3), orientation=DOWN))
    with pytest.raises(qstrr.QstrrError) as e:
        room.floor_coverage("room", range_spaces=["far-cam"], valid_time=at)
    assert "range_space_ids[0]: 'far-cam' is in elsewhere" in str(e.value)
    with pytest.raises(qstrr.QstrrError) as e:
        room.floor_coverage("room", range_spaces=["far-cam"], level="detection", valid_time=at)
    assert "range_space_ids[0]" in str(e.value)


def test_a_storey_of_the_house_from_the_command_line(cli, kb, tmp_path):
    """The ground floor of the KIT house with one camera in the corner of the living room, 2.4 m
    up, looking back over it toward the open kitchen: the wall keeps the bedroom out of its view,
    which the unoccluded frustum reaches."""
    cli.out("import", "ifc", HOUSE, "--building", "house")
    storeys = {e.label: e.id for e in kb.list_entities(building="house", concept="Storey")}
    ground = storeys["0. Erdgeschoss"]
    q = yaw_pitch(150, 30)
    frustum = ",".join(str(v) for v in (11.5, 0.5, 2.4) + q +
                       (math.radians(90), math.radians(60), 0.2, 12))
    cli.out("entity", "create", "--concept", "CameraRangeSpace", "--id", "living-cam",
            "--building", "house", "--frustum", frustum, "--pixels", "1920,1080")
    plan = tmp_path / "plan.svg"
    out = cli.out("coverage", "area", "--storey", ground, "--height", "1.0",
                  "--level", "recognition", "--svg", str(plan))
    assert out.startswith(f"floor coverage of {ground} at 1 m above its floor (z = 1.000), "
                          "at recognition\n"), out
    rooms = {}
    for line in out.splitlines():
        cells = line.split()
        if cells and cells[0].startswith("house:"):
            rooms[cells[1]] = (float(cells[2]), float(cells[3]))  # area, seen
    assert set(rooms) == {"Bad", "Wohnen", "Buero", "Schlafzimmer", "Flur", "Küche"}, out
    assert rooms["Wohnen"][1] > 10, out
    assert rooms["Küche"][1] > 0, out  # through the opening between the two
    assert rooms["Schlafzimmer"][1] == 0 and rooms["Bad"][1] == 0, out

    doc = cli.json("coverage", "area", "--storey", ground, "--level", "recognition")
    assert doc["floorArea"] == pytest.approx(sum(a for a, _ in rooms.values()), abs=0.05)
    assert doc["seenArea"] + doc["blindArea"] == pytest.approx(doc["floorArea"])
    assert doc["cameras"][0]["rangeSpaceId"] == "living-cam"
    assert doc["seenArea"] == pytest.approx(doc["cameras"][0]["seenArea"])
    assert len(doc["obstacles"]) >= 10  # the walls and the closed doors at 1 m

    through = cli.json("coverage", "area", "--storey", ground, "--level", "recognition",
                       "--no-occlusion")
    seen = {r["label"]: r["seenArea"] for r in through["rooms"]}
    assert seen["Schlafzimmer"] > 0 and through["seenArea"] > doc["seenArea"] + 5, through

    svg = ET.parse(plan).getroot()
    assert svg.tag == SVG + "svg"
    classes = [p.get("class") for p in svg.iter(SVG + "path")]
    assert classes.count("seen") == 1 and "blind" in classes and "floor" in classes, classes
    assert classes.count("obstacle") == len(doc["obstacles"]), classes
    seen_path = next(p for p in svg.iter(SVG + "path") if p.get("class") == "seen")
    assert seen_path.get("data-camera") == "living-cam" and seen_path.get("d").startswith("M")
    texts = [t.text for t in svg.iter(SVG + "text")]
    assert any(t.startswith("blind ") and t.endswith("%)") for t in texts), texts
    assert "living-cam" in texts


def test_floor_coverage_usage_errors(cli, tmp_path):
    err = cli.error("coverage", "area", "--region", "a", "--storey", "b", rc=2)
    assert "give the floor as --storey ID or as --region ID (one of them)" in err
    err = cli.error("coverage", "area", "--region", "a", "--level", "sharp", rc=2)
    assert "--level: 'sharp' is not a DORI level" in err
    err = cli.error("coverage", "area", "--region", "a", "--svg", str(tmp_path / "no" / "p.svg"),
                    rc=2)
    assert "--svg: " in err
    err = cli.error("entity", "create", "--concept", "Room", "--box", "0,0,0,1,1,1",
                    "--pixels", "10,10", rc=2)
    assert "--pixels is the sensor resolution of a --frustum and needs it" in err
    err = cli.error("coverage", "area", "--region", "nowhere")
    assert "NOT_FOUND: region_id: " in err
    assert "coverage area" in cli.out("coverage", "--help")


@pytest.mark.parametrize("occlusion", [True, False])
def test_qstrrd_occlusion_lets_no_camera_see_through_a_pillar(qstrrd_factory, occlusion):
    """qstrrd --occlusion: the monitor follows a camera at rest with its visible volume. A
    person's head walking behind a pillar (tests/occlusion_test.cc computes the instants) leaves
    the camera's view at 1.875 s and comes back at 4.125 s; without the flag the camera sees
    through; and after a restart the views are the same."""
    server = qstrrd_factory(args=["--occlusion"] if occlusion else [])
    kb = qstrr.Client(server.address)
    kb.create_entity("CameraRangeSpace", id="view", valid_time=T0,
                     shape=qstrr.frustum(math.pi / 2, math.pi / 3, 0.1, 10, apex=(0, 0, 1)))
    kb.create_entity("Pillar", id="pillar", shape=qstrr.box((2, -0.5, 0), (2.5, 0.5, 3)),
                     valid_time=T0)
    kb.create_entity("Person", id="head", shape=qstrr.box((-0.1, -0.1, 0.9), (0.1, 0.1, 1.1)),
                     valid_time=T0)
    start = T0 + datetime.timedelta(seconds=10)

    def walk(y0, y1, t0):
        kb.append_poses([qstrr.PoseSample("head", t0 + datetime.timedelta(seconds=i / 2),
                                          (5, y0 + (y1 - y0) * i / 12, 0)) for i in range(13)])

    def times(kind):
        return [(e.time - start).total_seconds() for e in kb.events(entity="head", type=kind)
                if e.object == "view"]

    walk(-3, 3, start)
    if not occlusion:
        assert times("onLeave") == []
        return
    assert times("onLeave") == [pytest.approx(1.875, abs=1e-3)]
    assert times("onEnter") == [pytest.approx(4.125, abs=1e-3)]
    server.stop()
    server.start()
    kb = qstrr.Client(server.address)
    walk(3, -3, start + datetime.timedelta(seconds=10))
    assert times("onLeave")[1] == pytest.approx(10 + 1.875, abs=1e-3)
    assert times("onEnter")[1] == pytest.approx(10 + 4.125, abs=1e-3)


def test_a_glass_pillar_hides_nothing(room, cli):
    """An entity's attributes override its concept's opacity: the pillar made of glass
    (`--opaque false`) casts no shadow and takes no floor; a table made opaque does both."""
    at = T0 + datetime.timedelta(seconds=10)
    cli.out("entity", "update", "pillar", "--opaque", "false",
            "--valid-time", (T0 + datetime.timedelta(seconds=5)).isoformat())
    assert "opaque      false" in cli.out("entity", "get", "pillar")
    cov = room.floor_coverage("room", valid_time=at)
    assert cov.floor_area == pytest.approx(400) and cov.seen_area == pytest.approx(48)
    assert cov.obstacles == {}
    room.create_entity("Table", id="screen", shape=qstrr.box((11, 9.5, 0), (12, 10.5, 3)),
                       attributes=qstrr.Attributes(opaque=True), valid_time=T0)
    assert room.get_entity("screen").attributes.opaque is True
    assert room.floor_coverage("room", valid_time=at).seen_area == pytest.approx(42.5)
    err = cli.error("entity", "update", "pillar", "--opaque", "maybe", rc=2)
    assert "--opaque: 'maybe' is not true or false" in err
