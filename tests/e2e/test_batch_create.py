"""CreateEntities (issue 13): many entities in one call and one transaction, all or nothing,
errors naming entities[i].field, bounded in size; followed by the monitor as CreateEntity's are;
from Python (Client.create_entities) and from the command line (qstrr entity import FILE)."""

import datetime
import json
import math

import grpc
import pytest

import qstrr
from conftest import QSTRR_BIN
from qstrr.v1 import entity_pb2

C = grpc.StatusCode
T0 = datetime.datetime(2026, 12, 12, 2, 0, 0)


def at(seconds):
    return T0 + datetime.timedelta(seconds=seconds)


def raises(code, fn, *args, **kwargs):
    with pytest.raises(qstrr.QstrrError) as e:
        fn(*args, **kwargs)
    assert e.value.code == code, e.value
    return e.value.message


def all_ids(kb):
    return sorted(e.id for e in kb.list_entities(without_shapes=True))


def test_create_entities_in_one_call(kb):
    created = kb.create_entities([
        {"concept": "Room", "id": "hall", "label": "hall 2",
         "shape": qstrr.box((0, 0, 0), (20, 12, 4))},
        {"concept": "Chair", "shape": qstrr.box((1, 1, 0), (1.5, 1.5, 1)), "mass": 5},
        entity_pb2.Entity(id="planned", concept_name="Room"),
    ], valid_time=T0)
    assert [e.concept for e in created] == ["Room", "Chair", "Room"]
    assert created[0].id == "hall" and created[0].label == "hall 2"
    assert created[1].id.startswith("chair-")  # generated
    assert all(e.shape is None for e in created)  # left out of the answer
    assert all(e.valid_from.ns == qstrr.to_ns(T0) and e.version == 1 for e in created)
    # One transaction: one record time.
    assert len({e.record_time.ns for e in created}) == 1
    # The derived mass properties come back; the shape is stored.
    assert created[1].attributes.mass == 5 and created[1].attributes.center_of_mass is not None
    assert kb.get_entity("hall").shape.box.max.x == 20
    assert all_ids(kb) == sorted(["hall", created[1].id, "planned"])


@pytest.mark.parametrize("bad, code, message", [
    ({"concept": "Unicorn"}, C.INVALID_ARGUMENT, "entities[2].concept_name: unknown concept"),
    ({"concept": "Chair", "shape": qstrr.box((2, 0, 0), (1, 1, 1))}, C.INVALID_ARGUMENT,
     "entities[2].shape"),
    ({"concept": "Chair", "id": "bad id"}, C.INVALID_ARGUMENT, "entities[2].id: "),
    ({"concept": "Chair", "id": "a"}, C.ALREADY_EXISTS, "entities[2]: entity 'a' already exists"),
    ({"concept": "Chair", "id": "old"}, C.ALREADY_EXISTS,
     "entities[2]: entity 'old' already exists"),
    ({"concept": "Chair", "label": "x" * 2000}, C.INVALID_ARGUMENT,
     "entities[2].label: 2000 bytes, at most 1024"),
])
def test_a_refused_batch_creates_nothing(kb, bad, code, message):
    kb.create_entity("Room", id="old")
    before = all_ids(kb)
    batch = [{"concept": "Chair", "id": "a", "shape": qstrr.box((0, 0, 0), (1, 1, 1))},
             {"concept": "Room", "id": "b", "shape": qstrr.box((0, 0, 0), (5, 5, 3))}, bad,
             {"concept": "Chair", "id": "d"}]
    assert message in raises(code, kb.create_entities, batch)
    assert all_ids(kb) == before
    # Nothing of it was kept: the same ids are free.
    batch[2] = {"concept": "Chair", "id": "c"}
    assert [e.id for e in kb.create_entities(batch)] == ["a", "b", "c", "d"]


