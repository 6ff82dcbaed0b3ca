"""The monitor behind the service: pose samples yield relation changes and events (onEnter,
onStartInside, ...) at the right instants, stored with the samples, read back by window, type and
entity, and carried on by a restarted qstrrd (the monitor is loaded from the store)."""

import datetime

import grpc
import pytest

import qstrr

T0 = datetime.datetime(2026, 12, 12, 2, 0, 0)


def at(seconds):
    return T0 + datetime.timedelta(seconds=seconds)


def near(t, seconds):
    """Whether qstrr.Time t is within 1 ms of T0 + seconds."""
    return abs(t.ns - qstrr.to_ns(at(seconds))) <= 1_000_000


def garage_and_car(kb):
    """A 20 x 10 m garage and a 4 x 2 m car that drives in along y = 5 at 5 m/s: from x = -10 at
    T0, x = 0 at 2 s, x = 10 at 4 s. Front at the door (x = 0) at 1.6 s, wholly in at 2.4 s."""
    kb.create_entity("Garage", id="garage", shape=qstrr.box((0, 0, 0), (20, 10, 3)),
                     valid_time=T0 - datetime.timedelta(days=1))
    kb.create_entity("Car", id="car", shape=qstrr.box((-2, -1, 0), (2, 1, 1.5)),
                     valid_time=T0 - datetime.timedelta(days=1))
    return kb.append_poses([qstrr.PoseSample("car", at(s), (-10 + 5 * s, 5, 0.1))
                            for s in (0, 2, 4)])


def test_events_come_at_the_right_instants(kb):
    ack = garage_and_car(kb)
    events = list(kb.events())
    assert [(e.type, e.subject, e.object) for e in events] == [
        ("onEnter", "car", "garage"), ("onStartInside", "car", "garage")]
    assert near(events[0].time, 1.6) and near(events[1].time, 2.4)
    assert events[0].seq < events[1].seq
    assert events[0].record_time == ack.record_time  # caused by that batch
    # The relation over time, either way round.
    assert kb.relation_at("car", "garage", at=at(1)).relation == "DC"
    r = kb.relation_at("car", "garage", at=at(2))
    assert r.relation == "PO" and near(r.since, 1.6)
    r = kb.relation_at("garage", "car", at=at(4))
    assert r.relation == "NTPPi" and near(r.since, 2.4)


def test_the_history_of_a_pair(kb):
    garage_and_car(kb)
    spans = kb.relation_history("car", "garage", begin=T0, end=at(4))
    # EC and TPP held for an instant (less than the monitor's 1 ms): no span of their own.
    assert [s[0] for s in spans] == ["DC", "PO", "NTPP"]
    assert spans[0][1].ns == qstrr.to_ns(T0) and near(spans[1][1], 1.6) and near(spans[2][1], 2.4)
    assert spans[-1][2].ns == qstrr.to_ns(at(4))  # clipped to the window
    # Either way round, open at the end without a window end.
    back = kb.relation_history("garage", "car", begin=at(2))
    assert [s[0] for s in back] == ["PO", "NTPPi"] and back[-1][2] is None
    with pytest.raises(qstrr.QstrrError) as e:
        kb.relation_history("car", "garage", begin=at(4), end=at(1))
    assert e.value.code == grpc.StatusCode.INVALID_ARGUMENT


