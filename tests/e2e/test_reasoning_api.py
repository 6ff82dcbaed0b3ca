"""The ReasoningService against a real qstrrd: requirements checked against each other and the
measured geometry, relations inferred, hierarchy- and axiom-expanding queries, at a valid time."""

import datetime

import grpc
import pytest

import qstrr

PAST = datetime.datetime(2020, 1, 1)  # the entities exist from then, the assertions begin then


def assert_(kb, s, rel, o, id, begin=PAST, end=None):  # noqa: A002
    return kb.assert_relation(s, rel, o, begin, end=end, id=id)


@pytest.fixture
def basement(kb):
    """A measured basement with a measured escape route along its east wall (EC), and a server
    room that is only planned (no shape)."""
    kb.create_entity("Storey", id="basement", shape=qstrr.box((0, 0, -4), (20, 20, 0)),
                     valid_time=PAST)
    kb.create_entity("Corridor", id="escape", shape=qstrr.box((20, 0, -4), (22, 20, 0)),
                     valid_time=PAST)
    kb.create_entity("Room", id="server-room", valid_time=PAST)
    return kb


def test_requirements_that_fit_the_geometry_are_consistent(basement):
    kb = basement
    assert_(kb, "server-room", "NTPP", "basement", "r1")
    assert_(kb, "server-room", "DC", "escape", "r2")
    report = kb.check_consistency()
    assert report.consistent and bool(report)
    assert report.conflicts == () and report.violations == ()
    assert (report.entities, report.assertions, report.measured) == (3, 2, 1)


def test_the_assertion_that_breaks_a_measured_relation_is_named(basement):
    kb = basement
    assert_(kb, "server-room", "NTPP", "basement", "r1")
    assert_(kb, "server-room", "EC", "escape", "r2")  # impossible: NTPP o EC = DC
    assert_(kb, "server-room", "P", "basement", "r3")  # fine, and checked after r2 is left out
    report = kb.check_consistency()
    assert not report.consistent
    (c,) = report.conflicts
    assert c.assertion.id == "r2"
    assert [a.id for a in c.with_assertions] == ["r1"]
    assert [(m.subject, m.relation, m.object) for m in c.measured] == [
        ("basement", "EC", "escape")]
    assert "'r2'" in c.message and "'r1'" in c.message and "basement EC escape" in c.message


def test_two_assertions_that_clash_without_geometry(kb):
    for name in ("a", "b", "c"):
        kb.create_entity("Room", id=name, valid_time=PAST)
    assert_(kb, "a", "NTPP", "b", "x1")
    assert_(kb, "b", "NTPP", "c", "x2")
    assert_(kb, "c", "DC", "a", "x3")  # a is inside c
    report = kb.check_consistency()
    (c,) = report.conflicts
    assert c.assertion.id == "x3" and sorted(a.id for a in c.with_assertions) == ["x1", "x2"]
    assert c.measured == ()


def test_infer_relation_refines_through_measured_relations(basement):
    kb = basement
    assert_(kb, "server-room", "NTPP", "basement", "r1")
    r = kb.infer_relation("server-room", "escape")
    assert r.relations == ("DC",) and r.relation == "DC" and r.basis == "INFERRED"
    assert r.holds[0] == "DC" and "DR" in r.holds
    r = kb.infer_relation("escape", "server-room")  # the converse
    assert r.relations == ("DC",)
    r = kb.infer_relation("basement", "escape")
    assert (r.relations, r.basis) == (("EC",), "MEASURED")
    r = kb.infer_relation("server-room", "basement")
    assert (r.relations, r.basis, r.assertion_ids) == (("NTPP",), "ASSERTED", ("r1",))


def test_infer_relation_gives_the_minimal_label(kb):
    for name in ("a", "b", "c"):
        kb.create_entity("Room", id=name, valid_time=PAST)
    assert_(kb, "a", "PP", "b", "p1")
    assert_(kb, "b", "PP", "c", "p2")
    r = kb.infer_relation("a", "c")
    assert r.relations == ("TPP", "NTPP") and r.holds[:3] == ("PP", "P", "O")
    r = kb.infer_relation("c", "a")
    assert r.relations == ("TPPi", "NTPPi")
    # Nothing ties a to a fresh room: every relation is possible.
    kb.create_entity("Room", id="d")
    assert len(kb.infer_relation("a", "d").relations) == 8


def test_inconsistent_requirements_refuse_inference(basement):
    kb = basement
    assert_(kb, "server-room", "NTPP", "basement", "r1")
    assert_(kb, "server-room", "EC", "escape", "r2")
    with pytest.raises(qstrr.QstrrError) as e:
        kb.infer_relation("server-room", "escape")
    assert e.value.code == grpc.StatusCode.FAILED_PRECONDITION
    assert "'r2'" in e.value.message and "inconsistent" in e.value.message