def test_the_batch_size_is_bounded(kb):
    boxes = [{"concept": "Cabinet", "id": f"c{i}",
              "shape": qstrr.box((i * 2, 0, 0), (i * 2 + 1, 1, 1))} for i in range(10_001)]
    message = raises(C.RESOURCE_EXHAUSTED, kb.create_entities, boxes)
    assert message == "entities: 10001 in one request; at most 10000"
    assert all_ids(kb) == []
    assert len(kb.create_entities(boxes[:10_000])) == 10_000  # at the limit
    assert kb.get_entity("c9999").shape.box.min.x == 19_998


def test_each_shape_is_held_to_the_shape_limits(qstrrd_factory):
    server = qstrrd_factory(args=["--max_shape_points", "100"])
    with qstrr.Client(server.address) as kb:
        hull = qstrr.convex_hull([(i % 7, i % 5, i % 3) for i in range(101)])
        message = raises(C.RESOURCE_EXHAUSTED, kb.create_entities,
                         [{"concept": "Chair"}, {"concept": "Chair", "shape": hull}])
        assert message.startswith("entities[1].shape.convex_hull: 101 points; at most 100"), message
        assert all_ids(kb) == []


def test_the_monitor_follows_entities_created_in_a_batch(qstrrd, kb):
    kb.create_entities([
        {"concept": "Garage", "id": "garage", "shape": qstrr.box((0, 0, 0), (20, 10, 3))},
        {"concept": "Car", "id": "car", "shape": qstrr.box((-2, -1, 0), (2, 1, 1.5))},
    ], valid_time=T0 - datetime.timedelta(days=1))
    kb.append_poses([qstrr.PoseSample("car", at(s), (-10 + 5 * s, 5, 0.1)) for s in (0, 2)])
    assert [(e.type, e.subject, e.object) for e in kb.events()] == [
        ("onEnter", "car", "garage")]
    # Durable and reloaded: the restarted monitor carries on with them.
    qstrrd.restart()
    with qstrr.Client(qstrrd.address) as again:
        again.append_poses([qstrr.PoseSample("car", at(4), (10, 5, 0.1))])
        assert [e.type for e in again.events()] == ["onEnter", "onStartInside"]


def write_jsonl(path, lines):
    path.write_text("".join(
        (line if isinstance(line, str) else json.dumps(line)) + "\n" for line in lines))
    return str(path)


@pytest.fixture
def cli(qstrrd):
    from test_cli import Cli
    return Cli(QSTRR_BIN, qstrrd.address)


def test_entity_import(cli, kb, tmp_path):
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "tet.off").write_text(
        "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n")
    path = write_jsonl(tmp_path / "things.jsonl", [
        "# the hall and what is in it",
        {"id": "hall", "concept": "Room", "box": [0, 0, 0, 20, 12, 4], "label": "hall 2"},
        "",
        {"id": "chair", "concept": "Chair", "box": [1, 1, 0, 1.5, 1.5, 1], "mass": 5,
         "material": "wood", "friction": 0.4},
        {"id": "crate", "concept": "Box", "mesh": "meshes/tet.off"},
        {"concept": "Cabinet", "oriented_box": [5, 5, 1, 1, 0, 0, 0, 0.5, 0.5, 1]},
        {"id": "planned", "concept": "Room"},
    ])
    out = cli.out("entity", "import", path, "--batch", "2", "--valid-time", "2026-12-12T02:00:00Z")
    assert out == "created 5 entities in 3 batches\n"
    chair = kb.get_entity("chair")
    assert chair.attributes.mass == 5 and chair.attributes.material == "wood"
    assert kb.get_entity("crate").shape.mesh.indices == [0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3]
    assert kb.get_entity("hall").valid_from.ns == qstrr.to_ns(T0)
    assert len(list(kb.list_entities(concept="Cabinet"))) == 1
    # --json: one CreateEntitiesResponse with every entity; from stdin.
    p = cli.run("--json", "entity", "import", "-",
                stdin=json.dumps({"id": "stool", "concept": "Chair"}) + "\n")
    assert [e["id"] for e in json.loads(p.stdout)["entities"]] == ["stool"]