def test_entities_in_a_relation_during_a_window(kb):
    garage_and_car(kb)
    kb.create_entity("Person", id="walker", shape=qstrr.box((-0.3, -0.3, 0), (0.3, 0.3, 1.8)),
                     valid_time=T0 - datetime.timedelta(days=1))
    # The walker steps into the garage at 3 s and out again at 5 s.
    kb.append_poses([qstrr.PoseSample("walker", at(s), (x, 2, 0.1))
                     for s, x in ((0, -5), (3, 2), (5, -5))])
    inside = kb.related_over_time("garage", "PP")  # proper parts of the garage, ever
    # By begin: the walker is wholly in at 2.27 s (its back past x = 0), the car at 2.4 s.
    assert [(e, rels) for e, rels, b, end in inside] == [("walker", ("NTPP",)), ("car", ("NTPP",))]
    walker, car = inside
    assert near(car[2], 2.4) and car[3] is None  # still inside
    assert walker[3] is not None
    # Overlapping (O: PO or any part relation) with the garage during [2 s, 6 s): by Allen.
    spans = kb.related_over_time("garage", "O", begin=at(2), end=at(6))
    assert sorted(s[0] for s in spans) == ["car", "walker"]
    during = kb.related_over_time("garage", "O", begin=at(2), end=at(6), allen="during")
    assert [s[0] for s in during] == ["walker"]  # the car's span began before and goes on
    assert kb.related_over_time("garage", "O", begin=at(2), end=at(6), allen="after") == []
    assert [s[0] for s in kb.related_over_time("garage", "O", concept="Vehicle")] == ["car"]
    with pytest.raises(qstrr.QstrrError) as e:
        kb.related_over_time("garage", "O", allen="sometime")
    assert e.value.code == grpc.StatusCode.INVALID_ARGUMENT and "sometime" in e.value.message
    with pytest.raises(qstrr.QstrrError) as e:
        kb.related_over_time("garage", "above")
    assert e.value.code == grpc.StatusCode.INVALID_ARGUMENT


def test_filters_and_pages(kb):
    garage_and_car(kb)
    assert [e.type for e in kb.events(type="onStartInside")] == ["onStartInside"]
    assert [e.type for e in kb.events(begin=at(2))] == ["onStartInside"]
    assert [e.type for e in kb.events(end=at(2))] == ["onEnter"]
    assert len(list(kb.events(entity="garage"))) == 2
    assert len(list(kb.events(page_size=1))) == 2  # one page each
    assert len(list(kb.events(concept="Vehicle"))) == 2  # a car is a vehicle
    assert len(list(kb.events(concept="BuildingSpace"))) == 2  # a garage is one
    assert list(kb.events(concept="Furniture")) == []
    kb.create_entity("Room", id="elsewhere", shape=qstrr.box((100, 100, 0), (110, 110, 3)))
    assert list(kb.events(entity="elsewhere")) == []


def test_a_restarted_qstrrd_carries_on(qstrrd_factory):
    first = qstrrd_factory()
    with qstrr.Client(first.address) as kb:
        garage_and_car(kb)
    first.stop()
    second = qstrrd_factory(db_path=first.db_path)
    with qstrr.Client(second.address) as kb:
        assert [e.type for e in kb.events()] == ["onEnter", "onStartInside"]
        # Out through the far wall (x = 20): the back at 20 when x = 22, at 6.4 s.
        kb.append_poses([qstrr.PoseSample("car", at(s), (-10 + 5 * s, 5, 0.1)) for s in (6, 8)])
        events = list(kb.events())
        assert [e.type for e in events] == ["onEnter", "onStartInside", "onStopInside", "onLeave"]
        assert near(events[2].time, (20 - 2 + 10) / 5) and near(events[3].time, (20 + 2 + 10) / 5)


def test_a_refused_batch_derives_nothing(kb):
    garage_and_car(kb)
    with pytest.raises(qstrr.QstrrError) as e:  # not newer than the newest sample
        kb.append_poses([qstrr.PoseSample("car", at(3), (50, 5, 0.1))])
    assert e.value.code == grpc.StatusCode.FAILED_PRECONDITION
    with pytest.raises(qstrr.QstrrError) as e:  # an unknown entity in the batch
        kb.append_poses([qstrr.PoseSample("car", at(6), (30, 5, 0.1)),
                         qstrr.PoseSample("ghost", at(6), (0, 0, 0))])
    assert e.value.code == grpc.StatusCode.NOT_FOUND
    assert len(list(kb.events())) == 2
    # The monitor was not left ahead of the store: the same samples again work.
    kb.append_poses([qstrr.PoseSample("car", at(6), (20, 5, 0.1))])
    assert [e.type for e in kb.events()] == ["onEnter", "onStartInside", "onStopInside"]


