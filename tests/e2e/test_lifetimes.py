"""Entity lifetimes (issue 13): an entity exists from its valid_from (CreateEntity's valid_time,
default now) until its deletion. A pose sample, a joint value, a relation assertion or an
attachment outside the lifetimes of its entities is refused with FAILED_PRECONDITION, the
message naming both times (when the entity exists from or was deleted at, and the time sent),
and changes nothing; through the Python client and through the command line. At the edges
(a sample at valid_from, an assertion ending at the deletion) they are accepted."""

import datetime as dt

import grpc
import pytest

import qstrr
from qstrr.v1 import entity_pb2, event_pb2, pose_pb2, relation_pb2
from test_cli import Cli

T0 = dt.datetime(2026, 12, 12, 8, 0, 0, tzinfo=dt.timezone.utc)
IDS = ("room", "wall", "robot", "door", "cam", "crate")


def at(seconds):
    return T0 + dt.timedelta(seconds=seconds)


def iso(seconds):
    """at(seconds) as qstrr prints it: RFC 3339 in UTC, the fraction without trailing zeros."""
    t = at(seconds)
    frac = f"{t.microsecond:06d}".rstrip("0")
    return t.strftime("%Y-%m-%dT%H:%M:%S") + (f".{frac}" if frac else "") + "Z"


def scene(kb):
    """A room and a wall from T0 on. From T0 + 60 s: a robot in the room (samples at 60 s and
    70 s), a door on its hinge in the wall (a joint value at 60 s) and a camera, not attached
    yet. A crate from T0 on, deleted at T0 + 120 s."""
    kb.create_entity("Room", id="room", shape=qstrr.box((0, 0, 0), (10, 10, 3)), valid_time=T0)
    kb.create_entity("Wall", id="wall", shape=qstrr.box((0, -0.3, 0), (4, -0.1, 3)),
                     valid_time=T0)
    kb.create_entity("Robot", id="robot", shape=qstrr.box((-0.3, -0.3, 0), (0.3, 0.3, 1)),
                     valid_time=at(60))
    kb.create_entity("Door", id="door", shape=qstrr.box((0, -0.05, 0), (1, 0, 2)),
                     valid_time=at(60))
    kb.create_entity("Camera", id="cam", shape=qstrr.box((1, 1, 2), (1.1, 1.1, 2.1)),
                     valid_time=at(60))
    kb.create_entity("Box", id="crate", shape=qstrr.box((3, 3, 0), (4, 4, 1)), valid_time=T0)
    kb.delete_entity("crate", valid_time=at(120))
    # At the edges of the lifetimes: accepted.
    kb.append_poses([qstrr.PoseSample("robot", at(60), (2, 2, 0)),
                     qstrr.PoseSample("robot", at(70), (5, 5, 0))])
    kb.attach("door", "wall", relation=qstrr.HINGE, axis=(0, 0, 1), begin=at(60), id="hinge")
    kb.append_joint_values([("door", at(60), 0.0)])
    kb.assert_relation("robot", "NTPP", "room", begin=at(60), id="inside")
    kb.assert_relation("crate", "TPP", "room", begin=T0, end=at(120), id="on-floor")


@pytest.fixture(scope="module")
def kb(module_qstrrd):
    with qstrr.Client(module_qstrrd.address) as client:
        scene(client)
        yield client


def snapshot(kb):
    """What the refused requests could have changed, as messages."""
    e, p = kb.entity_stub, kb.pose_stub
    return {
        "entities": {i: e.GetEntityHistory(entity_pb2.GetEntityHistoryRequest(id=i))
                     for i in IDS},
        "poses": {i: p.ListPoses(pose_pb2.ListPosesRequest(entity_id=i)) for i in IDS},
        "joints": p.ListJointValues(pose_pb2.ListJointValuesRequest(entity_id="door")),
        "relations": kb.relation_stub.ListRelations(relation_pb2.ListRelationsRequest(
            include_retracted=True, page_size=1000)),
        "events": kb.event_stub.ListEvents(event_pb2.ListEventsRequest(
            include_superseded=True, page_size=1000)),
    }


def test_the_scene_at_the_edges_of_the_lifetimes(kb):
    assert [s.time for s in kb.poses("robot")] == [at(60), at(70)]
    assert [(v.time, v.value) for v in kb.joint_values("door")] == [(at(60), 0.0)]
    got = {r.id: (r.begin, r.end) for r in kb.relations()}
    assert got["inside"] == (at(60), None) and got["on-floor"] == (T0, at(120))
    assert got["hinge"] == (at(60), None)