def test_entity_import_errors_name_the_line(cli, kb, tmp_path):
    # A line that does not parse: nothing is sent (exit 2).
    path = write_jsonl(tmp_path / "bad.jsonl", [
        {"id": "a", "concept": "Room"}, {"id": "b", "concept": "Room", "box": [0, 0, 1]}])
    p = cli.run("entity", "import", path, rc=2)
    assert p.stderr == (f"qstrr: {path}:2: \"box\": expected a list of 6 numbers "
                        "(nothing sent)\n"), p.stderr
    assert all_ids(kb) == []
    # A refused batch: the batches before it stay, it and the rest are not created (exit 1).
    path = write_jsonl(tmp_path / "unknown.jsonl", [
        {"id": "a", "concept": "Room"}, {"id": "b", "concept": "Room"},
        {"id": "c", "concept": "Room"}, "# a comment", {"id": "d", "concept": "Unicorn"},
        {"id": "e", "concept": "Room"}])
    p = cli.run("entity", "import", path, "--batch", "2", rc=1)
    assert "qstrr: created 2 entities (lines 1-2) in 1 batch; not the rest" in p.stderr
    assert (f"qstrr: INVALID_ARGUMENT: entities[1].concept_name: unknown concept 'Unicorn' "
            f"({path}:5)") in p.stderr, p.stderr
    assert all_ids(kb) == ["a", "b"]
    p = cli.run("entity", "import", str(tmp_path / "missing.jsonl"), rc=2)
    assert "cannot open" in p.stderr


def test_apply_changes_revises_a_design_in_one_transaction(kb):
    kb.create_entity("Building", id="depot", valid_time=at(0))
    kb.create_entities([
        {"concept": "Room", "id": "store", "building": "depot",
         "shape": qstrr.box((0, 0, 0), (10, 10, 3))},
        {"concept": "Chair", "id": "stool", "label": "stool", "building": "depot"},
        {"concept": "Chair", "id": "bench", "building": "depot"},
    ], valid_time=at(0))
    old = kb.assert_relation("bench", "P", "store", begin=at(0), source="plan")

    def revision(stool_version=1, store_building="depot"):
        return dict(
            update=[{"concept": "Chair", "id": "stool", "label": "tall stool", "building": "depot",
                     "expected_version": stool_version},
                    {"concept": "Room", "id": "store", "building": store_building,
                     "shape": qstrr.box((0, 0, 0), (12, 10, 3))}],
            create=[{"concept": "Chair", "id": "crate", "building": "depot"}],
            delete=[("bench", 1)],
            retract=[old.id],
            relations=[{"subject": "bench", "relation": "P", "object": "store", "begin": at(0),
                        "end": at(60), "source": "plan"},
                       {"subject": "crate", "relation": "P", "object": "store", "begin": at(60)}],
            valid_time=at(60))

    # Refused whole, each naming the change: a stale version, a building changed, an unknown
    # retraction, an update of an entity that does not exist.
    message = raises(C.ABORTED, kb.apply_changes, **revision(stool_version=7))
    assert "entities[1]" in message and "'stool' is at version 1, not 7" in message, message
    message = raises(C.INVALID_ARGUMENT, kb.apply_changes, **revision(store_building="other"))
    assert "entities[2].building_id" in message and "does not move entities" in message, message
    bad = revision()
    bad["retract"] = [old.id, "no-such"]
    message = raises(C.NOT_FOUND, kb.apply_changes, **bad)
    assert message.startswith("retractions[1]: "), message
    bad = revision()
    bad["update"][0]["id"] = "ghost"
    message = raises(C.NOT_FOUND, kb.apply_changes, **bad)
    assert "entities[1]" in message and "ghost" in message, message
    assert kb.get_entity("stool").label == "stool"
    assert all_ids(kb) == ["bench", "depot", "stool", "store"]
    assert [r.id for r in kb.relations(entity="bench")] == [old.id]

    entities, relations = kb.apply_changes(**revision())
    assert [(e.id, e.deleted) for e in entities] == [
        ("crate", False), ("stool", False), ("store", False), ("bench", True)]
    assert entities[1].version == 2 and len(relations) == 2
    assert kb.get_entity("stool", at=at(30)).label == "stool"
    assert kb.get_entity("stool", at=at(90)).label == "tall stool"
    raises(C.NOT_FOUND, kb.get_entity, "bench", at=at(90))
    ended = list(kb.relations(entity="bench"))
    assert len(ended) == 1 and ended[0].end == at(60).replace(tzinfo=datetime.timezone.utc), ended
    then = list(kb.relations(entity="bench", as_of=old.record_time))  # as recorded before
    assert [(r.id, r.end) for r in then] == [(old.id, None)], then
    with pytest.raises(TypeError, match="update\\[0\\] has no id"):
        kb.apply_changes(update=[{"concept": "Chair"}])