@pytest.fixture
def room2(kb):
    """Room 2 with a chair inside (NTPP), a desk against its wall (TPP), a box OPI inside, a
    bench outside; a sofa only planned, asserted TPP of the room; a cabinet planned NTPP of an
    alcove that is planned part of the room."""
    kb.create_entity("Room", id="room-2", shape=qstrr.box((0, 0, 0), (10, 8, 3)), valid_time=PAST)
    kb.create_entity("Chair", id="chair-1", shape=qstrr.box((2, 2, 0.5), (3, 3, 1.5)),
                     valid_time=PAST)
    kb.create_entity("Desk", id="desk-1", shape=qstrr.box((0, 4, 0), (2, 6, 1)), valid_time=PAST)
    kb.create_entity("Box", id="box-1", shape=qstrr.box((5, 5, 0.5), (6, 6, 1)), valid_time=PAST)
    kb.create_entity("Bench", id="bench-1", shape=qstrr.box((12, 0, 0), (14, 1, 1)),
                     valid_time=PAST)
    kb.create_entity("Sofa", id="sofa-1", valid_time=PAST)
    kb.create_entity("Cabinet", id="cabinet-1", valid_time=PAST)
    kb.create_entity("EmptySpace", id="alcove", valid_time=PAST)
    assert_(kb, "sofa-1", "TPP", "room-2", "s1")
    assert_(kb, "cabinet-1", "NTPP", "alcove", "s2")
    assert_(kb, "alcove", "P", "room-2", "s3")
    return kb


def test_every_furniture_that_is_part_of_room_2(room2):
    found = room2.related("room-2", "P", concept="Furniture")
    assert list(found) == ["cabinet-1", "chair-1", "desk-1", "sofa-1"]
    why = {t.subject: (t.relations, t.basis) for t in found.topological}
    assert why == {"chair-1": (("NTPP",), "MEASURED"), "desk-1": (("TPP",), "MEASURED"),
                   "sofa-1": (("TPP",), "ASSERTED"), "cabinet-1": (("NTPP",), "INFERRED")}
    # Without the concept filter the box OPI and the alcove are parts too; the bench never is.
    assert set(room2.related("room-2", "P")) == {"alcove", "box-1", "cabinet-1", "chair-1",
                                                  "desk-1", "sofa-1"}
    # The subconcept alone, and the converse direction.
    assert list(room2.related("room-2", "P", concept="Table")) == ["desk-1"]
    assert list(room2.related("room-2", "Pi", concept="Chair", entity_is_subject=True)) == [
        "chair-1"]
    assert list(room2.related("room-2", "NTPP", concept="Furniture")) == ["cabinet-1", "chair-1"]
    assert list(room2.related("room-2", "DC", concept="Furniture")) == ["bench-1"]


def test_list_inferred_for_an_entity(room2):
    topo, _ = room2.inferred("cabinet-1")
    # Both in room 2: the cabinet cannot contain the sofa, nor be equal to it; likewise the
    # desk (measured TPP of the room); the bench is measured DC from the room, so from the
    # cabinet too. The chair and the box (NTPP of the room) could be anywhere relative to it.
    part = ("DC", "EC", "PO", "TPP", "NTPP")
    assert {(t.object, t.relations, t.basis) for t in topo} == {
        ("alcove", ("NTPP",), "ASSERTED"), ("room-2", ("NTPP",), "INFERRED"),
        ("sofa-1", part, "INFERRED"), ("desk-1", part, "INFERRED"), ("bench-1", ("DC",), "INFERRED")}
    topo, _ = room2.inferred("room-2")
    by = {t.object: t for t in topo}
    assert by["chair-1"].relations == ("NTPPi",) and by["chair-1"].basis == "MEASURED"
    assert by["cabinet-1"].relations == ("NTPPi",) and by["cabinet-1"].basis == "INFERRED"
    assert "bench-1" not in by  # measured DC ones are left out


def test_semantic_axioms_inverse_transitive_symmetric(kb):
    for name in ("ceiling", "floor", "slab", "wall-a", "wall-b"):
        kb.create_entity("Wall" if name.startswith("wall") else "Floor", id=name, valid_time=PAST)
    assert_(kb, "ceiling", "above", "floor", "h1")
    assert_(kb, "slab", "under", "floor", "h2")  # floor above slab, by inverse-of
    assert_(kb, "wall-a", "parallel", "wall-b", "h3")
    below = kb.related("ceiling", "under")  # x under ceiling
    assert list(below) == ["floor", "slab"]
    rules = {f.subject: (f.rule, f.assertion_ids) for f in below.inferred}
    assert rules["floor"] == ("inverse of above", ("h1",))
    assert rules["slab"] == ("transitive", ("h2", "h1"))
    assert list(kb.related("ceiling", "above", entity_is_subject=True)) == ["floor", "slab"]
    assert list(kb.related("wall-a", "parallel")) == ["wall-b"]  # symmetric
    assert list(kb.related("wall-b", "parallel")) == ["wall-a"]
    _, inferred = kb.inferred("slab")
    assert {(f.subject, f.relation, f.object) for f in inferred} >= {
        ("slab", "under", "floor"), ("slab", "under", "ceiling"), ("ceiling", "above", "slab")}


