"""An entity that moves from one building to another at a valid time: a robot that drives from the
north depot to the south one. Its relations with the north depot's entities end then (DC, with
their onLeave), those with the south depot's begin (onEnter...); its events stay in the building
they happened in, for listings and watchers; a late change corrects the past; a restart keeps it
all; and what cannot move (a Building, an attached entity, one with a relation to the building it
leaves) is refused with nothing changed."""

import datetime
import threading

import pytest

import qstrr
from test_cli import Cli

T0 = datetime.datetime(2026, 12, 1, 8, 0, 0)


def at(s):
    return T0 + datetime.timedelta(seconds=s)


def secs(t):
    """Seconds after T0 of a time the client returns (aware, UTC)."""
    return round(t.timestamp() - T0.replace(tzinfo=datetime.timezone.utc).timestamp(), 3)


def two_depots(kb):
    """Two depots whose bays use the same local coordinates, and a robot in the north one."""
    for depot in ("north", "south"):
        kb.create_entity("Building", id=depot, valid_time=T0)
        kb.create_entity("Room", id=f"bay-{depot}", building=depot,
                         shape=qstrr.box((0, 0, 0), (20, 10, 3)), valid_time=T0)
    kb.create_entity("Robot", id="robot", building="north",
                     shape=qstrr.box((-1, -1, 0), (1, 1, 1)), valid_time=T0)


def drive(kb, path):
    kb.append_poses([qstrr.PoseSample("robot", at(s), (x, 5, 0.1)) for s, x in path])


def events(kb, **kw):
    return [(e.type, e.object, secs(e.time)) for e in kb.events(**kw)]


def test_a_robot_drives_from_one_building_to_another(kb, qstrrd, qstrr_bin):
    two_depots(kb)
    drive(kb, [(1, -10), (3, 10), (4, 10)])  # into the north bay, parked from 3 s
    stream = kb.watch_events(building="north")
    seen = []

    def watch():  # the north depot's four events: in, and out with the move
        for e in stream:
            seen.append(e)
            if len(seen) == 4:
                break
    watcher = threading.Thread(target=watch, daemon=True)
    watcher.start()
    # At 6 s it is in the south depot (the CLI, as an operator would say so), its poses in that
    # depot's frame from then on: parked in the south bay, then out of it.
    out = Cli(qstrr_bin, qstrrd.address).out("entity", "update", "robot", "--building", "south",
                                              "--valid-time", "2026-12-01T08:00:06Z")
    assert any(line.split()[:2] == ["building", "south"] for line in out.splitlines()), out
    drive(kb, [(6, 10), (7, 10), (9, -10)])

    north = events(kb, building="north")
    assert [t for t, _, _ in north] == ["onEnter", "onStartInside", "onStopInside", "onLeave"]
    assert all(o == "bay-north" for _, o, _ in north)
    assert [s for _, _, s in north[2:]] == [6.0, 6.0]  # left with the move, at once
    south = events(kb, building="south")
    assert [(t, s) for t, _, s in south[:2]] == [("onEnter", 6.0), ("onStartInside", 6.0)]
    assert [t for t, _, _ in south[2:]] == ["onStopInside", "onLeave"]
    assert all(o == "bay-south" for _, o, _ in south)
    assert kb.relation_at("robot", "bay-north", at=at(8)).relation == "DC"
    last = kb.relation_history("robot", "bay-north")[-1]
    assert (last[0], secs(last[1])) == ("DC", 6.0)
    assert kb.relation_at("robot", "bay-south", at=at(6.5)).relation == "NTPP"
    # Bitemporal: the building at each valid time, and listings by building at it.
    assert kb.get_entity("robot", at=at(5)).building == "north"
    assert kb.get_entity("robot", at=at(6)).building == "south"
    assert "robot" in [e.id for e in kb.list_entities(building="north", at=at(5))]
    assert "robot" not in [e.id for e in kb.list_entities(building="north", at=at(7))]
    # The north depot's watcher saw its leaving, and nothing of the south depot.
    watcher.join(timeout=20)
    assert not watcher.is_alive(), seen
    stream.close()
    assert [(e.type, e.object) for e in seen] == [(t, o) for t, o, _ in north], seen
    assert {e.building for e in seen} == {"north"}
    assert {e.building for e in kb.events(building="south")} == {"south"}

    # Relations of its past in the north depot are its own; one that holds on would cross.
    kb.create_entity("Box", id="crate", building="north", shape=qstrr.box((0, 0, 0), (1, 1, 1)),
                     valid_time=T0)
    kb.assert_relation("crate", "available_inside", "robot", begin=at(1), end=at(5))
    with pytest.raises(qstrr.QstrrError) as e:
        kb.assert_relation("crate", "available_inside", "robot", begin=at(1))
    assert e.value.code.name == "FAILED_PRECONDITION" and "at its end" in str(e.value), e.value

    # Restarted, the monitor knows where the robot is: back into the south bay, no north event.
    qstrrd.restart()
    with qstrr.Client(qstrrd.address) as again:
        drive(again, [(11, 10)])
        assert events(again, building="north") == north
        assert [t for t, _, _ in events(again, building="south")][4:] == [
            "onEnter", "onStartInside"]