def test_apply_changes_attaches_only_what_it_creates(kb):
    wall = qstrr.box((0, 0, 0), (4, 0.2, 2.5))
    kb.create_entity("Wall", id="wall", shape=wall, valid_time=at(0))
    kb.create_entity("Door", id="old-door", shape=qstrr.box((0, 0, 0), (0.9, 0.05, 2)),
                     valid_time=at(0))
    hinge = {"relation": "free_rotation_around_axis", "begin": at(10), "axis": (0, 0, 2),
             "offset": ((1, 0.1, 0), (1, 0, 0, 0))}
    door = {"concept": "Door", "id": "door", "shape": qstrr.box((0, -0.025, 0), (0.9, 0.025, 2))}

    # A stored entity is attached with AssertRelation, not in a batch.
    message = raises(C.INVALID_ARGUMENT, kb.apply_changes,
                     relations=[dict(hinge, subject="old-door", object="wall")])
    assert message.startswith("relations[0]: ") and "'old-door' is not one" in message, message
    # Twice in one batch; a cycle; a rigid attachment with an axis.
    message = raises(C.FAILED_PRECONDITION, kb.apply_changes, create=[door],
                     relations=[dict(hinge, subject="door", object="wall"),
                                dict(hinge, subject="door", object="old-door")],
                     valid_time=at(10))
    assert "relations[1]: 'door' is attached twice in the batch" in message, message
    message = raises(C.FAILED_PRECONDITION, kb.apply_changes,
                     create=[door, dict(door, id="leaf")],
                     relations=[dict(hinge, subject="door", object="leaf"),
                                dict(hinge, subject="leaf", object="door")], valid_time=at(10))
    assert "would close a cycle of attachments: leaf -> door -> leaf" in message, message
    message = raises(C.INVALID_ARGUMENT, kb.apply_changes, create=[door],
                     relations=[{"subject": "door", "relation": "origins_locked",
                                 "object": "wall", "begin": at(10), "axis": (0, 0, 1)}],
                     valid_time=at(10))
    assert "rigid attachment; it has no axis" in message, message
    assert all_ids(kb) == ["old-door", "wall"]

    _, relations = kb.apply_changes(create=[door], relations=[
        dict(hinge, subject="door", object="wall", source="plan")], valid_time=at(10))
    axis = relations[0].proto.attachment.axis
    assert (axis.x, axis.y, axis.z) == (0, 0, 1)  # normalised
    assert kb.pose_at("door", at(11)).position == pytest.approx((1, 0.1, 0))
    kb.append_joint_values([("door", at(20), math.pi)])
    turned = kb.pose_at("door", at(20))
    assert turned.position == pytest.approx((1, 0.1, 0))
    assert turned.orientation == pytest.approx((0, 0, 0, 1), abs=1e-12)