def test_axiom_violations_are_reported(kb):
    for name in ("a", "b", "c"):
        kb.create_entity("Floor", id=name, valid_time=PAST)
    assert_(kb, "a", "above", "b", "v1")
    assert_(kb, "b", "above", "c", "v2")
    assert_(kb, "c", "above", "a", "v3")  # a above a, by transitivity
    report = kb.check_consistency()
    assert not report.consistent
    irreflexive = [v for v in report.violations if v.axiom == "irreflexive"]
    assert irreflexive and set(irreflexive[0].assertion_ids) == {"v1", "v2", "v3"}
    assert len(report.violations) == 1  # one set of assertions, reported once


def test_reasoning_happens_at_a_valid_time_and_as_of(kb):
    kb.create_entity("Room", id="a", valid_time=PAST)
    kb.create_entity("Room", id="b", valid_time=PAST)
    t1, t2 = datetime.datetime(2021, 1, 1), datetime.datetime(2022, 1, 1)
    rec = assert_(kb, "a", "NTPP", "b", "t1", begin=t1, end=t2)
    assert kb.infer_relation("a", "b", at=datetime.datetime(2021, 6, 1)).relations == ("NTPP",)
    assert len(kb.infer_relation("a", "b", at=datetime.datetime(2022, 6, 1)).relations) == 8
    kb.retract_relation("t1")
    at = datetime.datetime(2021, 6, 1)
    assert len(kb.infer_relation("a", "b", at=at).relations) == 8
    assert kb.infer_relation("a", "b", at=at, as_of=rec.record_time).relations == ("NTPP",)


def test_measured_relations_follow_poses(kb):
    kb.create_entity("Garage", id="garage", shape=qstrr.box((0, 0, 0), (30, 20, 3)),
                     valid_time=PAST)
    kb.create_entity("Car", id="car", shape=qstrr.box((-2, -1, 0), (2, 1, 1.5)), valid_time=PAST)
    t1, t2 = datetime.datetime(2025, 1, 1, 2, 0), datetime.datetime(2025, 1, 1, 2, 1)
    kb.append_pose("car", t1, (10, 10, 0.5))
    kb.append_pose("car", t2, (40, 10, 0.5))
    assert kb.infer_relation("car", "garage", at=t1).relations == ("NTPP",)
    assert kb.infer_relation("car", "garage", at=t2).relations == ("DC",)
    # Between the samples the pose is interpolated: at 38 s the car's centre is at
    # x = 10 + 30 * 38/60 = 29, so it spans 27..31 across the garage's wall at x = 30.
    t = datetime.datetime(2025, 1, 1, 2, 0, 38)
    assert kb.infer_relation("car", "garage", at=t).relations == ("PO",)
    # Before its first sample the car is nowhere: nothing measured.
    assert len(kb.infer_relation("car", "garage", at=datetime.datetime(2024, 1, 1)).relations) == 8


def test_tolerance_judges_contact(kb):
    kb.create_entity("Room", id="r1", shape=qstrr.box((0, 0, 0), (1, 1, 1)))
    kb.create_entity("Room", id="r2", shape=qstrr.box((1.0005, 0, 0), (2, 1, 1)))
    assert kb.infer_relation("r1", "r2").relations == ("DC",)
    assert kb.infer_relation("r1", "r2", tolerance=0.001).relations == ("EC",)


@pytest.mark.parametrize("call, code, words", [
    (lambda kb: kb.infer_relation("nobody", "a"), grpc.StatusCode.NOT_FOUND, "'nobody'"),
    (lambda kb: kb.infer_relation("a", "a b"), grpc.StatusCode.INVALID_ARGUMENT, "object_id"),
    (lambda kb: kb.infer_relation("a", "a", tolerance=-1), grpc.StatusCode.INVALID_ARGUMENT,
     "tolerance"),
    (lambda kb: kb.related("a", "nearby"), grpc.StatusCode.INVALID_ARGUMENT, "'nearby'"),
    (lambda kb: kb.related("a", ""), grpc.StatusCode.INVALID_ARGUMENT, "relation"),
    (lambda kb: kb.related("a", "P", concept="Spaceship"), grpc.StatusCode.INVALID_ARGUMENT,
     "'Spaceship'"),
    (lambda kb: kb.check_consistency(entities=["ghost"]), grpc.StatusCode.NOT_FOUND, "'ghost'"),
    (lambda kb: kb.inferred("a", entities=["bad id"]), grpc.StatusCode.INVALID_ARGUMENT,
     "entity_ids[0]"),
])
def test_bad_requests(kb, call, code, words):
    kb.create_entity("Room", id="a")
    with pytest.raises(qstrr.QstrrError) as e:
        call(kb)
    assert e.value.code == code and words in e.value.message