def test_a_late_building_change_corrects_the_past(kb):
    two_depots(kb)
    drive(kb, [(1, -10), (3, 10), (10, 10)])  # into the north bay, parked there till 10 s
    assert [t for t, _, _ in events(kb)] == ["onEnter", "onStartInside"]
    # Told later: it was in the south depot from 6 s (parked in its bay, the same coordinates).
    kb.update_entity("robot", building="south", valid_time=at(6))
    assert [(t, o, s) for t, o, s in events(kb, building="north")][2:] == [
        ("onStopInside", "bay-north", 6.0), ("onLeave", "bay-north", 6.0)]
    assert [(t, s) for t, _, s in events(kb, building="south")] == [
        ("onEnter", 6.0), ("onStartInside", 6.0)]
    assert kb.relation_at("robot", "bay-north", at=at(8)).relation == "DC"
    assert kb.relation_at("robot", "bay-south", at=at(8)).relation == "NTPP"
    # It came back at 8 s after all: the south depot's facts after then give way again.
    kb.update_entity("robot", building="north", valid_time=at(8))
    assert [t for t, _, _ in events(kb, building="north")] == [
        "onEnter", "onStartInside", "onStopInside", "onLeave", "onEnter", "onStartInside"]
    assert [(t, s) for t, _, s in events(kb, building="south")][2:] == [
        ("onStopInside", 8.0), ("onLeave", 8.0)]
    assert kb.relation_at("robot", "bay-north", at=at(9)).relation == "NTPP"


def test_what_cannot_move_is_refused_and_nothing_changes(kb):
    two_depots(kb)
    drive(kb, [(1, 10)])
    kb.create_entity("Box", id="crate", building="north", shape=qstrr.box((0, 0, 0), (1, 1, 1)),
                     valid_time=T0)
    kb.create_entity("Box", id="tray", building="north", shape=qstrr.box((0, 0, 1), (1, 1, 1.1)),
                     valid_time=T0)
    carried = kb.assert_relation("crate", "available_inside", "robot", begin=at(1))

    def refused(code, text, **kw):
        with pytest.raises(qstrr.QstrrError) as e:
            kw.setdefault("valid_time", at(5))
            kb.update_entity(**kw)
        assert e.value.code.name == code, e.value
        assert text in str(e.value), e.value

    refused("FAILED_PRECONDITION", f"its relation '{carried.id}' (crate available_inside robot)",
            id="robot", building="south")
    refused("FAILED_PRECONDITION", "its own scope", id="north", building="south")
    refused("NOT_FOUND", "no building 'east'", id="robot", building="east")
    refused("INVALID_ARGUMENT", "'bay-south' is a Room, not a Building", id="robot",
            building="bay-south")
    kb.create_entity("Building", id="annex", valid_time=at(10))
    refused("FAILED_PRECONDITION", "building 'annex' does not exist at", id="robot",
            building="annex")
    refused("FAILED_PRECONDITION", "is before entity 'robot' was created", id="robot",
            building="south", valid_time=T0 - datetime.timedelta(days=1))
    assert kb.get_entity("robot").building == "north"
    assert [v.building for v in kb.entity_history("robot")] == ["north"]
    # Ended at the move, the relation lets it go; what is attached to it goes nowhere alone.
    kb.retract_relation(carried.id)
    kb.assert_relation("crate", "available_inside", "robot", begin=at(1), end=at(5))
    kb.attach("tray", "robot", begin=at(2))
    refused("FAILED_PRECONDITION", "'tray' is attached to it", id="robot", building="south")
    refused("FAILED_PRECONDITION", "it is attached to 'robot'", id="tray", building="south")
    assert kb.get_entity("tray").building == "north"


