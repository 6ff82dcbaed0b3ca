"""The ReasoningService's rules at their edges, against a real qstrrd: contradicting requirements,
measured pairs, the axioms through the relation hierarchy, user-defined topological types, bad
context, and a room with 2,000 measured parts. (Each was a defect found in review.)"""

import grpc
import pytest

import qstrr
from test_reasoning_api import PAST, assert_, room2  # noqa: F401 - room2 is a fixture


# --- ListInferred ---------------------------------------------------------------------------


def test_list_inferred_leaves_out_measured_dc_even_for_requirement_entities(room2):
    kb = room2
    kb.create_entity("Storey", id="storey-1", valid_time=PAST)
    assert_(kb, "bench-1", "NTPP", "storey-1", "b1")
    topo, _ = kb.inferred("room-2")
    dc_measured = [(t.object, t.relations, t.basis) for t in topo
                   if t.basis == "MEASURED" and t.relations == ("DC",)]
    assert dc_measured == []


def test_list_inferred_of_a_planned_entity_reaches_measured_entities(room2):
    kb = room2
    from_bench = {t.object: t.relations for t in kb.inferred("bench-1")[0]}
    assert from_bench.get("sofa-1") == ("DC",)
    from_sofa = {t.object: t.relations for t in kb.inferred("sofa-1")[0]}
    assert from_sofa.get("bench-1") == ("DC",)


# --- Empty labels: a crash ------------------------------------------------------------------


def test_two_contradicting_requirements_on_one_pair_do_not_crash_the_server(kb):
    kb.create_entity("Room", id="room-2", shape=qstrr.box((0, 0, 0), (10, 8, 3)),
                     valid_time=PAST)
    kb.create_entity("Sofa", id="sofa-1", valid_time=PAST)
    assert_(kb, "sofa-1", "TPP", "room-2", "s1")
    assert_(kb, "sofa-1", "DC", "room-2", "s2")
    with pytest.raises(qstrr.QstrrError) as e:
        kb.infer_relation("sofa-1", "room-2")
    assert e.value.code == grpc.StatusCode.FAILED_PRECONDITION, e.value
    report = kb.check_consistency()
    assert [c.assertion.id for c in report.conflicts] == ["s2"]


def test_requirement_contradicting_a_measured_pair(room2):
    # A requirement that excludes the measured relation of its pair: the measurement is still
    # given (it is a fact, with the assertion named), inference through the pair is refused, and
    # the check names both.
    kb = room2
    assert_(kb, "chair-1", "DC", "room-2", "bad")  # measured NTPP
    r = kb.infer_relation("chair-1", "room-2")
    assert (r.relations, r.basis, r.assertion_ids) == (("NTPP",), "MEASURED", ("bad",))
    with pytest.raises(qstrr.QstrrError) as e:
        kb.infer_relation("chair-1", "sofa-1")
    assert e.value.code == grpc.StatusCode.FAILED_PRECONDITION and "'bad'" in e.value.message
    (c,) = kb.check_consistency().conflicts
    assert c.assertion.id == "bad" and c.with_assertions == ()
    assert [(m.subject, m.relation, m.object) for m in c.measured] == [
        ("room-2", "NTPPi", "chair-1")]


# --- QueryRelated ---------------------------------------------------------------------------


def test_query_related_refuses_inconsistent_requirements_whatever_the_candidates(room2):
    kb = room2
    assert_(kb, "sofa-1", "EC", "bench-1", "bad")  # sofa TPP room-2, room-2 DC bench: DC
    with pytest.raises(qstrr.QstrrError) as e:
        kb.related("room-2", "P", concept="Furniture")
    assert e.value.code == grpc.StatusCode.FAILED_PRECONDITION
    with pytest.raises(qstrr.QstrrError) as e:
        kb.related("room-2", "P", concept="Chair")
    assert e.value.code == grpc.StatusCode.FAILED_PRECONDITION


# --- Bad input ------------------------------------------------------------------------------


@pytest.mark.parametrize("call", [
    lambda kb: kb.infer_relation("a", "b", entities=["ghost"]),
    lambda kb: kb.inferred("a", entities=["ghost"]),
    lambda kb: kb.related("a", "P", entities=["ghost"]),
])
def test_unknown_context_entity_is_not_found_everywhere(kb, call):
    # Every RPC refuses a context entity that does not exist, naming the field.
    kb.create_entity("Room", id="a")
    kb.create_entity("Room", id="b")
    with pytest.raises(qstrr.QstrrError) as e:
        call(kb)
    assert e.value.code == grpc.StatusCode.NOT_FOUND and "'ghost'" in e.value.message


# --- Axioms ---------------------------------------------------------------------------------


def test_transitive_subrelation_counts_for_a_non_transitive_ancestor(kb):
    kb.add_relation_type("higher", family="SEMANTIC")
    kb.add_relation_type("lifted", parents=["higher"], transitive=True)
    for name in ("a", "b", "c"):
        kb.create_entity("Floor", id=name, valid_time=PAST)
    assert_(kb, "a", "lifted", "b", "h1")
    assert_(kb, "b", "lifted", "c", "h2")
    assert set(kb.related("a", "lifted", entity_is_subject=True)) == {"b", "c"}
    assert set(kb.related("a", "higher", entity_is_subject=True)) == {"b", "c"}


