"""Attachments over the API: a camera's range space rigidly on a moving robot, a door on its
hinge with joint values, planned paths at a speed; what the monitor derives from them at
hand-computed instants, poses composed through the chain, refusals, and a restarted qstrrd that
goes on."""

import datetime
import math

import grpc
import pytest

import qstrr

T0 = datetime.datetime(2026, 12, 12, 3, 0, 0)
BEFORE = T0 - datetime.timedelta(days=1)


def at(seconds):
    return T0 + datetime.timedelta(seconds=seconds)


def near(t, seconds, tolerance=1_000_000):
    return abs(t.ns - qstrr.to_ns(at(seconds))) <= tolerance


def patrol(kb):
    """A car parked at x in [-2, 2], y in [-1, 1]; a robot on the lane y = -4 with a camera view
    on its left (y from -3.5 to 0.5 in the world, x within 1 m of the robot), driving from
    x = -20 at T0 to x = 20 at 10 s (4 m/s). The view reaches the car (robot at x = -3) at
    4.25 s and leaves it (robot at x = 3) at 5.75 s."""
    kb.create_entity("Car", id="car", shape=qstrr.box((-2, -1, 0), (2, 1, 1.5)), valid_time=BEFORE)
    kb.create_entity("Robot", id="robot", shape=qstrr.box((-0.3, -0.3, 0), (0.3, 0.3, 1)),
                     valid_time=BEFORE)
    # Shapes in the robot's frame: the robot has no samples yet, so attaching keeps them there.
    kb.create_entity("CameraRangeSpace", id="view", shape=qstrr.box((-1, 0.5, 0), (1, 4.5, 2)),
                     valid_time=BEFORE)
    attachment = kb.attach("view", "robot", begin=BEFORE)
    kb.append_poses([qstrr.PoseSample("robot", at(s), (-20 + 4 * s, -4, 0)) for s in (0, 10)])
    return attachment


def test_a_range_space_moves_with_its_robot(kb):
    attachment = patrol(kb)
    assert attachment.relation == "origins_locked"
    assert attachment.proto.attachment.HasField("offset")
    events = [(e.type, e.subject, e.object, e) for e in kb.events(entity="view")]
    assert [e[:3] for e in events] == [("onEnter", "car", "view"), ("onLeave", "car", "view")]
    assert near(events[0][3].time, 4.25) and near(events[1][3].time, 5.75)
    # Its pose is the robot's, composed; the coverage of the car by the moving view.
    p = kb.pose_at("view", at(5))
    assert p.position == pytest.approx((0, -4, 0)) and p.frame == "map"
    cov = kb.coverage("car", T0, at(10), range_spaces=["view"])
    (begin, end), = cov.visible["view"]
    assert near(begin, 4.25) and near(end, 5.75)


def test_a_restarted_qstrrd_moves_the_attached_view_on(qstrrd_factory):
    first = qstrrd_factory()
    with qstrr.Client(first.address) as kb:
        patrol(kb)
    first.kill()
    second = qstrrd_factory(db_path=first.db_path)
    with qstrr.Client(second.address) as kb:
        # Back from x = 20 at 10 s to -20 at 20 s: in when the robot is at x = 3, out at -3.
        kb.append_poses([qstrr.PoseSample("robot", at(20), (-20, -4, 0))])
        later = list(kb.events(entity="view", begin=at(10)))
        assert [e.type for e in later] == ["onEnter", "onLeave"]
        assert near(later[0].time, 10 + 17 / 4) and near(later[1].time, 10 + 23 / 4)
        with pytest.raises(qstrr.QstrrError) as e:
            kb.append_poses([qstrr.PoseSample("view", at(30), (0, 0, 0))])
        assert e.value.code == grpc.StatusCode.FAILED_PRECONDITION and "attached" in e.value.message


def door_and_bin(kb):
    """A wall along x from 0 to 4; a door leaf 1 m wide (y from -0.05 to 0) hinged about the z
    axis at the origin, swinging from 0 to 90 degrees over 2 s; a bin whose nearest corner
    (0.8, 0.5) the leaf's front face reaches at atan2(0.5, 0.8) = 32.0 degrees, at 0.711 s."""
    kb.create_entity("Wall", id="wall", shape=qstrr.box((0, -0.3, 0), (4, -0.1, 3)),
                     valid_time=BEFORE)
    kb.create_entity("Door", id="door", shape=qstrr.box((0, -0.05, 0), (1, 0, 2)),
                     valid_time=BEFORE)
    kb.create_entity("TrashBin", id="bin", shape=qstrr.box((0.5, 0.5, 0), (0.8, 0.8, 0.5)),
                     valid_time=BEFORE)
    hinge = kb.attach("door", "wall", relation=qstrr.HINGE, axis=(0, 0, 2), begin=BEFORE)
    kb.append_joint_values([("door", at(0), 0.0), ("door", at(2), math.pi / 2)])
    return hinge


