"""Many watchers beside a writer: each gets every event of its filter once, in sequence order,
live from memory or caught up from the store; a watcher that does not read holds up no one."""

import datetime
import os
import threading

import grpc
import pytest

import qstrr
from qstrr.v1 import event_pb2

T0 = datetime.datetime(2026, 12, 12, 2, 0, 0)
ROBOTS = 4
PASSES = 6  # each robot drives through its bay and out again this many times


def at(seconds):
    return T0 + datetime.timedelta(seconds=seconds)


def bays_and_robots(kb):
    """A bay per robot (10 m apart along y); robots start 10 m left of their bay."""
    for r in range(ROBOTS):
        kb.create_entity("Room", id=f"bay-{r}", shape=qstrr.box((0, 10 * r, 0), (20, 10 * r + 8, 3)),
                         valid_time=T0 - datetime.timedelta(days=1))
        kb.create_entity("Robot", id=f"robot-{r}", shape=qstrr.box((-1, -1, 0), (1, 1, 1)),
                         valid_time=T0 - datetime.timedelta(days=1))


def drive(kb, first_pass, last_pass):
    """Each pass: in at x = 10, out at x = -10 (2 s each way), all robots in one batch a step."""
    for p in range(first_pass, last_pass):
        for k, x in enumerate((10, -10)):
            t = at(4 * p + 2 * k + 2)
            kb.append_poses([qstrr.PoseSample(f"robot-{r}", t, (x, 10 * r + 4, 0.1))
                             for r in range(ROBOTS)])


class Watcher(threading.Thread):
    """Collects the events of one watch until `want` have come, or it is told to stop."""

    def __init__(self, kb, want, **filters):
        super().__init__(daemon=True)
        self.stream = kb.watch_events(**filters)
        self.want = want
        self.seen = []
        self.error = None

    def run(self):
        try:
            for e in self.stream:
                self.seen.append(e)
                if len(self.seen) == self.want:
                    break
        except qstrr.QstrrError as e:
            self.error = e
        finally:
            self.stream.close()


def starts(kb):
    """The first sample of each robot, left of its bay."""
    kb.append_poses([qstrr.PoseSample(f"robot-{r}", T0, (-10, 10 * r + 4, 0.1))
                     for r in range(ROBOTS)])


def test_many_watchers_each_get_their_events_once(kb):
    bays_and_robots(kb)
    starts(kb)
    per_robot = 4 * PASSES  # onEnter, onStartInside, onStopInside, onLeave a pass
    watchers = [Watcher(kb, per_robot, entity=f"robot-{i % ROBOTS}") for i in range(40)]
    watchers += [Watcher(kb, PASSES * ROBOTS, type="onEnter") for _ in range(4)]
    # One that reads its first event and then nothing: it holds up neither the writer nor them.
    stuck = kb.watch_events()
    for w in watchers:
        w.start()
    drive(kb, 0, PASSES // 2)
    assert next(stuck).type == "onEnter"
    drive(kb, PASSES // 2, PASSES)
    for w in watchers:
        w.join(30)
        assert not w.is_alive(), f"a watcher saw {len(w.seen)} of {w.want} events"
        assert w.error is None, w.error
    stored = {r: [e.seq for e in kb.events(entity=f"robot-{r}")] for r in range(ROBOTS)}
    for i, w in enumerate(watchers[:40]):
        assert [e.seq for e in w.seen] == sorted(stored[i % ROBOTS])
    enters = sorted(e.seq for e in kb.events(type="onEnter"))
    for w in watchers[40:]:
        assert [e.seq for e in w.seen] == enters
    stuck.close()


def test_a_watcher_behind_the_window_catches_up_from_the_store(qstrrd_factory):
    # A small window and backlog: a watcher from 0 reads the store first, then goes on live.
    server = qstrrd_factory(args=["--watch_window=5", "--watch_backlog=3"])
    with qstrr.Client(server.address) as kb:
        bays_and_robots(kb)
        starts(kb)
        drive(kb, 0, 2)
        before = [e.seq for e in kb.events(entity="robot-1")]
        assert len(before) == 8
        w = Watcher(kb, 16, entity="robot-1")
        w.start()
        drive(kb, 2, 4)
        w.join(30)
        assert w.error is None and not w.is_alive(), f"saw {len(w.seen)}: {w.error}"
        assert [e.seq for e in w.seen] == sorted(e.seq for e in kb.events(entity="robot-1"))
        # Resuming from the middle gives exactly the rest.
        middle = w.seen[5].seq
        rest = Watcher(kb, 10, entity="robot-1", after_seq=middle)
        rest.run()
        assert [e.seq for e in rest.seen] == [e.seq for e in w.seen[6:]]


def _threads(pid):
    return len(os.listdir(f"/proc/{pid}/task"))


def _nice_values(pid):
    """The nice value of each thread of the process (field 19 of /proc/PID/task/TID/stat)."""
    values = []
    for tid in os.listdir(f"/proc/{pid}/task"):
        try:
            with open(f"/proc/{pid}/task/{tid}/stat") as f:
                stat = f.read()
        except FileNotFoundError:
            continue  # the thread has ended
        values.append(int(stat.rsplit(")", 1)[1].split()[16]))
    return values


def test_idle_watchers_hold_no_thread_and_end_when_the_server_stops(qstrrd_factory):
    server = qstrrd_factory(args=["--shutdown_grace_ms=500"])
    with qstrr.Client(server.address) as kb:
        bays_and_robots(kb)
        starts(kb)
        before = _threads(server.pid)
        # 300 watchers, each past its catch-up (the first message came) and now waiting.
        calls = []
        for i in range(300):
            call = kb.event_stub.WatchEvents(
                event_pb2.WatchEventsRequest(entity_id=f"robot-{i % ROBOTS}"))
            first = next(call)
            assert first.watched_to_seq >= 0
            calls.append(call)
        assert _threads(server.pid) < before + 20, "a thread per waiting watcher"
        # They are live: a pass reaches each of them.
        drive(kb, 0, 1)
        for i, call in enumerate(calls[:20]):
            got = next(call)
            assert got.events and all(f"robot-{i % ROBOTS}" in (e.subject_id, e.object_id)
                                      for e in got.events)
        # A stop ends every waiting stream within the grace period; qstrrd exits 0.
        assert server.terminate(timeout=20) == 0
        for call in calls:
            with pytest.raises(grpc.RpcError) as e:
                for _ in call:
                    pass
            assert e.value.code() in (grpc.StatusCode.CANCELLED, grpc.StatusCode.UNAVAILABLE)


def test_calls_but_the_pose_stream_run_at_a_lower_priority(qstrrd_factory):
    for nice, want in ((None, 10), ("--call_nice=0", 0)):
        server = qstrrd_factory(args=[nice] if nice else [])
        with qstrr.Client(server.address) as kb:
            bays_and_robots(kb)
            # Calls at once, so that gRPC starts more pool threads (from lowered ones: they
            # inherit the value, and must not be lowered twice).
            readers = [threading.Thread(target=lambda: [list(kb.list_entities())
                                                        for _ in range(20)])
                       for _ in range(8)]
            for r in readers:
                r.start()
            for r in readers:
                r.join()
            kb.append_poses([qstrr.PoseSample("robot-0", T0, (-10, 4, 0.1))])
            values = _nice_values(server.pid)
            assert want in values, values
            assert 0 in values, values  # the stream's, the store writer's and gRPC's own
            assert max(values) == want
        server.stop()