@pytest.mark.parametrize("call, code, words", [
    (lambda kb: list(kb.events(type="onTeleport")), grpc.StatusCode.INVALID_ARGUMENT, "onTeleport"),
    (lambda kb: list(kb.events(entity="nobody")), grpc.StatusCode.NOT_FOUND, "nobody"),
    (lambda kb: list(kb.events(concept="Spaceship")), grpc.StatusCode.INVALID_ARGUMENT,
     "Spaceship"),
    (lambda kb: list(kb.events(begin=at(5), end=at(1))), grpc.StatusCode.INVALID_ARGUMENT,
     "window"),
    (lambda kb: kb.relation_at("car", "nobody"), grpc.StatusCode.NOT_FOUND, "nobody"),
])
def test_bad_requests(kb, call, code, words):
    garage_and_car(kb)
    with pytest.raises(qstrr.QstrrError) as e:
        call(kb)
    assert e.value.code == code and words in e.value.message


def test_the_command_line(qstrrd, qstrr_bin):
    from test_cli import Cli, table

    with qstrr.Client(qstrrd.address) as kb:
        garage_and_car(kb)
    cli = Cli(qstrr_bin, qstrrd.address)
    rows = table(cli.out("event", "list"))
    assert rows[0] == ["SEQ", "TIME", "EVENT", "SUBJECT", "OBJECT", "BUILDING"]
    assert [r[2:] for r in rows[1:]] == [["onEnter", "car", "garage", "-"],
                                         ["onStartInside", "car", "garage", "-"]]
    assert len(table(cli.out("event", "list", "--type", "onEnter"))) == 2
    doc = cli.json("event", "list", "--entity", "garage", "--limit", "1")
    assert len(doc["events"]) == 1 and doc["events"][0]["type"] == "onEnter"
    out = cli.out("event", "relation", "car", "garage", "--at", "2026-12-12T02:00:02Z")
    assert out.startswith("car PO garage (since 2026-12-12T02:00:01.6")
    err = cli.error("event", "list", "--type", "onTeleport")
    assert "INVALID_ARGUMENT" in err and "onTeleport" in err


def _watch(kb, n, **kw):
    """The first n events of a watch, then the watch closed (cancelled)."""
    out = []
    watch = kb.watch_events(**kw)
    for e in watch:
        out.append(e)
        if len(out) == n:
            break
    watch.close()
    return out


def test_a_watcher_sees_stored_and_new_events_and_resumes(kb):
    import threading

    garage_and_car(kb)
    seen = []
    done = threading.Event()

    def watch():
        seen.extend(_watch(kb, 4))
        done.set()

    thread = threading.Thread(target=watch)
    thread.start()
    # The two stored events come first; then the car drives out, and the watcher sees it live.
    kb.append_poses([qstrr.PoseSample("car", at(s), (-10 + 5 * s, 5, 0.1)) for s in (6, 8)])
    assert done.wait(20), f"the watcher saw only {seen}"
    thread.join()
    assert [e.type for e in seen] == ["onEnter", "onStartInside", "onStopInside", "onLeave"]
    assert [e.seq for e in seen] == sorted(e.seq for e in seen)
    # Resuming after the second: exactly the last two again, no loss, no repeat.
    assert [e.seq for e in _watch(kb, 2, after_seq=seen[1].seq)] == [e.seq for e in seen[2:]]
    # A filter: only onLeave, and by entity.
    assert [e.type for e in _watch(kb, 1, type="onLeave")] == ["onLeave"]
    assert [e.type for e in _watch(kb, 1, entity="garage", after_seq=seen[2].seq)] == ["onLeave"]


