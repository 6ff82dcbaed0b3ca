"""Durability: clients stream pose batches over StreamPoses, qstrrd is killed with SIGKILL in
the middle of the stream, restarted on the same database, and every acknowledged sample must be
there, exactly (same valid time, frame, position and orientation), once.

Also checked, because StreamPoses applies batches atomically and in order: what is stored of a
stream is whole batches, and they are the first m batches sent (m >= the acknowledged ones), so a
client can resume after its last stored batch. Each kill point runs in a few seconds; a stream
that would outlast the kill point's deadline fails the test rather than hang.

The streams are pipelined (issue 13, part 4): up to `window` batches are sent ahead of their
acknowledgements (8 unless the kill point says; the client's default is 32), and the server commits
queued batches together; 1 waits for each acknowledgement.
"""

import math
import threading
import time

import pytest

import qstrr

S = 1_000_000_000
T0 = 1_735_689_600 * S
SAMPLES_PER_ENTITY = 20  # per batch, for each of the stream's two entities
MAX_BATCHES = 50_000
STREAM_DEADLINE_S = 20.0
STEP_NS = 1_000_000  # 1 ms between consecutive samples of an entity


def entities(stream):
    return (f"s{stream}-a", f"s{stream}-b")


def sample_values(stream, b, i, k):
    """The pose of sample i of batch b for entity k of a stream: not round numbers, so that a
    lost bit shows. The quaternion is unit by construction (the server normalises; it must not
    change a unit one beyond rounding)."""
    angle = 0.001 * (b * SAMPLES_PER_ENTITY + i) + k
    position = (b + i / 7.0, -b * 0.1 + k, math.pi * (i + 1) / (stream + 3))
    orientation = (math.cos(angle / 2), 0.0, 0.0, math.sin(angle / 2))
    return position, orientation


def valid_time(b, i):
    return T0 + ((b - 1) * SAMPLES_PER_ENTITY + i) * STEP_NS


def batch(stream, b):
    out = []
    for i in range(SAMPLES_PER_ENTITY):
        for k, e in enumerate(entities(stream)):
            position, orientation = sample_values(stream, b, i, k)
            out.append(qstrr.PoseSample(e, valid_time(b, i), position, orientation,
                                        frame=f"map{k}"))
    return out


class Stream(threading.Thread):
    """One StreamPoses call in its own thread, sending batches first..MAX_BATCHES."""

    def __init__(self, address, stream, first=1, last=MAX_BATCHES, on_ack=None, window=8):
        super().__init__(daemon=True)
        self.address, self.stream, self.first, self.last = address, stream, first, last
        self.window = window
        self.on_ack = on_ack or (lambda s, a: None)
        self.acked = []
        self.error = None
        self.deadline = time.monotonic() + STREAM_DEADLINE_S
        self.timed_out = False

    def batches(self):
        for b in range(self.first, self.last + 1):
            if time.monotonic() > self.deadline:
                self.timed_out = True
                return
            yield qstrr.Batch(batch(self.stream, b), batch_id=b)

    def run(self):
        with qstrr.Client(self.address) as kb:
            try:
                for a in kb.stream_poses(self.batches(), window=self.window):
                    self.acked.append(a.batch_id)
                    self.on_ack(self, a)
            except qstrr.QstrrError as e:
                self.error = e


def check_stream(kb, stream, acked, sent_up_to):
    """The stored samples of a stream against what was sent; returns the stored batch count."""
    stored = {}
    for k, e in enumerate(entities(stream)):
        got = list(kb.poses(e, page_size=100_000))
        times = [s.time.ns for s in got]
        assert times == sorted(set(times)), f"{e}: duplicate or unordered samples"
        for s in got:
            offset = (s.time.ns - T0) // STEP_NS
            b, i = offset // SAMPLES_PER_ENTITY + 1, offset % SAMPLES_PER_ENTITY
            assert s.time.ns == valid_time(b, i) and 1 <= b <= sent_up_to, (
                f"{e}: a sample at {s.time.isoformat_ns()} that was never sent")
            position, orientation = sample_values(stream, b, i, k)
            assert s.position == position, (e, b, i)
            assert all(abs(x - y) <= 1e-15 for x, y in zip(s.orientation, orientation)), (e, b, i)
            assert s.frame == f"map{k}"
            stored.setdefault(b, []).append((k, i))
    batches = sorted(stored)
    for b in batches:
        assert len(stored[b]) == 2 * SAMPLES_PER_ENTITY, f"batch {b} is stored in part"
    m = len(batches)
    assert batches == list(range(1, m + 1)), (
        f"stored batches are not a prefix of those sent: {batches[:5]}...{batches[-5:]}")
    assert acked == list(range(1, len(acked) + 1)), "acknowledgements out of order"
    missing = sorted(set(acked) - set(batches))
    assert not missing, f"acknowledged batches lost: {missing[:10]} ({len(missing)})"
    return m


