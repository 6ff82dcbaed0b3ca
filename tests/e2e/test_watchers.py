"""Many watchers beside a writer: each gets every event of its filter once, in sequence order,
live from memory or caught up from the store; a watcher that does not read holds up no one."""

import datetime
import threading

import qstrr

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
