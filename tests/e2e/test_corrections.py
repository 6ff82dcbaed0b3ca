"""Corrections of past samples and the order samples arrive in: what the monitor derives is what
the final samples give sent from the start, whatever the order, across refused batches and
restarts. (Many of these cases came from a review of the corrections.)"""

import datetime

import grpc
import pytest

import qstrr

T0 = datetime.datetime(2026, 12, 12, 2, 0, 0)
BEFORE = T0 - datetime.timedelta(days=1)


def at(s):
    return T0 + datetime.timedelta(seconds=s)


def secs(t):
    return round((t.ns - qstrr.to_ns(T0)) / 1e9, 3)


def events(kb, **kw):
    return [(e.type, e.subject, e.object, secs(e.time)) for e in kb.events(**kw)]


def world(kb):
    """A 20 x 10 m garage and two 4 x 2 m cars."""
    kb.create_entity("Garage", id="garage", shape=qstrr.box((0, 0, 0), (20, 10, 3)),
                     valid_time=BEFORE)
    for c in ("car", "truck"):
        kb.create_entity("Car", id=c, shape=qstrr.box((-2, -1, 0), (2, 1, 1.5)),
                         valid_time=BEFORE)


def car(s, x, y=5):
    return qstrr.PoseSample("car", at(s), (x, y, 0.1))


def truck(s, x, y=5):
    return qstrr.PoseSample("truck", at(s), (x, y, 0.1))


def state(kb):
    out = {"events": events(kb)}
    for a, b in (("car", "garage"), ("truck", "garage"), ("car", "truck")):
        out[a + "/" + b] = [(r, secs(s) if s else None) for r, s, e in
                            kb.relation_history(a, b, begin=T0)]
    return out


SCENARIOS = {
    "two_in_one_batch": (
        [[car(0, -10), car(2, 0), car(4, 10), truck(0, -10, 2), truck(2, 0, 2), truck(4, 10, 2)]],
        [[car(2, -5), truck(2, -10, 2)]]),
    "past_newest": ([[car(0, -10), car(2, -6)]], [[car(1, -8), car(4, 10), car(6, 30)]]),
    # The car's pair with the truck lags (the truck's newest is at 2 s); the car is corrected
    # at 3 s.
    "lagging_pair": (
        [[car(0, -10), car(2, 0), car(4, 10), car(6, 20)], [truck(0, 0, 4), truck(2, 0, 4)]],
        [[car(3, -8)]]),
    "before_first": ([[car(2, -10), car(4, 10)]], [[car(0, 5)]]),
    "replace_first": ([[car(0, -10), car(2, 0), car(4, 10)]], [[car(0, 5)]]),
}


def final_samples(batches, corrections):
    """Per entity in order of first appearance, the final samples in time order."""
    final, entities = {}, []
    for batch in batches + corrections:
        for s in batch:
            final[(s.entity, qstrr.to_ns(s.time))] = s
            if s.entity not in entities:
                entities.append(s.entity)
    return [sorted((s for (e, _), s in final.items() if e == entity),
                   key=lambda s: qstrr.to_ns(s.time)) for entity in entities]


@pytest.mark.parametrize("name", sorted(SCENARIOS))
def test_a_correction_gives_what_the_corrected_samples_give(qstrrd_factory, name):
    batches, corrections = SCENARIOS[name]
    a, b = qstrrd_factory(), qstrrd_factory()
    with qstrr.Client(a.address) as kb:
        world(kb)
        for batch in batches:
            kb.append_poses(batch)
        for c in corrections:
            kb.append_poses(c, correction=True)
        got = state(kb)
    with qstrr.Client(b.address) as kb:
        world(kb)
        for samples in final_samples(batches, corrections):
            kb.append_poses(samples)
        assert got == state(kb)


@pytest.mark.parametrize("name", sorted(SCENARIOS))
def test_a_restarted_qstrrd_goes_on_the_same(qstrrd_factory, name):
    batches, corrections = SCENARIOS[name]
    results = []
    for restart in (False, True):
        a = qstrrd_factory()
        with qstrr.Client(a.address) as kb:
            world(kb)
            for batch in batches:
                kb.append_poses(batch)
            for c in corrections:
                kb.append_poses(c, correction=True)
        if restart:
            a.kill()
            a = qstrrd_factory(db_path=a.db_path)
        with qstrr.Client(a.address) as kb:
            kb.append_poses([car(10, -10), car(12, 10)])
            kb.append_poses([truck(10, 10, 5), truck(12, -10, 5)])
            kb.append_poses([car(3.5, 0)], correction=True)
            results.append(state(kb))
    assert results[0] == results[1]


@pytest.mark.parametrize("order", ["car first", "truck first", "one batch", "truck in pieces"])
def test_the_order_of_arrival_does_not_matter(kb, order):
    # The car drives 0..6 s along y = 5; the truck stands at (0, 4) from 0 s: they overlap when
    # the car's front reaches the truck's back, at x = -6 (1.2 s).
    world(kb)
    cars = [car(0, -10), car(2, 0), car(4, 10), car(6, 20)]
    trucks = [truck(0, 0, 4), truck(2, 0, 4)]
    batches = {"car first": [cars, trucks], "truck first": [trucks, cars],
               "one batch": [cars + trucks],
               "truck in pieces": [cars, trucks[:1], trucks[1:]]}[order]
    for batch in batches:
        kb.append_poses(batch)
    spans = [(r, secs(s)) for r, s, e in kb.relation_history("car", "truck", begin=T0)]
    assert spans == [("DC", 0.0), ("PO", 1.2)]


@pytest.mark.parametrize("correction", [False, True])
def test_a_static_entity_given_its_first_sample_keeps_its_pairs(kb, correction):
    world(kb)
    kb.append_poses([car(s, -10 + 5 * s) for s in (0, 2, 4)])  # into the garage at 1.6 s
    # The garage did not move: a sample of it where it always was, dated before and after the
    # car's newest.
    kb.append_poses([qstrr.PoseSample("garage", at(3), (0, 0, 0))], correction=correction)
    kb.append_poses([qstrr.PoseSample("garage", at(20), (0, 0, 0)), car(20, 5)])
    assert [e[0] for e in events(kb)] == ["onEnter", "onStartInside"]
    assert events(kb)[0][3] == pytest.approx(1.6, abs=0.002)


def test_a_refused_batch_changes_nothing(qstrrd_factory):
    def run(kb, refuse):
        world(kb)
        kb.append_poses([car(0, -10), car(2, 0), car(4, 10), car(6, 20)])
        kb.append_poses([truck(0, 0, 4), truck(2, 0, 4)])
        if refuse:
            with pytest.raises(qstrr.QstrrError) as e:
                kb.append_poses([car(1, -5), qstrr.PoseSample("ghost", at(1), (0, 0, 0))],
                                correction=True)
            assert e.value.code == grpc.StatusCode.NOT_FOUND
        kb.append_poses([truck(8, 0, 4)])
        return [(r, secs(s)) for r, s, e in kb.relation_history("car", "truck", begin=T0)]

    with qstrr.Client(qstrrd_factory().address) as kb:
        plain = run(kb, False)
    with qstrr.Client(qstrrd_factory().address) as kb:
        assert run(kb, True) == plain