def test_a_hinged_door_sweeps_into_a_bin(kb):
    hinge = door_and_bin(kb)
    axis = hinge.proto.attachment.axis
    assert (axis.x, axis.y, axis.z) == (0, 0, 1)  # normalised
    contact = math.atan2(0.5, 0.8) / (math.pi / 2) * 2
    r = kb.relation_at("door", "bin", at=at(1))
    assert r.relation == "PO" and near(r.since, contact)
    spans = kb.relation_history("door", "bin", begin=T0)
    # Geometry knows no collisions: at 90 degrees the leaf (x < 0.05) has swept past the bin.
    assert [s[0] for s in spans] == ["DC", "PO", "DC"]
    # Its pose at 1 s: turned 45 degrees about z at the hinge.
    p = kb.pose_at("door", at(1))
    assert p.position == pytest.approx((0, 0, 0), abs=1e-9)
    c, s = math.cos(math.pi / 8), math.sin(math.pi / 8)
    assert p.orientation == pytest.approx((c, 0, 0, s))
    assert [v.value for v in kb.joint_values("door")] == [0.0, pytest.approx(math.pi / 2)]


def test_a_planned_path(kb):
    kb.create_entity("Garage", id="garage", shape=qstrr.box((0, 0, 0), (20, 10, 3)),
                     valid_time=BEFORE)
    kb.create_entity("Car", id="car", shape=qstrr.box((-2, -1, 0), (2, 1, 1.5)),
                     valid_time=BEFORE)
    # 20 m east then 10 m south at 5 m/s: at the corner at 4 s, out at the far end at 6 s.
    ack = kb.append_path("car", [(-10, 5, 0.1), (10, 5, 0.1), (10, -5, 0.1)], 5, T0)
    assert ack.accepted == 3
    assert [s.time.ns for s in kb.poses("car")] == [qstrr.to_ns(at(t)) for t in (0, 4, 6)]
    events = list(kb.events(entity="garage"))
    assert events[0].type == "onEnter" and near(events[0].time, 1.6)
    with pytest.raises(qstrr.QstrrError) as e:
        kb.append_path("car", [(0, 0, 0), (0, 0, 0)], 5, at(10))
    assert e.value.code == grpc.StatusCode.INVALID_ARGUMENT
    with pytest.raises(qstrr.QstrrError) as e:
        kb.append_path("car", [(0, 0, 0)], 0, at(10))
    assert e.value.code == grpc.StatusCode.INVALID_ARGUMENT and "speed" in e.value.message


@pytest.mark.parametrize("call, code, words", [
    # A hinge needs an axis; a rigid attachment has none; not an attachment relation.
    (lambda kb: kb.attach("bin", "wall", relation=qstrr.HINGE), grpc.StatusCode.INVALID_ARGUMENT,
     "axis"),
    (lambda kb: kb.attach("bin", "wall", axis=(0, 0, 1)), grpc.StatusCode.INVALID_ARGUMENT, "axis"),
    (lambda kb: kb.attach("bin", "wall", relation=qstrr.HINGE, axis=(0, 0, 0)),
     grpc.StatusCode.INVALID_ARGUMENT, "axis"),
    (lambda kb: kb.attach("bin", "wall", relation="parallel"), grpc.StatusCode.INVALID_ARGUMENT,
     "not an attachment"),
    # Twice, a cycle, to itself, an unknown parent.
    (lambda kb: kb.attach("door", "bin"), grpc.StatusCode.FAILED_PRECONDITION, "already"),
    (lambda kb: kb.attach("wall", "door"), grpc.StatusCode.FAILED_PRECONDITION, "cycle"),
    (lambda kb: kb.attach("bin", "bin"), grpc.StatusCode.INVALID_ARGUMENT, "itself"),
    (lambda kb: kb.attach("bin", "nobody"), grpc.StatusCode.NOT_FOUND, "nobody"),
    # Joint values: of a rigid or no attachment, not newer, not finite.
    (lambda kb: kb.append_joint_values([("wall", at(5), 1.0)]),
     grpc.StatusCode.FAILED_PRECONDITION, "hinge"),
    (lambda kb: kb.append_joint_values([("door", at(1), 1.0)]),
     grpc.StatusCode.FAILED_PRECONDITION, "not newer"),
    (lambda kb: kb.append_joint_values([("door", at(5), float("nan"))]),
     grpc.StatusCode.INVALID_ARGUMENT, "finite"),
])
def test_bad_attachments(kb, call, code, words):
    door_and_bin(kb)
    before = list(kb.relations(include_retracted=True))
    with pytest.raises(qstrr.QstrrError) as e:
        call(kb)
    assert e.value.code == code and words in e.value.message, e.value.message
    assert list(kb.relations(include_retracted=True)) == before  # nothing changed