def test_what_a_robot_reports_lands_in_the_building_it_was_in_then(kb):
    """A mapping robot that moved from the north depot to the south one at 6 s: a backpack seen
    at 5 s is the north depot's, one seen at 7 s (reported later, in the same batch) the
    south's, each in its bay only."""
    from test_opis import report, send, cube

    two_depots(kb)
    session = kb.register_worker("mapper-1", "robot", "map")
    kb.update_entity("robot", building="south", valid_time=at(6))
    seen = send(kb, report(session, 1, "backpack", cube(5, 5), at=at(5)),
                report(session, 2, "backpack", cube(5, 5), at=at(7)))
    assert [kb.get_entity(o.entity_id).building for o in seen] == ["north", "south"]
    assert [{r.entity_id for r in o.relations} for o in seen] == [{"bay-north"}, {"bay-south"}]
    assert not seen[1].merged  # another backpack: the first is in another building


def test_a_control_room_follows_one_building_from_the_command_line(kb, qstrrd, qstrr_bin):
    """`qstrr event watch --building`: the stored events, then live ones as the robot drives on,
    one line each as it comes; resumable after the last seq printed; --count and --timeout end
    it."""
    import json
    import subprocess

    cli = Cli(qstrr_bin, qstrrd.address)
    two_depots(kb)
    drive(kb, [(1, -10), (3, 10)])  # into the north bay: stored before the watch
    live = subprocess.Popen([str(qstrr_bin), "--server", qstrrd.address, "event", "watch",
                             "--building", "north", "--count", "4"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    header = live.stdout.readline()
    assert header.split() == ["SEQ", "TIME", "EVENT", "SUBJECT", "OBJECT", "BUILDING",
                              "SUPERSEDES"], header
    first = [live.stdout.readline().rstrip("\n").split("\t") for _ in range(2)]
    assert [(r[2], r[4], r[5]) for r in first] == [("onEnter", "bay-north", "north"),
                                                   ("onStartInside", "bay-north", "north")]
    kb.update_entity("robot", building="south", valid_time=at(6))
    drive(kb, [(6, 10), (9, -10)])  # the south depot's events are not the north's
    out, err = live.communicate(timeout=30)
    assert live.returncode == 0, err
    rest = [line.split("\t") for line in out.splitlines()]
    assert [(r[2], r[1]) for r in rest] == [("onStopInside", "2026-12-01T08:00:06Z"),
                                            ("onLeave", "2026-12-01T08:00:06Z")]
    # Resumed after the last seq printed: nothing new in the north depot; --timeout ends it.
    resumed = cli.out("--timeout", "1", "event", "watch", "--building", "north", "--after-seq",
                      rest[-1][0])
    assert resumed.splitlines()[1:] == [], resumed
    south = cli.out("--json", "event", "watch", "--building", "south", "--count", "4")
    assert [(e["type"], e["buildingId"]) for e in map(json.loads, south.splitlines())] == [
        ("onEnter", "south"), ("onStartInside", "south"), ("onStopInside", "south"),
        ("onLeave", "south")]
    err = cli.error("event", "watch", "--building", "bay-north")
    assert "not a Building" in err, err


def test_coverage_follows_the_subject_from_one_buildings_cameras_to_the_others(kb):
    """The same camera view in both depots: the robot is seen by the north one's until it moves
    at 6 s, then by the south one's until it drives out of it."""
    two_depots(kb)
    for depot in ("north", "south"):
        kb.create_entity("CameraRangeSpace", id=f"view-{depot}", building=depot,
                         shape=qstrr.box((0, 0, 0), (10, 10, 3)), valid_time=T0)
    drive(kb, [(1, 5), (5, 5)])
    kb.update_entity("robot", building="south", valid_time=at(6))
    drive(kb, [(6, 5), (8, 5), (9, 30), (10, 30)])
    report = kb.coverage("robot", at(1), at(10))
    # Out of the view when its back passes x = 10: 8 s + (11 - 5) / 25 m/s.
    spans = {v: [(round(secs(b), 2), round(secs(e), 2)) for b, e in s]
             for v, s in report.visible.items()}
    assert spans == {"view-north": [(1.0, 6.0)], "view-south": [(6.0, 8.24)]}, spans
    blind = [(round(secs(b), 2), round(secs(e), 2)) for b, e in report.blind]
    assert blind == [(8.24, 10.0)], blind
    # A camera of the north depot, named, sees it only while it is there.
    named = kb.coverage("robot", at(1), at(10), range_spaces=["view-north"])
    assert list(named.visible) == ["view-north"]
    with pytest.raises(qstrr.QstrrError) as e:
        kb.coverage("robot", at(7), at(10), range_spaces=["view-north"])
    assert e.value.code.name == "INVALID_ARGUMENT" and "building 'north'" in str(e.value)