KILL_POINTS = [
    pytest.param(dict(streams=1, acks=1), id="1-stream-after-1-ack"),
    pytest.param(dict(streams=1, acks=9), id="1-stream-after-9-acks"),
    pytest.param(dict(streams=1, acks=60), id="1-stream-after-60-acks"),
    pytest.param(dict(streams=1, seconds=0.02), id="1-stream-after-20ms"),
    pytest.param(dict(streams=1, seconds=0.35), id="1-stream-after-350ms"),
    pytest.param(dict(streams=3, seconds=0.15), id="3-streams-after-150ms"),
    pytest.param(dict(streams=3, acks=25), id="3-streams-after-25-acks"),
    pytest.param(dict(streams=1, acks=9, window=1), id="1-stream-unpipelined-after-9-acks"),
    pytest.param(dict(streams=1, acks=1, window=64), id="1-stream-window-64-after-1-ack"),
    pytest.param(dict(streams=1, acks=100, window=64), id="1-stream-window-64-after-100-acks"),
    pytest.param(dict(streams=1, seconds=0.25, window=64), id="1-stream-window-64-after-250ms"),
    pytest.param(dict(streams=3, seconds=0.2, window=64), id="3-streams-window-64-after-200ms"),
]


@pytest.mark.parametrize("point", KILL_POINTS)
def test_sigkill_during_stream_loses_no_acknowledged_sample(qstrrd, point):
    n_streams = point["streams"]
    with qstrr.Client(qstrrd.address) as kb:
        for s in range(n_streams):
            for e in entities(s):
                kb.create_entity("Robot", id=e, valid_time=T0)  # from its first sample

    lock = threading.Lock()
    total = [0]
    killed = threading.Event()

    def kill():
        with lock:
            if not killed.is_set():
                qstrrd.kill()
                killed.set()

    def on_ack(stream, ack):
        if "acks" in point:
            with lock:
                total[0] += 1
                due = total[0] >= point["acks"]
            if due:
                kill()

    streams = [Stream(qstrrd.address, s, on_ack=on_ack, window=point.get("window", 8))
               for s in range(n_streams)]
    timer = threading.Timer(point["seconds"], kill) if "seconds" in point else None
    for st in streams:
        st.start()
    if timer:
        timer.start()
    for st in streams:
        st.join(STREAM_DEADLINE_S + 10)
    if timer:
        timer.cancel()
        timer.join()  # a kill in progress finishes first
    assert killed.is_set(), "the streams ended before qstrrd was killed: " + "; ".join(
        f"stream {st.stream}: {len(st.acked)} acked, error {st.error}" for st in streams)
    for st in streams:
        assert not st.is_alive(), f"stream {st.stream} did not end after the kill"
        assert not st.timed_out, f"stream {st.stream} was still sending at the deadline"
        assert st.error is not None, (
            f"stream {st.stream} ended without an error although qstrrd was killed")
    assert qstrrd.returncode == -9

    qstrrd.restart()
    with qstrr.Client(qstrrd.address) as kb:
        stored = [check_stream(kb, st.stream, st.acked, st.last) for st in streams]
    for st, m in zip(streams, stored):
        print(f"stream {st.stream}: {len(st.acked)} batches acknowledged, {m} stored, "
              f"ended with {st.error.code.name}: {st.error.message}")

    # The streams resume after their last stored batch, and the server takes them.
    resumed = [Stream(qstrrd.address, st.stream, first=m + 1, last=m + 5)
               for st, m in zip(streams, stored)]
    for st in resumed:
        st.start()
    for st in resumed:
        st.join(STREAM_DEADLINE_S + 10)
        assert st.error is None, st.error
        assert st.acked == list(range(st.first, st.last + 1))
    with qstrr.Client(qstrrd.address) as kb:
        for st, m in zip(resumed, stored):
            assert check_stream(kb, st.stream, list(range(1, m + 6)), m + 5) == m + 5