def test_an_entity_with_samples_cannot_be_attached_nor_an_attachment_retracted(kb):
    hinge = door_and_bin(kb)
    kb.append_poses([qstrr.PoseSample("bin", at(0), (0, 2, 0))])
    with pytest.raises(qstrr.QstrrError) as e:
        kb.attach("bin", "wall")
    assert e.value.code == grpc.StatusCode.FAILED_PRECONDITION and "samples" in e.value.message
    with pytest.raises(qstrr.QstrrError) as e:
        kb.retract_relation(hinge.id)
    assert e.value.code == grpc.StatusCode.FAILED_PRECONDITION and "detach" in e.value.message


def test_the_command_line(qstrrd, qstrr_bin):
    from test_cli import Cli

    with qstrr.Client(qstrrd.address) as kb:
        kb.create_entity("Wall", id="wall", shape=qstrr.box((0, -0.3, 0), (4, -0.1, 3)),
                         valid_time=BEFORE)
        kb.create_entity("Door", id="door", shape=qstrr.box((0, -0.05, 0), (1, 0, 2)),
                         valid_time=BEFORE)
        kb.create_entity("Robot", id="robot", shape=qstrr.box((-0.3, -0.3, 0), (0.3, 0.3, 1)),
                         valid_time=BEFORE)
    cli = Cli(qstrr_bin, qstrrd.address)
    out = cli.out("relation", "attach", "door", "wall", "--relation", "free_rotation_around_axis",
                  "--axis", "0,0,1", "--from", "2026-12-11T12:00:00Z")
    assert out.startswith("attached door to wall by free_rotation_around_axis")
    assert "offset 0,0,0" in out, out
    cli.out("pose", "joint", "door", "--time", "2026-12-12T03:00:00Z", "--value", "0")
    cli.out("pose", "joint", "door", "--time", "2026-12-12T03:00:02Z", "--value", "3.14159265")
    doc = cli.json("pose", "get", "door", "--time", "2026-12-12T03:00:01Z")
    q = doc["sample"]["pose"]["orientation"]
    assert q["w"] == pytest.approx(math.cos(math.pi / 4), abs=1e-6)
    out = cli.out("pose", "path", "robot", "--start", "2026-12-12T03:00:00Z", "--speed", "2",
                  "--frame", "map", "--waypoints", "0,0,0,10,0,0")
    assert out.startswith("appended 2 samples along the path")
    doc = cli.json("pose", "get", "robot", "--time", "2026-12-12T03:00:05Z")
    assert doc["sample"]["pose"]["position"]["x"] == pytest.approx(10)
    err = cli.error("relation", "attach", "wall", "door")
    assert "FAILED_PRECONDITION" in err and "cycle" in err
    err = cli.error("pose", "joint", "robot", "--time", "2026-12-12T03:00:09Z", "--value", "1")
    assert "FAILED_PRECONDITION" in err and "hinge" in err


def robot_view_car(kb, view=((-1, 0.5, 0), (1, 4.5, 2))):
    kb.create_entity("Car", id="car", shape=qstrr.box((-2, -1, 0), (2, 1, 1.5)), valid_time=BEFORE)
    kb.create_entity("Robot", id="robot", shape=qstrr.box((-0.3, -0.3, 0), (0.3, 0.3, 1)),
                     valid_time=BEFORE)
    kb.create_entity("CameraRangeSpace", id="view", shape=qstrr.box(*view), valid_time=BEFORE)


def view_events(kb, view="view"):
    return [(e.type, e.subject, e.object) for e in kb.events(entity=view)]


@pytest.mark.parametrize("restart", [False, True])
def test_a_chain_of_attachments(qstrrd_factory, restart):
    # robot -> cam -> view, the child attached before its parent is; the view sees the car.
    a = qstrrd_factory()
    with qstrr.Client(a.address) as kb:
        robot_view_car(kb)
        kb.create_entity("Camera", id="cam", shape=qstrr.box((-0.1, -0.1, 1), (0.1, 0.1, 1.2)),
                         valid_time=BEFORE)
        kb.attach("view", "cam", begin=BEFORE)
        kb.attach("cam", "robot", begin=BEFORE)
        kb.append_poses([qstrr.PoseSample("robot", at(0), (-20, -4, 0))])
    if restart:
        a.kill()
        a = qstrrd_factory(db_path=a.db_path)
    with qstrr.Client(a.address) as kb:
        kb.append_poses([qstrr.PoseSample("robot", at(10), (20, -4, 0))])
        assert view_events(kb) == [("onEnter", "car", "view"), ("onLeave", "car", "view")]
        assert kb.pose_at("view", at(5)).position == pytest.approx((0, -4, 0))