# (case, the call, the words the message holds: the entity, when it exists from or was deleted
# at, and the time sent)
REFUSED = [
    ("sample before the entity exists",
     lambda kb: kb.append_poses([qstrr.PoseSample("robot", at(30), (1, 1, 0))]),
     ["samples[0]", "'robot'", "exists from " + iso(60), iso(30)]),
    ("sample before it as a correction",
     lambda kb: kb.append_poses([qstrr.PoseSample("room", at(65), (0, 0, 0)),  # in its lifetime
                                 qstrr.PoseSample("robot", at(59), (1, 1, 0))], correction=True),
     ["samples[1]", "'robot'", "exists from " + iso(60), iso(59)]),
    ("streamed sample before it",
     lambda kb: list(kb.stream_poses([[qstrr.PoseSample("robot", at(30), (1, 1, 0))]])),
     ["batch 1", "'robot'", "exists from " + iso(60), iso(30)]),
    ("planned path starting before it",
     lambda kb: kb.append_path("robot", [(5, 5, 0), (6, 5, 0)], 1.0, at(59.5), correction=True),
     ["'robot'", "exists from " + iso(60), iso(59.5)]),
    ("joint value before it",
     lambda kb: kb.append_joint_values([("door", at(30), 1.0)]),
     ["values[0]", "'door'", "exists from " + iso(60), iso(30)]),
    ("relation beginning before its subject exists",
     lambda kb: kb.assert_relation("robot", "PP", "room", begin=at(30)),
     ["subject 'robot'", "exists from " + iso(60), "begins at " + iso(30)]),
    ("relation beginning before its object exists",
     lambda kb: kb.assert_relation("room", "NTPPi", "robot", begin=at(30), end=at(90)),
     ["object 'robot'", "exists from " + iso(60), "begins at " + iso(30)]),
    ("relation ending after its subject was deleted",
     lambda kb: kb.assert_relation("crate", "PP", "room", begin=at(10), end=at(180)),
     ["subject 'crate'", "deleted at " + iso(120), "ends at " + iso(180)]),
    ("relation ending after its object was deleted",
     lambda kb: kb.assert_relation("room", "PPi", "crate", begin=at(10), end=at(121)),
     ["object 'crate'", "deleted at " + iso(120), "ends at " + iso(121)]),
    ("relation beginning after a deletion",
     lambda kb: kb.assert_relation("crate", "PP", "room", begin=at(150), end=at(160)),
     ["subject 'crate'", "deleted at " + iso(120), "begins at " + iso(150)]),
    ("attachment beginning before the child exists",
     lambda kb: kb.attach("cam", "wall", begin=at(30)),
     ["subject 'cam'", "exists from " + iso(60), "begins at " + iso(30)]),
]


@pytest.mark.parametrize("call, words", [c[1:] for c in REFUSED], ids=[c[0] for c in REFUSED])
def test_outside_a_lifetime_is_refused_and_changes_nothing(kb, call, words):
    before = snapshot(kb)
    with pytest.raises(qstrr.QstrrError) as e:
        call(kb)
    assert e.value.code == grpc.StatusCode.FAILED_PRECONDITION, e.value
    for w in words:
        assert w in e.value.message, (w, e.value.message)
    assert snapshot(kb) == before


CLI_REFUSED = [
    ("pose append",
     ["pose", "append", "robot", "--time", iso(30), "--frame", "map", "--position", "1,1,0"],
     None, ["'robot'", "exists from " + iso(60), iso(30)]),
    ("pose stream",
     ["pose", "stream", "-"], f"robot,{iso(30)},map,1,1,0\n",
     ["'robot'", "exists from " + iso(60), iso(30), "<stdin>:1"]),
    ("pose path",
     ["pose", "path", "robot", "--start", iso(59.5), "--speed", "1", "--frame", "map",
      "--waypoints", "5,5,0,6,5,0", "--correction"],
     None, ["'robot'", "exists from " + iso(60), iso(59.5)]),
    ("pose joint",
     ["pose", "joint", "door", "--time", iso(30), "--value", "1"],
     None, ["'door'", "exists from " + iso(60), iso(30)]),
    ("relation assert, the subject later",
     ["relation", "assert", "robot", "PP", "room", "--from", iso(30)],
     None, ["subject 'robot'", "exists from " + iso(60), "begins at " + iso(30)]),
    ("relation assert, the object later",
     ["relation", "assert", "room", "NTPPi", "robot", "--from", iso(30), "--to", iso(90)],
     None, ["object 'robot'", "exists from " + iso(60), "begins at " + iso(30)]),
    ("relation assert, ending after a deletion",
     ["relation", "assert", "crate", "PP", "room", "--from", iso(10), "--to", iso(180)],
     None, ["subject 'crate'", "deleted at " + iso(120), "ends at " + iso(180)]),
    ("relation attach",
     ["relation", "attach", "cam", "wall", "--from", iso(30)],
     None, ["subject 'cam'", "exists from " + iso(60), "begins at " + iso(30)]),
]


