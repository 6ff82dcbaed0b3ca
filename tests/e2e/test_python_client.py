"""Every RPC of qstrr.v1 through the Python client (qstrr.Client) against a real qstrrd.

Covers round trips of every shape kind and attribute, pagination, subconcept and
relation-hierarchy filters, valid-time and as-of (record-time) reads of entities, poses and
relations, pose interpolation, and ontology extensions that persist across a restart.
"""

import datetime as dt
import math
import re
import subprocess
import sys

import grpc
import pytest

import qstrr
from conftest import REPO_ROOT
from qstrr.v1 import entity_pb2, pose_pb2, relation_pb2

S = 1_000_000_000  # ns per second
# A valid time with all nine digits, so that nanoseconds are seen to survive.
T0 = 1_735_689_600 * S + 123_456_789  # 2025-01-01T00:00:00.123456789Z
# When the entities that get samples or relations begin to exist: an hour before T0 (an entity
# exists from its valid_from; nothing is stored of it before).
BORN = T0 - 3600 * S
UTC = dt.timezone.utc


def ids(records):
    return [r.id for r in records]


def raises(code, fn, *args, **kwargs):
    with pytest.raises(qstrr.QstrrError) as info:
        r = fn(*args, **kwargs)
        if hasattr(r, "__next__"):
            list(r)
    assert info.value.code == code, info.value
    return info.value


# --- Health and the ontology --------------------------------------------------------------------

def test_health(kb):
    assert kb.health() == "SERVING"


def test_ontology_reads(kb):
    o = kb.ontology()
    assert o.version == 0
    names = {c.name for c in o.concepts}
    assert {"Room", "Chair", "Furniture", "Camera", "CameraRangeSpace", "Robot"} <= names
    assert {"DC", "EC", "PO", "EQ", "TPP", "TPPi", "NTPP", "NTPPi", "P", "PP"} <= {
        r.name for r in o.relation_types}
    assert {"onEnter", "onLeave", "onStartInside", "onStopInside"} <= {
        e.name for e in o.event_types}

    chair = kb.concept("Chair")
    assert "Furniture" in chair.parents
    assert chair.qualitative_type == "REAL_PHYSICAL_OBJECT"
    # Inherited, not declared.
    assert kb.concept("CameraRangeSpace").qualitative_type == "RANGE_SPACE"
    # What blocks cameras' lines of sight: walls and doors, not windows, chairs or rooms.
    assert [kb.concept(c).opaque for c in ("Wall", "Door", "Pillar", "Shelf")] == [True] * 4
    assert [kb.concept(c).opaque for c in ("Window", "Chair", "Room")] == [False] * 3
    assert o.concept("Room").qualitative_type == "EMPTY_SPACE"

    assert kb.is_a("Chair", "PhysicalObject")
    assert kb.is_a("Desk", "Furniture")  # through Table
    assert kb.is_a("Chair", "Chair")  # reflexive
    assert not kb.is_a("Room", "PhysicalObject")
    assert not kb.is_a("Furniture", "Chair")

    under = {c.name for c in kb.concepts(under="Furniture")}
    assert {"Furniture", "Chair", "Table", "Desk", "Cabinet"} <= under
    assert "Room" not in under and "PhysicalObject" not in under
    strict = {c.name for c in kb.concepts(under="Furniture", strict=True)}
    assert strict == under - {"Furniture"}
    assert len(kb.concepts()) == len(o.concepts)

    tpp = kb.relation_type("TPP")
    assert tpp.parents == ("PP",)
    assert tpp.family == "TOPOLOGICAL"
    assert tpp.inverse_of == "TPPi"
    assert tpp.irreflexive and not tpp.reflexive
    assert kb.relation_type("TPPi").inverse_of == "TPP"  # declared on one side, reported on both
    assert kb.relation_type("above").family == "SEMANTIC"
    assert kb.relation_type("origins_locked").family == "QUANTITATIVE"
    assert kb.relation_type("EC").symmetric

    under_p = {r.name for r in kb.relation_types(under="P")}
    assert {"P", "PP", "TPP", "NTPP", "EQ"} <= under_p
    assert not under_p & {"DC", "EC", "PO", "TPPi", "above"}
    assert {r.name for r in kb.relation_types(under="P", strict=True)} == under_p - {"P"}
    assert {"TPP", "NTPP", "EC", "PO", "EQ"} <= {r.name for r in kb.relation_types(under="C")}
    assert "DC" not in {r.name for r in kb.relation_types(under="C")}

    on_enter = next(e for e in kb.event_types() if e.name == "onEnter")
    assert on_enter.sequence == ("DC", "EC", "PO")

    text = kb.export_ontology()
    assert text.version == 0
    assert re.search(r"^concept Chair\b", text.text, re.M), text.text[:500]
    assert re.search(r"^relation TPP\b", text.text, re.M)
    assert re.search(r"^event onEnter\b", text.text, re.M)