def test_a_watch_resumes_across_a_restart(qstrrd_factory):
    first = qstrrd_factory()
    with qstrr.Client(first.address) as kb:
        garage_and_car(kb)
        last = _watch(kb, 2)[-1].seq
    first.kill()  # SIGKILL: every acknowledged event must be there after the restart
    second = qstrrd_factory(db_path=first.db_path)
    with qstrr.Client(second.address) as kb:
        assert [e.seq for e in _watch(kb, 2)][-1] == last
        kb.append_poses([qstrr.PoseSample("car", at(s), (-10 + 5 * s, 5, 0.1)) for s in (6, 8)])
        assert [e.type for e in _watch(kb, 2, after_seq=last)] == ["onStopInside", "onLeave"]


def test_a_bad_watch_is_refused(kb):
    with pytest.raises(qstrr.QstrrError) as e:
        next(kb.watch_events(type="onTeleport"))
    assert e.value.code == grpc.StatusCode.INVALID_ARGUMENT and "onTeleport" in e.value.message
    with pytest.raises(qstrr.QstrrError) as e:
        next(kb.watch_events(after_seq=-1))
    assert e.value.code == grpc.StatusCode.INVALID_ARGUMENT


def test_a_correction_recomputes_what_follows(qstrrd_factory, qstrr_bin):
    from test_cli import Cli, table

    first = qstrrd_factory()
    with qstrr.Client(first.address) as kb:
        before = garage_and_car(kb).record_time
        # The car was seen wrongly: it stopped at x = -5 (its front 3 m short of the door).
        kb.append_poses([qstrr.PoseSample("car", at(s), (-5, 5, 0.1)) for s in (2, 4)],
                        correction=True)
        assert list(kb.events()) == []
        assert kb.relation_at("car", "garage", at=at(4)).relation == "DC"
        assert [s[0] for s in kb.relation_history("car", "garage", begin=T0)] == ["DC"]
        # History is kept: as of before the correction, and as the audit trail.
        old = list(kb.events(as_of=before))
        assert [e.type for e in old] == ["onEnter", "onStartInside"]
        audit = list(kb.events(include_superseded=True))
        assert sorted(e.supersedes for e in audit if e.supersedes) == [e.seq for e in old]
        # A watcher from the start sees the events, then the records superseding them.
        watched = _watch(kb, 4)
        assert [e.supersedes for e in watched] == [0, 0] + [e.seq for e in old]
        # Corrected again: from x = -5 at 2 s it went on at 5 m/s after all: the front at the
        # door at 2.6 s, wholly in at 3.4 s.
        kb.append_poses([qstrr.PoseSample("car", at(4), (5, 5, 0.1))], correction=True)
        events = list(kb.events())
        assert [e.type for e in events] == ["onEnter", "onStartInside"]
        assert near(events[0].time, 2.6) and near(events[1].time, 3.4)
        cli = Cli(qstrr_bin, first.address)
        rows = table(cli.out("event", "list", "--include-superseded"))
        assert rows[0][-1] == "SUPERSEDES" and len(rows) == 1 + 6
    first.kill()  # SIGKILL: the corrected history is what the restarted monitor goes on from
    second = qstrrd_factory(db_path=first.db_path)
    with qstrr.Client(second.address) as kb:
        assert [e.time for e in kb.events()] == [e.time for e in events]
        # On at 7.5 m/s from x = 15 at 6 s: the front at the far wall at 6.4 s, out at 6.93 s.
        kb.append_poses([qstrr.PoseSample("car", at(s), (x, 5, 0.1)) for s, x in ((6, 15), (8, 30))])
        later = list(kb.events())[2:]
        assert [e.type for e in later] == ["onStopInside", "onLeave"]
        assert near(later[0].time, 6.4) and near(later[1].time, 6 + 7 / 7.5)