@pytest.mark.parametrize("restart", [False, True])
def test_a_child_given_its_shape_after_it_was_attached(qstrrd_factory, restart):
    a = qstrrd_factory()
    with qstrr.Client(a.address) as kb:
        robot_view_car(kb)
        kb.create_entity("CameraRangeSpace", id="view2", valid_time=BEFORE)  # no shape yet
        kb.attach("view2", "robot", begin=BEFORE)
        kb.update_entity("view2", shape=qstrr.box((-1, 0.5, 0), (1, 4.5, 2)),
                         valid_time=BEFORE + (T0 - BEFORE) / 2)
    if restart:
        a.kill()
        a = qstrrd_factory(db_path=a.db_path)
    with qstrr.Client(a.address) as kb:
        kb.append_poses([qstrr.PoseSample("robot", at(s), (-20 + 4 * s, -4, 0)) for s in (0, 10)])
        assert view_events(kb, "view2") == [("onEnter", "car", "view2"),
                                            ("onLeave", "car", "view2")]


def test_an_attached_view_on_a_parent_at_rest(kb):
    robot_view_car(kb, view=((-3, -3, 0), (3, 3, 2)))
    kb.attach("view", "robot", begin=BEFORE)
    kb.create_entity("Person", id="walker", shape=qstrr.box((-0.3, -0.3, 0), (0.3, 0.3, 1.8)),
                     valid_time=BEFORE)
    kb.append_poses([qstrr.PoseSample("walker", at(s), (x, 0, 0)) for s, x in ((0, -10), (10, 10))])
    # The view stays where its shape is: the walker (0.6 m) is in it from x = -3.3 to 3.3.
    (begin, end), = kb.coverage("walker", T0, at(10), range_spaces=["view"]).visible["view"]
    assert near(begin, (10 - 3.3) / 2) and near(end, (10 + 3.3) / 2)
    p = kb.pose_at("view", at(5))
    assert p.position == (0, 0, 0) and p.frame == ""  # no samples anywhere up the chain


def test_no_pose_before_the_parents_first_sample(kb):
    robot_view_car(kb)
    kb.attach("view", "robot", begin=BEFORE)
    kb.append_poses([qstrr.PoseSample("robot", at(s), (-20 + 4 * s, -4, 0)) for s in (0, 10)])
    with pytest.raises(qstrr.QstrrError) as e:
        kb.pose_at("view", at(-1))
    assert e.value.code == grpc.StatusCode.OUT_OF_RANGE and "robot" in e.value.message


def test_an_attachment_begins_when_it_begins(kb):
    # The view stands still while a car drives through it (0..10 s) and the robot drives far
    # away; at 10 s the view is attached to the robot where it is. Before 10 s it stood still:
    # a correction of the robot's past does not move it back then.
    kb.create_entity("Car", id="car", shape=qstrr.box((-2, -1, 0), (2, 1, 1.5)), valid_time=BEFORE)
    kb.create_entity("Robot", id="robot", shape=qstrr.box((-0.3, -0.3, 0), (0.3, 0.3, 1)),
                     valid_time=BEFORE)
    kb.create_entity("CameraRangeSpace", id="view", shape=qstrr.box((-3, -3, 0), (3, 3, 2)),
                     valid_time=BEFORE)
    kb.append_poses([qstrr.PoseSample("robot", at(s), (80 + 2 * s, 100, 0)) for s in (0, 10)])
    kb.append_poses([qstrr.PoseSample("car", at(s), (-20 + 4 * s, 0, 0)) for s in (0, 10)])
    before = list(kb.events(entity="view"))
    assert [e.type for e in before] == ["onEnter", "onLeave"]
    kb.attach("view", "robot", begin=at(10))
    assert kb.pose_at("view", at(10)).position == pytest.approx((0, 0, 0))
    assert kb.pose_at("view", at(5)).position == pytest.approx((0, 0, 0))
    kb.append_poses([qstrr.PoseSample("robot", at(5), (90, 100, 0))], correction=True)
    assert [(e.type, e.time) for e in kb.events(entity="view")] == [
        (e.type, e.time) for e in before]
    # After it, the view goes with the robot: away from the car it was over at 10 s.
    kb.append_poses([qstrr.PoseSample("robot", at(20), (120, 100, 0))])
    assert kb.pose_at("view", at(20)).position == pytest.approx((20, 0, 0))


def test_joint_values_of_an_unknown_entity(kb):
    with pytest.raises(qstrr.QstrrError) as e:
        kb.append_joint_values([("nobody", at(0), 1.0)])
    assert e.value.code == grpc.StatusCode.NOT_FOUND and "nobody" in e.value.message