def test_ontology_extensions_are_versioned_and_persist_across_restart(qstrrd):
    with qstrr.Client(qstrrd.address) as kb:
        v1 = kb.add_concept("Armchair", "Chair", doc="A chair with arms.")
        v2 = kb.add_relation_type("hangs_on", family="SEMANTIC", irreflexive=True,
                                  inverse_of="", doc="Hangs on a wall.")
        v3 = kb.add_event_type("onPassThrough", ["DC", "EC", "PO", "EC", "DC"],
                               subject_concept="Robot", object_concept="Room")
        v4 = kb.add_concept("Gallery", ["Room"], qualitative_type="EMPTY_SPACE")
        assert [v.version for v in (v1, v2, v3, v4)] == [1, 2, 3, 4]
        times = [v.record_time.ns for v in (v1, v2, v3, v4)]
        assert times == sorted(times) and len(set(times)) == 4

        def check(kb):
            o = kb.ontology()
            assert o.version == 4
            armchair = kb.concept("Armchair")
            assert armchair.parents == ("Chair",)
            assert armchair.qualitative_type == "REAL_PHYSICAL_OBJECT"
            assert armchair.doc == "A chair with arms."
            assert kb.is_a("Armchair", "Furniture")
            assert "Armchair" in {c.name for c in kb.concepts(under="Chair")}
            hangs = kb.relation_type("hangs_on")
            assert hangs.family == "SEMANTIC" and hangs.irreflexive
            e = next(e for e in kb.event_types() if e.name == "onPassThrough")
            assert e.sequence == ("DC", "EC", "PO", "EC", "DC")
            assert (e.subject_concept, e.object_concept) == ("Robot", "Room")
            # As of a record time: the ontology as it was then.
            at1 = kb.ontology(as_of=v1.record_time)
            assert at1.version == 1
            assert at1.concept("Armchair") and not at1.relation_type("hangs_on")
            at0 = kb.ontology(as_of=v1.record_time.ns - 1)
            assert at0.version == 0 and at0.concept("Armchair") is None
            assert kb.export_ontology(as_of=v2.record_time).version == 2
            assert "Armchair" not in {c.name for c in kb.concepts(as_of=v1.record_time.ns - 1)}
            raises(grpc.StatusCode.NOT_FOUND, kb.concept, "Gallery", as_of=v3.record_time)
            text = kb.export_ontology()
            assert text.version == 4
            for name in ("Armchair", "hangs_on", "onPassThrough", "Gallery"):
                assert name in text.text
            return text.text

        before = check(kb)
        kb.create_entity("Armchair", id="armchair-1")

    assert qstrrd.terminate() == 0
    qstrrd.restart()
    with qstrr.Client(qstrrd.address) as kb:
        assert check(kb) == before
        assert ids(kb.list_entities(concept="Chair")) == ["armchair-1"]
        # The next extension continues the numbering.
        assert kb.add_concept("Recliner", "Armchair").version == 5


# --- Entities -----------------------------------------------------------------------------------

SHAPES = {
    "box": qstrr.box((-1.5, 0.0, 0.25), (2.0, 3.0, 2.75)),
    "oriented_box": qstrr.oriented_box((1.0, 2.0, 0.5), (0.5, 0.25, 0.125),
                                       (0.5, 0.5, 0.5, 0.5)),
    "convex_hull": qstrr.convex_hull([(0, 0, 0), (1.1, 0, 0), (0, 1.3, 0), (0, 0, 0.7),
                                      (0.2, 0.2, 0.2)]),
    "extruded_polygon": qstrr.extruded_polygon(
        [([(0, 0), (10, 0), (10, 8), (0, 8)], [[(1, 1), (3, 1), (3, 2)], [(5, 5), (6, 5),
                                                                          (6, 6), (5, 6)]]),
         [(20, 0), (24.5, 0), (22, 3.3)]], 0.0, 2.8),
    "frustum": qstrr.frustum(math.radians(70), math.radians(50), 0.1, 12.5, apex=(0.1, 0, 0.05),
                             orientation=(0.5, -0.5, 0.5, -0.5)),
    "mesh_f64": qstrr.mesh([(0, 0, 0), (1.1, 0, 0), (0, 1.1, 0), (0, 0, 1.1)],
                           [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]),
    "mesh_f32": qstrr.mesh([(0, 0, 0), (0.1, 0, 0), (0, 0.1, 0), (0, 0, 0.1)],
                           [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)], single_precision=True),
}