@pytest.mark.parametrize("args, stdin, words", [c[1:] for c in CLI_REFUSED],
                         ids=[c[0] for c in CLI_REFUSED])
def test_the_command_line_says_why(kb, module_qstrrd, qstrr_bin, args, stdin, words):
    cli = Cli(qstrr_bin, module_qstrrd.address)
    before = snapshot(kb)
    err = cli.error(*args, stdin=stdin)
    assert err.startswith("qstrr: FAILED_PRECONDITION: "), err
    for w in words:
        assert w in err, (w, err)
    assert snapshot(kb) == before


def test_an_entity_created_earlier_takes_its_past(qstrrd, qstrr_bin):
    # What a user does instead: an entity whose past is sent is created with the valid time it
    # began to exist. The same requests as above, of entities created at T0, are taken.
    cli = Cli(qstrr_bin, qstrrd.address)
    for concept, id_, box in (("Room", "room", "0,0,0,10,10,3"),
                              ("Wall", "wall", "0,-0.3,0,4,-0.1,3"),
                              ("Robot", "robot", "-0.3,-0.3,0,0.3,0.3,1"),
                              ("Door", "door", "0,-0.05,0,1,0,2")):
        cli.out("entity", "create", "--concept", concept, "--id", id_, "--box", box,
                "--valid-time", iso(0))
    cli.out("relation", "attach", "door", "wall", "--relation", "free_rotation_around_axis",
            "--axis", "0,0,1", "--from", iso(0))
    cli.out("pose", "append", "robot", "--time", iso(30), "--frame", "map", "--position", "1,1,0")
    cli.out("pose", "joint", "door", "--time", iso(30), "--value", "1")
    out = cli.out("relation", "assert", "robot", "PP", "room", "--from", iso(30))
    assert out.startswith("asserted "), out


def test_a_deletion_before_the_entitys_facts_is_refused(kb):
    """Facts stay within lifetimes from the other side too: an entity cannot be deleted at a
    time before its samples, or before a relation assertion of it begins or ends."""
    t0 = dt.datetime(2026, 12, 12, 2, 0, 0)
    kb.create_entity("Robot", id="rover", shape=qstrr.box((0, 0, 0), (1, 1, 1)),
                     valid_time=t0 - dt.timedelta(hours=1))
    kb.create_entity("Room", id="hall", shape=qstrr.box((0, 0, 0), (10, 10, 3)),
                     valid_time=t0 - dt.timedelta(hours=1))
    kb.append_poses([qstrr.PoseSample("rover", t0 + dt.timedelta(seconds=10), (1, 1, 0))])
    with pytest.raises(qstrr.QstrrError) as e:
        kb.delete_entity("rover", valid_time=t0)
    assert e.value.code == grpc.StatusCode.FAILED_PRECONDITION
    assert "pose sample at 2026-12-12T02:00:10" in e.value.message
    assert "2026-12-12T02:00:00" in e.value.message
    kb.assert_relation("hall", "EC", "rover", begin=t0 - dt.timedelta(minutes=5),
                       end=t0 + dt.timedelta(minutes=5), id="r1")
    with pytest.raises(qstrr.QstrrError) as e:
        kb.delete_entity("hall", valid_time=t0)
    assert e.value.code == grpc.StatusCode.FAILED_PRECONDITION
    assert "relation assertion" in e.value.message
    assert len(list(kb.entity_history("rover"))) == 1  # nothing written
    kb.delete_entity("hall", valid_time=t0 + dt.timedelta(minutes=5))  # at its end: fine