def test_symmetric_subrelation_via_ancestor(kb):
    kb.add_relation_type("linked", family="SEMANTIC")
    kb.add_relation_type("joined", parents=["linked"], symmetric=True)
    kb.add_relation_type("welded", parents=["joined"])
    kb.create_entity("Wall", id="w1", valid_time=PAST)
    kb.create_entity("Wall", id="w2", valid_time=PAST)
    assert_(kb, "w1", "welded", "w2", "j1")
    assert list(kb.related("w2", "joined", entity_is_subject=True)) == ["w1"]
    assert list(kb.related("w2", "linked", entity_is_subject=True)) == ["w1"]


def test_inverse_of_an_ancestor(kb):
    kb.add_relation_type("lower", family="SEMANTIC")
    kb.add_relation_type("hi", family="SEMANTIC", transitive=True)
    kb.add_relation_type("lo", parents=["lower"], transitive=True, inverse_of="hi")
    kb.add_relation_type("directly_hi", parents=["hi"])
    kb.create_entity("Floor", id="a", valid_time=PAST)
    kb.create_entity("Floor", id="b", valid_time=PAST)
    assert_(kb, "a", "directly_hi", "b", "d1")
    assert list(kb.related("b", "lo", entity_is_subject=True)) == ["a"]
    assert list(kb.related("b", "lower", entity_is_subject=True)) == ["a"]


def test_reflexive_relations_list_no_self_facts(kb):
    kb.create_entity("Floor", id="a", valid_time=PAST)
    kb.create_entity("Floor", id="b", valid_time=PAST)
    assert_(kb, "a", "equal_height", "b", "e1")
    _, facts = kb.inferred("a")
    assert [(f.subject, f.object, f.assertion_ids) for f in facts if f.subject == f.object] == []


def test_infer_relation_facts_reach_the_python_client(kb):
    # The non-topological facts between the two reach Python.
    kb.create_entity("Floor", id="a", valid_time=PAST)
    kb.create_entity("Floor", id="b", valid_time=PAST)
    assert_(kb, "a", "above", "b", "h1")
    r = kb.infer_relation("a", "b")
    assert {(f.subject, f.relation, f.object, f.rule) for f in r.inferred} == {
        ("a", "above", "b", "asserted"), ("b", "under", "a", "inverse of above")}


# --- User-defined topological relation types ------------------------------------------------


def test_assertions_of_a_topological_subrelation_are_not_ignored(kb):
    kb.add_relation_type("sealed_inside", parents=["NTPP"])
    kb.create_entity("Room", id="vault", valid_time=PAST)
    kb.create_entity("Storey", id="basement", valid_time=PAST)
    assert_(kb, "vault", "sealed_inside", "basement", "v1")
    assert kb.infer_relation("vault", "basement").relations == ("NTPP",)  # what NTPP allows
    (found,) = kb.related("basement", "sealed_inside").topological
    assert (found.subject, found.basis, found.assertion_ids) == ("vault", "ASSERTED", ("v1",))
    assert list(kb.related("basement", "NTPP")) == ["vault"]
    assert_(kb, "vault", "DC", "basement", "v2")
    report = kb.check_consistency()
    assert [c.assertion.id for c in report.conflicts] == ["v2"]


def test_query_related_names_the_assertions_on_a_measured_pair(room2):
    kb = room2
    assert_(kb, "chair-1", "NTPP", "room-2", "c1")
    assert kb.infer_relation("chair-1", "room-2").assertion_ids == ("c1",)
    (why,) = kb.related("room-2", "P", concept="Chair").topological
    assert why.assertion_ids == ("c1",)


def test_conflict_measured_relations_say_what_holds(room2):
    # Measured relations in a conflict say what holds, like every TopologicalRelation.
    kb = room2
    assert_(kb, "sofa-1", "EC", "bench-1", "bad")
    (c,) = kb.check_consistency().conflicts
    (m,) = c.measured
    assert m.relations == ("DC",) and m.holds[:2] == ("DC", "DR")


# --- Scale ----------------------------------------------------------------------------------


def test_list_inferred_of_a_room_with_2000_measured_parts(kb):
    kb.create_entity("Storey", id="storey", shape=qstrr.box((0, 0, 0), (1000, 1000, 3)))
    for i in range(2000):
        x, y = (i % 45) * 2, (i // 45) * 2
        kb.create_entity("Chair", id=f"c{i:04d}", shape=qstrr.box((x, y, 0), (x + 1, y + 1, 1)))
    # Measured relations need no network: no RESOURCE_EXHAUSTED for many parts.
    topo, _ = kb.inferred("storey")
    assert len(topo) == 2000 and {t.relations for t in topo} == {("TPPi",)}  # on its floor