@pytest.mark.parametrize("kind", sorted(SHAPES))
def test_every_shape_kind_round_trips(kb, kind):
    shape = SHAPES[kind]
    created = kb.create_entity("Box", id=f"shape-{kind}", shape=shape)
    assert created.shape == shape
    got = kb.get_entity(f"shape-{kind}")
    assert got.shape == shape, f"sent:\n{shape}\ngot:\n{got.shape}"
    assert qstrr.shape_kind(got.shape) == kind.split("_f")[0]
    listed = next(kb.list_entities(concept="Box"))
    assert listed.shape == shape
    if kind.startswith("mesh"):
        assert len(qstrr.vertices(got.shape)) == 4
        assert qstrr.triangles(got.shape) == [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
        if kind == "mesh_f32":
            assert len(got.shape.mesh.vertices_f32) == 12 and not got.shape.mesh.vertices_f64
        else:
            assert len(got.shape.mesh.vertices_f64) == 12 and not got.shape.mesh.vertices_f32


def test_entity_without_shape_or_attributes(kb):
    e = kb.create_entity("Person", id="p1")
    assert e.shape is None and e.kind is None
    assert e.attributes == qstrr.Attributes()
    assert e.label == ""
    assert kb.get_entity("p1").shape is None


def test_every_attribute_round_trips(kb):
    inertia = (0.5, 0.01, -0.02, 0.01, 0.75, 0.0, -0.02, 0.0, 1.25)
    e = kb.create_entity("Chair", id="chair-a", label="Eames DSW", shape=SHAPES["box"],
                         mass=4.25, center_of_mass=(0.1, -0.2, 0.45), inertia=inertia,
                         material="polypropylene", friction=0.6, restitution=0.3,
                         valid_time=T0)
    want = qstrr.Attributes(4.25, (0.1, -0.2, 0.45), inertia, "polypropylene", 0.6, 0.3)
    for got in (e, kb.get_entity("chair-a")):
        assert got.id == "chair-a"
        assert got.concept == "Chair"
        assert got.label == "Eames DSW"
        assert got.attributes == want
        assert got.qualitative_type == "REAL_PHYSICAL_OBJECT"
        assert got.valid_from.ns == T0
        assert got.record_time is not None and got.version == 1
    # Zero is a value, not "unknown".
    z = kb.create_entity("Chair", id="chair-z", attributes={"mass": 0.0, "friction": 0.0,
                                                             "restitution": 0.0})
    assert kb.get_entity(z.id).attributes == qstrr.Attributes(mass=0.0, friction=0.0,
                                                              restitution=0.0)
    # The inertia may be given as a 3x3 nested list.
    n = kb.create_entity("Chair", id="chair-n", inertia=[[1, 0, 0], [0, 2, 0], [0, 0, 3]])
    assert kb.get_entity(n.id).attributes.inertia == (1, 0, 0, 0, 2, 0, 0, 0, 3)
    assert kb.get_entity("chair-a", as_of=e.record_time).attributes == want
    # A range space has its qualitative type from its concept.
    v = kb.create_entity("CameraRangeSpace", id="view", shape=SHAPES["frustum"])
    assert v.qualitative_type == "RANGE_SPACE"


def test_generated_ids(kb):
    a = kb.create_entity("Chair", valid_time=BORN)
    b = kb.create_entity("Chair", valid_time=BORN)
    assert a.id and b.id and a.id != b.id
    assert re.fullmatch(r"[A-Za-z0-9_.:-]{1,128}", a.id)
    assert kb.get_entity(a.id).concept == "Chair"
    r = kb.assert_relation(a.id, "EC", b.id, begin=T0)
    assert r.id and re.fullmatch(r"[A-Za-z0-9_.:-]{1,128}", r.id)


def test_times_in_and_out(kb):
    naive = dt.datetime(2025, 6, 1, 12, 0, 0, 250000)
    aware = dt.datetime(2025, 6, 1, 14, 0, 0, 250000, tzinfo=dt.timezone(dt.timedelta(hours=2)))
    a = kb.create_entity("Chair", id="t-naive", valid_time=naive)
    b = kb.create_entity("Chair", id="t-aware", valid_time=aware)
    c = kb.create_entity("Chair", id="t-ns", valid_time=qstrr.to_ns(naive) + 7)
    assert a.valid_from == b.valid_from == naive.replace(tzinfo=UTC)
    assert a.valid_from.ns == b.valid_from.ns == c.valid_from.ns - 7
    assert isinstance(c.valid_from, dt.datetime) and c.valid_from.tzinfo is not None
    assert c.valid_from.nanosecond == 7
    # A returned Time goes back in with its nanoseconds.
    assert kb.get_entity("t-ns", at=c.valid_from).id == "t-ns"
    raises(grpc.StatusCode.NOT_FOUND, kb.get_entity, "t-ns", at=c.valid_from.ns - 1)


def test_update_delete_and_history(kb):
    box = SHAPES["box"]
    v1 = kb.create_entity("Chair", id="c1", label="A", shape=box, mass=5.0)
    v2 = kb.update_entity("c1", label="B")
    assert (v2.label, v2.concept, v2.shape, v2.attributes.mass) == ("B", "Chair", box, 5.0)
    assert v2.version == 2 and v2.record_time.ns > v1.record_time.ns
    hull = SHAPES["convex_hull"]
    v3 = kb.update_entity("c1", shape=hull)
    assert (v3.label, v3.shape, v3.attributes.mass) == ("B", hull, 5.0)
    v4 = kb.update_entity("c1", attributes=qstrr.Attributes(mass=6.5, material="oak"))
    assert v4.attributes == qstrr.Attributes(mass=6.5, material="oak")
    assert v4.shape == hull
    v5 = kb.update_entity("c1", concept="Bench", shape=None)
    assert v5.concept == "Bench" and v5.shape is None and v5.label == "B"
    assert kb.get_entity("c1") == v5
    assert ids(kb.list_entities(concept="Bench")) == ["c1"]
    assert ids(kb.list_entities(concept="Chair")) == []

    gone = kb.delete_entity("c1")
    assert gone.record_time.ns > v5.record_time.ns
    e = raises(grpc.StatusCode.NOT_FOUND, kb.get_entity, "c1")
    assert "c1" in e.message
    assert ids(kb.list_entities()) == []
    history = kb.entity_history("c1")
    assert [h.version for h in history] == [1, 2, 3, 4, 5, 6]
    assert [h.deleted for h in history] == [False] * 5 + [True]
    assert [h.label for h in history[:5]] == ["A", "B", "B", "B", "B"]
    assert history[0].shape == box and history[2].shape == hull
    times = [h.record_time.ns for h in history]
    assert times == sorted(times) and len(set(times)) == 6
    # Ids are not reused after a delete.
    raises(grpc.StatusCode.ALREADY_EXISTS, kb.create_entity, "Chair", id="c1")
    # The history as of an earlier record time stops there.
    assert len(kb.entity_history("c1", as_of=v3.record_time)) == 3


def test_entity_valid_time_reads(kb):
    kb.create_entity("Chair", id="vt", label="v1", valid_time=T0)
    kb.update_entity("vt", label="v2", valid_time=T0 + 10 * S)
    kb.delete_entity("vt", valid_time=T0 + 20 * S)
    assert kb.get_entity("vt", at=T0).label == "v1"
    assert kb.get_entity("vt", at=T0 + 10 * S - 1).label == "v1"
    assert kb.get_entity("vt", at=T0 + 10 * S).label == "v2"  # [begin, end): half-open
    assert kb.get_entity("vt", at=T0 + 20 * S - 1).label == "v2"
    assert kb.get_entity("vt", at=T0 + 10 * S).valid_from.ns == T0 + 10 * S
    raises(grpc.StatusCode.NOT_FOUND, kb.get_entity, "vt", at=T0 - 1)
    raises(grpc.StatusCode.NOT_FOUND, kb.get_entity, "vt", at=T0 + 20 * S)
    raises(grpc.StatusCode.NOT_FOUND, kb.get_entity, "vt")
    assert [e.label for e in kb.list_entities(at=T0 + 5 * S)] == ["v1"]
    assert [e.label for e in kb.list_entities(at=T0 + 15 * S)] == ["v2"]
    assert ids(kb.list_entities(at=T0 + 25 * S)) == []
    assert ids(kb.list_entities(at=T0 - 1)) == []


def test_entity_as_of_reads(kb):
    r1 = kb.create_entity("Chair", id="audit", label="first").record_time
    r2 = kb.update_entity("audit", label="second").record_time
    r3 = kb.delete_entity("audit").record_time
    assert r1.ns < r2.ns < r3.ns
    raises(grpc.StatusCode.NOT_FOUND, kb.get_entity, "audit", as_of=r1.ns - 1)
    assert kb.get_entity("audit", as_of=r1).label == "first"
    assert kb.get_entity("audit", as_of=r2.ns - 1).label == "first"
    assert kb.get_entity("audit", as_of=r2).label == "second"
    raises(grpc.StatusCode.NOT_FOUND, kb.get_entity, "audit", as_of=r3)
    assert [e.label for e in kb.list_entities(as_of=r1)] == ["first"]
    assert [e.label for e in kb.list_entities(as_of=r2)] == ["second"]
    assert ids(kb.list_entities(as_of=r3)) == []
    assert ids(kb.list_entities(as_of=r1.ns - 1)) == []
    assert [h.label for h in kb.entity_history("audit", as_of=r2)] == ["first", "second"]
    # As of a datetime (microseconds) well after the delete.
    raises(grpc.StatusCode.NOT_FOUND, kb.get_entity, "audit",
           as_of=dt.datetime.now(UTC) + dt.timedelta(seconds=1))


def test_entity_retroactive_update_both_times(kb):
    """Valid time and record time together: a version inserted into the past is seen at that
    valid time now, and not as of before it was recorded."""
    kb.create_entity("Chair", id="bt", label="v1", valid_time=T0)
    r2 = kb.update_entity("bt", label="v2", valid_time=T0 + 10 * S).record_time
    r3 = kb.update_entity("bt", label="v1.5", valid_time=T0 + 5 * S).record_time
    assert r3.ns > r2.ns
    assert kb.get_entity("bt", at=T0 + 7 * S).label == "v1.5"
    assert kb.get_entity("bt", at=T0 + 7 * S, as_of=r2).label == "v1"
    assert kb.get_entity("bt", at=T0 + 12 * S).label == "v2"
    assert kb.get_entity("bt", at=T0 + 2 * S).label == "v1"
    assert kb.get_entity("bt").label == "v2"  # the latest in valid time
    assert [e.label for e in kb.list_entities(at=T0 + 7 * S)] == ["v1.5"]
    assert [e.label for e in kb.list_entities(at=T0 + 7 * S, as_of=r2)] == ["v1"]
    assert [h.label for h in kb.entity_history("bt")] == ["v1", "v2", "v1.5"]


def test_list_entities_pages_and_subconcepts(kb):
    made = {"Chair": 9, "Desk": 6, "Cabinet": 4, "Room": 5, "Camera": 3}
    for concept, n in made.items():
        for i in range(n):
            kb.create_entity(concept, id=f"{concept.lower()}-{i:02d}", shape=SHAPES["box"])
    all_ids = sorted(f"{c.lower()}-{i:02d}" for c, n in made.items() for i in range(n))
    # The generator follows the pages; ids come in ascending order, each once.
    assert ids(kb.list_entities(page_size=4)) == all_ids
    assert ids(kb.list_entities()) == all_ids

    # The pages themselves.
    pages, token = [], ""
    while True:
        r = kb.entity_stub.ListEntities(entity_pb2.ListEntitiesRequest(page_size=4,
                                                                       page_token=token))
        pages.append([e.id for e in r.entities])
        token = r.next_page_token
        if not token:
            break
    assert len(pages) == math.ceil(len(all_ids) / 4)
    assert all(len(p) == 4 for p in pages[:-1]) and 1 <= len(pages[-1]) <= 4
    assert [i for p in pages for i in p] == all_ids

    furniture = ids(kb.list_entities(concept="Furniture", page_size=5))
    assert furniture == sorted(i for i in all_ids if i.split("-")[0] in ("chair", "desk",
                                                                        "cabinet"))
    assert ids(kb.list_entities(concept="Table")) == [i for i in all_ids if i.startswith("desk")]
    assert ids(kb.list_entities(concept="Desk")) == [i for i in all_ids if i.startswith("desk")]
    # Chair is-a Furniture and is-a OPI: the concept hierarchy is a DAG.
    assert ids(kb.list_entities(concept="OPI")) == [i for i in all_ids if i.startswith("chair")]
    assert ids(kb.list_entities(concept="Space")) == [i for i in all_ids if i.startswith("room")]
    assert ids(kb.list_entities(concept="Vehicle")) == []
    # An extension's subconcepts are found too.
    kb.add_concept("Stool", "Chair")
    kb.create_entity("Stool", id="chair-zz-stool")
    assert ids(kb.list_entities(concept="Chair"))[-1] == "chair-zz-stool"

    lean = list(kb.list_entities(concept="Room", without_shapes=True))
    assert len(lean) == 5 and all(e.shape is None for e in lean)
    assert all(e.shape == SHAPES["box"] for e in kb.list_entities(concept="Room"))


# --- Poses --------------------------------------------------------------------------------------

def yaw(angle):
    return (math.cos(angle / 2), 0.0, 0.0, math.sin(angle / 2))


def close(a, b, tol=1e-9):
    return all(abs(x - y) <= tol for x, y in zip(a, b, strict=True))


def test_poses_append_read_and_interpolate(kb):
    kb.create_entity("Robot", id="r1", valid_time=BORN)
    samples = [
        qstrr.PoseSample("r1", T0, (0, 0, 0), yaw(0), "map"),
        qstrr.PoseSample("r1", T0 + S, (2, 0, 0), yaw(math.pi / 2), "map"),
        qstrr.PoseSample("r1", T0 + 2 * S, (2, 2, 1), yaw(math.pi), "map"),
    ]
    ack = kb.append_poses(samples, batch_id=42)
    assert (ack.batch_id, ack.accepted) == (42, 3) and ack.record_time is not None

    # Between two samples: linear in position, slerp in orientation.
    p = kb.pose_at("r1", T0 + S // 2)
    assert p.interpolated and p.entity == "r1" and p.frame == "map"
    assert p.time.ns == T0 + S // 2
    assert close(p.position, (1, 0, 0))
    assert close(p.orientation, yaw(math.pi / 4))
    p = kb.pose_at("r1", T0 + S + S // 4)
    assert close(p.position, (2, 0.5, 0.25))
    assert close(p.orientation, yaw(math.pi / 2 + math.pi / 8))
    # At a sample: the sample.
    p = kb.pose_at("r1", T0 + S)
    assert not p.interpolated and close(p.position, (2, 0, 0))
    # After the newest: held.
    p = kb.pose_at("r1", T0 + 100 * S)
    assert not p.interpolated and close(p.position, (2, 2, 1))
    assert close(p.orientation, yaw(math.pi), 1e-12)
    # Before the first: OUT_OF_RANGE.
    raises(grpc.StatusCode.OUT_OF_RANGE, kb.pose_at, "r1", T0 - 1)

    got = list(kb.poses("r1"))
    assert [s.time.ns for s in got] == [T0, T0 + S, T0 + 2 * S]
    for g, s in zip(got, samples):
        assert g.position == s.position and close(g.orientation, s.orientation, 1e-15)
        assert g.frame == "map" and g.record_time.ns == ack.record_time.ns
    # Windows are half-open.
    assert [s.time.ns for s in kb.poses("r1", begin=T0 + S, end=T0 + 2 * S)] == [T0 + S]
    assert [s.time.ns for s in kb.poses("r1", begin=T0 + 1)] == [T0 + S, T0 + 2 * S]
    assert [s.time.ns for s in kb.poses("r1", end=T0 + 1)] == [T0]
    assert list(kb.poses("r1", begin=T0 + 3 * S)) == []

    # One at a time, newer than the newest.
    kb.append_pose("r1", T0 + 3 * S, (3, 3, 1), frame="odom")
    assert kb.pose_at("r1", T0 + 3 * S).frame == "odom"
    raises(grpc.StatusCode.FAILED_PRECONDITION, kb.append_pose, "r1", T0 + 3 * S, (0, 0, 0))


def test_poses_pages(kb):
    kb.create_entity("Robot", id="r2", valid_time=BORN)
    samples = [qstrr.PoseSample("r2", T0 + i * 1000, (i, 0, 0)) for i in range(250)]
    kb.append_poses(samples)
    assert [s.position[0] for s in kb.poses("r2", page_size=7)] == list(range(250))
    r = kb.pose_stub.ListPoses(pose_pb2.ListPosesRequest(entity_id="r2", page_size=100))
    assert len(r.samples) == 100 and r.next_page_token
    r = kb.pose_stub.ListPoses(pose_pb2.ListPosesRequest(entity_id="r2", page_size=100,
                                                         page_token=r.next_page_token))
    assert [s.pose.position.x for s in r.samples] == list(range(100, 200))


def test_pose_corrections_and_as_of(kb):
    kb.create_entity("Robot", id="r3", valid_time=BORN)
    a1 = kb.append_poses([qstrr.PoseSample("r3", T0 + i * S, (i, 0, 0)) for i in range(4)])
    r1 = a1.record_time
    # A correction supersedes the sample at the same valid time...
    a2 = kb.append_poses([qstrr.PoseSample("r3", T0 + S, (1, 0.5, 0))], correction=True)
    r2 = a2.record_time
    assert r2.ns > r1.ns
    now = list(kb.poses("r3"))
    assert [s.time.ns for s in now] == [T0 + i * S for i in range(4)]  # superseded, not doubled
    assert now[1].position == (1, 0.5, 0) and now[1].record_time.ns == r2.ns
    then = list(kb.poses("r3", as_of=r1))
    assert then[1].position == (1, 0, 0)
    assert kb.pose_at("r3", T0 + S).position == (1, 0.5, 0)
    assert kb.pose_at("r3", T0 + S, as_of=r1).position == (1, 0, 0)
    assert close(kb.pose_at("r3", T0 + S // 2).position, (0.5, 0.25, 0))
    assert close(kb.pose_at("r3", T0 + S // 2, as_of=r1).position, (0.5, 0, 0))
    # ... or inserts into the past, before the first sample too.
    a3 = kb.append_poses([qstrr.PoseSample("r3", T0 - S, (-1, 0, 0)),
                          qstrr.PoseSample("r3", T0 + S // 2, (0.5, 1, 0))], correction=True)
    assert a3.accepted == 2
    assert [s.time.ns for s in kb.poses("r3")] == [T0 - S, T0, T0 + S // 2] + [
        T0 + i * S for i in range(1, 4)]
    assert len(list(kb.poses("r3", as_of=r2))) == 4
    assert close(kb.pose_at("r3", T0 - S // 2).position, (-0.5, 0, 0))
    raises(grpc.StatusCode.OUT_OF_RANGE, kb.pose_at, "r3", T0 - S // 2, as_of=r2)
    with pytest.raises(qstrr.QstrrError) as info:  # no samples at all as of then
        kb.pose_at("r3", T0, as_of=r1.ns - 1)
    assert info.value.code in (grpc.StatusCode.OUT_OF_RANGE, grpc.StatusCode.NOT_FOUND)
    # Without the flag, the past is refused.
    raises(grpc.StatusCode.FAILED_PRECONDITION, kb.append_poses,
           [qstrr.PoseSample("r3", T0 + S, (9, 9, 9))])
    assert kb.pose_at("r3", T0 + S).position == (1, 0.5, 0)


def test_stream_poses(kb):
    kb.create_entity("Robot", id="ra", valid_time=BORN)
    kb.create_entity("Robot", id="rb", valid_time=BORN)

    def batches():
        for b in range(20):
            yield [qstrr.PoseSample(e, T0 + (b * 25 + i) * 1_000_000, (b, i, k), frame="map")
                   for i in range(25) for k, e in enumerate(("ra", "rb"))]

    acks = list(kb.stream_poses(batches()))
    assert [a.batch_id for a in acks] == list(range(1, 21))
    assert all(a.accepted == 50 for a in acks)
    times = [a.record_time.ns for a in acks]
    assert times == sorted(times)
    for k, e in enumerate(("ra", "rb")):
        got = list(kb.poses(e))
        assert [s.time.ns for s in got] == [T0 + j * 1_000_000 for j in range(500)]
        assert [s.position for s in got] == [(b, i, k) for b in range(20) for i in range(25)]

    # Own batch ids and per-batch correction flags.
    acks = list(kb.stream_poses([
        qstrr.Batch([qstrr.PoseSample("ra", T0 + 10 * S, (0, 0, 0))], batch_id=1000),
        qstrr.Batch([qstrr.PoseSample("ra", T0, (7, 7, 7))], correction=True, batch_id=1001),
    ]))
    assert [(a.batch_id, a.accepted) for a in acks] == [(1000, 1), (1001, 1)]
    assert kb.pose_at("ra", T0).position == (7, 7, 7)

    # A refused batch ends the stream with its error; the ones before it stay.
    def with_stale():
        yield [qstrr.PoseSample("rb", T0 + 20 * S, (1, 1, 1))]
        yield [qstrr.PoseSample("rb", T0 + 19 * S, (2, 2, 2))]  # older than the newest
        yield [qstrr.PoseSample("rb", T0 + 21 * S, (3, 3, 3))]

    got = []
    with pytest.raises(qstrr.QstrrError) as info:
        for a in kb.stream_poses(with_stale()):
            got.append(a.batch_id)
    assert info.value.code == grpc.StatusCode.FAILED_PRECONDITION
    assert got == [1]
    assert [s.time.ns for s in kb.poses("rb", begin=T0 + 19 * S)] == [T0 + 20 * S]


def test_stream_stopped_early_by_the_caller(kb):
    kb.create_entity("Robot", id="rc", valid_time=BORN)
    batches = ([qstrr.PoseSample("rc", T0 + b * S, (b, 0, 0))] for b in range(1000))
    stream = kb.stream_poses(batches)
    first = [next(stream) for _ in range(3)]
    stream.close()  # cancels the call
    assert [a.batch_id for a in first] == [1, 2, 3]
    n = len(list(kb.poses("rc")))
    assert 3 <= n <= 1000
    assert kb.health() == "SERVING"


# --- Relations ----------------------------------------------------------------------------------

@pytest.fixture
def scene(kb):
    for concept, i in [("Room", "room"), ("Chair", "chair"), ("Desk", "desk"),
                       ("CameraRangeSpace", "view"), ("Camera", "cam"), ("Wall", "wall")]:
        kb.create_entity(concept, id=i, valid_time=BORN)
    return kb


def test_relations_round_trip_and_hierarchy_filters(scene):
    kb = scene
    tpp = kb.assert_relation("chair", "TPP", "room", begin=T0, source="test")
    ntpp = kb.assert_relation("desk", "NTPP", "room", begin=T0, end=T0 + 60 * S, id="desk-in")
    ec = kb.assert_relation("view", "EC", "wall", begin=T0 + 30 * S, source="design")
    locked = kb.assert_relation("view", "origins_locked", "cam", begin=T0)
    assert (tpp.subject, tpp.relation, tpp.object) == ("chair", "TPP", "room")
    assert tpp.begin.ns == T0 and tpp.end is None and tpp.source == "test"
    assert tpp.version == 1 and tpp.record_time is not None and not tpp.retracted
    assert ntpp.id == "desk-in" and ntpp.end.ns == T0 + 60 * S

    def rel(**kw):
        return sorted(r.id for r in kb.relations(**kw))

    assert rel() == sorted(r.id for r in (tpp, ntpp, ec, locked))
    assert rel(relation="P") == sorted([tpp.id, ntpp.id])  # P finds TPP and NTPP
    assert rel(relation="PP") == sorted([tpp.id, ntpp.id])
    assert rel(relation="TPP") == [tpp.id]
    assert rel(relation="NTPP") == [ntpp.id]
    assert rel(relation="C") == sorted([tpp.id, ntpp.id, ec.id])  # every RCC-8 but DC is a C
    assert rel(relation="DR") == [ec.id]
    assert rel(relation="O") == sorted([tpp.id, ntpp.id])
    assert rel(relation="DC") == []
    assert rel(relation="TPPi") == []
    assert rel(relation="origins_locked") == [locked.id]
    assert rel(entity="room") == sorted([tpp.id, ntpp.id])  # as object
    assert rel(entity="view") == sorted([ec.id, locked.id])  # as subject
    assert rel(entity="room", relation="TPP") == [tpp.id]
    # Windows: intervals are half-open and an unset end is open.
    assert rel(begin=T0 + 60 * S) == sorted([tpp.id, ec.id, locked.id])
    assert rel(begin=T0 + 60 * S - 1, end=T0 + 60 * S) == sorted(
        [tpp.id, ntpp.id, ec.id, locked.id])
    assert rel(end=T0 + 30 * S) == sorted([tpp.id, ntpp.id, locked.id])
    assert rel(end=T0) == []
    assert rel(begin=T0 - 10 * S, end=T0 + 1) == sorted([tpp.id, ntpp.id, locked.id])
    got = next(kb.relations(relation="NTPP"))
    assert got == ntpp
    # A relation type added to the ontology is filtered by its place in the hierarchy.
    kb.add_relation_type("snugly_inside", parents="NTPP")
    snug = kb.assert_relation("chair", "snugly_inside", "room", begin=T0 + 90 * S)
    assert snug.id in rel(relation="P") and snug.id in rel(relation="NTPP")


def test_relation_pages(scene):
    kb = scene
    made = sorted(kb.assert_relation("chair", "TPP", "room", begin=T0 + i * S).id
                  for i in range(23))
    assert sorted(r.id for r in kb.relations(page_size=5)) == made
    r = kb.relation_stub.ListRelations(relation_pb2.ListRelationsRequest(page_size=5))
    assert len(r.assertions) == 5 and r.next_page_token
    n, token = 0, ""
    while True:
        r = kb.relation_stub.ListRelations(relation_pb2.ListRelationsRequest(
            page_size=5, page_token=token))
        n += 1
        token = r.next_page_token
        if not token:
            break
    assert n == 5


def test_relation_retraction_and_as_of(scene):
    kb = scene
    a = kb.assert_relation("chair", "TPP", "room", begin=T0, id="claim")
    kb.assert_relation("desk", "NTPP", "room", begin=T0, id="other")
    r1 = a.record_time
    r2 = kb.retract_relation("claim")
    assert r2.ns > r1.ns
    assert [r.id for r in kb.relations(relation="TPP")] == []
    hist = [r for r in kb.relations(include_retracted=True) if r.id == "claim"]
    assert len(hist) == 1 and hist[0].retracted_at.ns == r2.ns and hist[0].retracted
    assert [r.id for r in kb.relations(relation="TPP", as_of=r1)] == ["claim"]
    assert next(kb.relations(relation="TPP", as_of=r1)).retracted_at is None
    assert [r.id for r in kb.relations(relation="TPP", as_of=r2.ns - 1)] == ["claim"]
    assert [r.id for r in kb.relations(relation="TPP", as_of=r2)] == []
    assert [r.id for r in kb.relations(as_of=r1.ns - 1)] == []
    assert sorted(r.id for r in kb.relations()) == ["other"]
    raises(grpc.StatusCode.ALREADY_EXISTS, kb.assert_relation, "chair", "TPP", "room",
           begin=T0, id="claim")


def test_errors_carry_code_and_message(kb):
    with pytest.raises(qstrr.QstrrError) as info:
        kb.get_entity("no-such-entity")
    e = info.value
    assert e.code == grpc.StatusCode.NOT_FOUND
    assert "no-such-entity" in e.message
    assert e.method == "GetEntity"
    assert "NOT_FOUND" in str(e)


def test_example_design_tool_runs(qstrrd):
    script = REPO_ROOT / "clients" / "python" / "examples" / "design_tool.py"
    r = subprocess.run([sys.executable, str(script), "--server", qstrrd.address, "--prefix", "ex"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stdout + r.stderr
    out = r.stdout
    assert "server: SERVING" in out
    assert "asserted ex-cam-view NTPP ex-room" in out
    assert "['NTPP']" in out
    assert "measured: ex-cam-view PO ex-room (MEASURED)" in out
    assert ("conflict: assertion '" in out and "(ex-cam-view NTPP ex-room) cannot hold with the "
            "measured relation ex-cam-view PO ex-room" in out), out
    assert "streamed 61 poses" in out
    assert "(interpolated: True)" in out
    assert re.search(r"as of \S+: 3\.00", out), out
    assert "room now: Robotics lab | as of before the rename: Lab 1.23" in out
    with qstrr.Client(qstrrd.address) as kb:
        assert kb.get_entity("ex-cam-view").qualitative_type == "RANGE_SPACE"
        assert len(list(kb.poses("ex-robot"))) == 61


def test_an_opaque_concept_added_over_the_api_persists(qstrrd):
    """A partition screen (furniture, which is not opaque) that cameras do not see through."""
    with qstrr.Client(qstrrd.address) as kb:
        kb.add_concept("PartitionScreen", "Furniture", opaque=True)
        kb.add_concept("GlassScreen", "PartitionScreen", opaque=False)
        kb.add_concept("FoldingScreen", "PartitionScreen")
    qstrrd.restart()
    with qstrr.Client(qstrrd.address) as kb:
        assert [kb.concept(c).opaque for c in ("PartitionScreen", "GlassScreen",
                                                "FoldingScreen", "Furniture")] == [
            True, False, True, False]
