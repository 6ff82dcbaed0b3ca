"""Facts exist only within their entities' lifetimes: the monitor derives no relation or event of
an entity before it existed, and a valid_from corrected to an earlier time (a new version,
bitemporal) has what follows from it derived again, the facts it replaces superseded."""

import datetime

import grpc
import pytest

import qstrr

T0 = datetime.datetime(2026, 12, 12, 2, 0, 0)


def at(seconds):
    return T0 + datetime.timedelta(seconds=seconds)


def near(t, seconds):
    return abs(t.ns - qstrr.to_ns(at(seconds))) <= 1_000_000


def drive_through(kb, id_="car", start=0):
    """A 4 x 2 m car along y = 5 at 5 m/s: x = -10 at `start`, through the 20 m garage."""
    kb.append_poses([qstrr.PoseSample(id_, at(start + s), (-10 + 5 * s, 5, 0.1))
                     for s in (0, 2, 4, 6, 8)])


def test_nothing_is_derived_before_an_entity_existed(kb):
    kb.create_entity("Car", id="car", shape=qstrr.box((-2, -1, 0), (2, 1, 1.5)), valid_time=T0)
    # The garage was built (recorded as existing) only 3 s in, while the car was inside it.
    kb.create_entity("Garage", id="garage", shape=qstrr.box((0, 0, 0), (20, 10, 3)),
                     valid_time=at(3))
    drive_through(kb)
    events = [(e.type, e.subject, e.object) for e in kb.events()]
    # No onEnter (the car did not enter: the garage began around it), the leaving as it was.
    assert events == [("onStopInside", "car", "garage"), ("onLeave", "car", "garage")]
    assert all(e.time.ns >= qstrr.to_ns(at(3)) for e in kb.events())
    assert kb.relation_at("car", "garage", at=at(2)).relation == "DC"
    r = kb.relation_at("car", "garage", at=at(4))
    assert r.relation == "NTPP" and r.since.ns == qstrr.to_ns(at(3))


def test_a_valid_from_corrected_earlier_derives_what_follows(kb):
    kb.create_entity("Garage", id="garage", shape=qstrr.box((0, 0, 0), (20, 10, 3)),
                     valid_time=T0 - datetime.timedelta(days=1))
    created = kb.create_entity("Car", id="car", shape=qstrr.box((-2, -1, 0), (2, 1, 1.5)),
                               valid_time=at(5))
    # Samples from before the car existed are refused, naming both times.
    with pytest.raises(qstrr.QstrrError) as e:
        drive_through(kb)
    assert e.value.code == grpc.StatusCode.FAILED_PRECONDITION
    assert "2026-12-12T02:00:05" in e.value.message and "2026-12-12T02:00:00" in e.value.message
    before = kb.correct_valid_from("car", T0)
    assert before.valid_from.ns == qstrr.to_ns(T0)
    assert before.version == created.version + 1
    drive_through(kb)
    assert [e.type for e in kb.events()] == ["onEnter", "onStartInside", "onStopInside",
                                             "onLeave"]
    assert near(list(kb.events())[0].time, 1.6)
    # As of before the correction the car began at 5 s.
    with pytest.raises(qstrr.QstrrError) as e:
        kb.get_entity("car", at=at(1), as_of=created.record_time)
    assert e.value.code == grpc.StatusCode.NOT_FOUND
    assert kb.get_entity("car", at=at(1)).id == "car"
    # Only moved back.
    with pytest.raises(qstrr.QstrrError) as e:
        kb.correct_valid_from("car", at(1))
    assert e.value.code == grpc.StatusCode.FAILED_PRECONDITION
    assert "only be corrected to an earlier time" in e.value.message


def test_a_correction_recomputes_the_derived_facts_with_supersession(qstrrd_factory):
    server = qstrrd_factory()
    with qstrr.Client(server.address) as kb:
        kb.create_entity("Car", id="car", shape=qstrr.box((-2, -1, 0), (2, 1, 1.5)),
                         valid_time=T0 - datetime.timedelta(days=1))
        kb.create_entity("Garage", id="garage", shape=qstrr.box((0, 0, 0), (20, 10, 3)),
                         valid_time=at(3))
        drive_through(kb)
        old = list(kb.events())
        assert [e.type for e in old] == ["onStopInside", "onLeave"]
        # The garage stood there all along.
        kb.correct_valid_from("garage", T0 - datetime.timedelta(hours=1))
        events = list(kb.events())
        assert [e.type for e in events] == ["onEnter", "onStartInside", "onStopInside",
                                            "onLeave"]
        assert near(events[0].time, 1.6) and near(events[1].time, 2.4)
        audit = list(kb.events(include_superseded=True))
        superseded = {e.supersedes for e in audit if e.supersedes}
        assert {e.seq for e in old} <= superseded
    # The same after a restart (the correction wrote the monitor's checkpoint).
    server.kill()
    server.start()
    with qstrr.Client(server.address) as kb:
        assert [e.type for e in kb.events()] == [e.type for e in events]
        kb.append_poses([qstrr.PoseSample("car", at(10), (30, 5, 0.1))])  # parked beyond
        assert [e.type for e in kb.events()] == [e.type for e in events]


def test_the_command_line(qstrrd, qstrr_bin):
    from test_cli import Cli

    cli = Cli(qstrr_bin, qstrrd.address)
    cli.out("entity", "create", "--concept", "Car", "--id", "car", "--box", "-2,-1,0,2,1,1.5",
            "--valid-time", "2026-12-12T02:00:05Z")
    out = cli.out("entity", "correct-from", "car", "--valid-time", "2026-12-12T02:00:00Z")
    assert "2026-12-12T02:00:00Z" in out
    err = cli.run("entity", "correct-from", "car", "--valid-time", "2026-12-12T03:00:00Z",
                  rc=1).stderr
    assert "FAILED_PRECONDITION" in err and "earlier" in err
