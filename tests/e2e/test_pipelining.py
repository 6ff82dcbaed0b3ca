"""StreamPoses pipelined: batches sent ahead of their acknowledgements (issue 13, part 4).

The server reads ahead and commits consecutive batches of one kind together; what a client sees
must not depend on that: one acknowledgement per batch, in order, each sample stored once, and
the rule of a refused batch (docs/api.md): the batches before it are applied and acknowledged as
if sent alone, it ends the stream with its own error naming its own sample, and nothing after it
is applied, also when it was sent already.
"""

import threading
import time

import grpc
import pytest

import qstrr
from qstrr.v1 import pose_pb2

S = 1_000_000_000
MS = 1_000_000
T0 = 1_767_225_600 * S  # 2026-01-01
# When the robots begin to exist: before their first samples.
BORN = qstrr.Time.from_ns(T0 - 3600 * S)


def request(samples, batch_id, correction=False):
    req = pose_pb2.AppendPosesRequest(batch_id=batch_id, correction=correction)
    for entity, t, position in samples:
        s = req.samples.add(entity_id=entity, frame_id="map")
        if t is not None:
            s.valid_time.seconds, s.valid_time.nanos = divmod(t, S)
        s.pose.position.x, s.pose.position.y, s.pose.position.z = position
        s.pose.orientation.w = 1.0
    return req


def stream_all(kb, requests):
    """Sends every request without waiting for any acknowledgement; returns (acks, error)."""
    call = kb.pose_stub.StreamPoses(iter(requests))
    acks = []
    try:
        for a in call:
            acks.append(a)
    except grpc.RpcError as e:
        return acks, e
    return acks, None


def test_many_batches_in_flight_are_acknowledged_in_order_and_stored_once(kb):
    kb.create_entity("Robot", id="pa", valid_time=BORN)
    kb.create_entity("Robot", id="pb", valid_time=BORN)
    n = 400

    def batches():
        for b in range(n):
            yield [qstrr.PoseSample(e, T0 + (b * 5 + i) * MS, (b, i, k))
                   for i in range(5) for k, e in enumerate(("pa", "pb"))]

    acks = list(kb.stream_poses(batches(), window=64))
    assert [a.batch_id for a in acks] == list(range(1, n + 1))
    assert all(a.accepted == 10 for a in acks)
    times = [a.record_time.ns for a in acks]
    assert times == sorted(times)
    # Batches committed together share their record time: with 64 in flight some were.
    assert len(set(times)) < n
    for k, e in enumerate(("pa", "pb")):
        got = list(kb.poses(e, page_size=100_000))
        assert [s.time.ns for s in got] == [T0 + j * MS for j in range(5 * n)]
        assert [s.position for s in got] == [(b, i, k) for b in range(n) for i in range(5)]


# Batch 15 of 30 is refused; each way of refusing it is found at another stage (the conversion,
# the knowledge base's checks, the store).
REFUSALS = {
    "no-valid-time": (lambda t: ("r1", None, (0, 0, 0)),
                      grpc.StatusCode.INVALID_ARGUMENT,
                      "batch 15: samples[3].valid_time is required"),
    "not-after-the-batchs-previous": (lambda t: ("r1", t - 3 * MS, (0, 0, 0)),
                                      grpc.StatusCode.INVALID_ARGUMENT,
                                      "batch 15: samples[3].valid_time: "),
    "unknown-entity": (lambda t: ("ghost", t, (0, 0, 0)),
                       grpc.StatusCode.NOT_FOUND,
                       "batch 15: samples[3]: entity 'ghost' "),
    # Older than r0's samples of batch 1: within batches merged it is refused at another index
    # (or, merged with batch 1, as out of order); alone it is not newer than what is stored, and
    # the message must be the one of batch 15 alone.
    "not-newer-than-stored": (lambda t: ("r0", T0 + 5000, (0, 0, 0)),
                              grpc.StatusCode.FAILED_PRECONDITION,
                              "batch 15: samples[3]: entity 'r0' at "),
}


@pytest.mark.parametrize("refusal", list(REFUSALS))
def test_a_refused_batch_in_a_pipelined_stream(kb, refusal):
    make_bad, code, message = REFUSALS[refusal]
    kb.create_entity("Robot", id="r0", valid_time=BORN)
    kb.create_entity("Robot", id="r1", valid_time=BORN)

    def t(b, i):
        return T0 + S + (b * 4 + i) * MS

    # Batch 1 is large, so that the ones after it queue while it commits and go together.
    requests = [request([("r0", T0 + j * 1000, (j, 0, 0)) for j in range(20_000)], 1)]
    for b in range(2, 31):
        samples = [("r1", t(b, i), (b, i, 0)) for i in range(4)]
        if b == 15:
            samples[3] = make_bad(t(b, 3))
        requests.append(request(samples, b))
    acks, error = stream_all(kb, requests)

    assert [a.batch_id for a in acks] == list(range(1, 15))
    assert error is not None and error.code() == code, error
    assert error.details().startswith(message), error.details()
    assert len(list(kb.poses("r0", page_size=100_000))) == 20_000
    got = [(s.time.ns, s.position) for s in kb.poses("r1", page_size=100_000)]
    assert got == [(t(b, i), (b, i, 0)) for b in range(2, 15) for i in range(4)]


def test_correction_batches_out_of_order_across_batches_all_apply(kb):
    """Corrections going back in time batch after batch: together they are refused (valid times
    must increase per entity within a batch), so they go one at a time, and all apply."""
    kb.create_entity("Robot", id="rc", valid_time=BORN)
    list(kb.stream_poses([[qstrr.PoseSample("rc", T0 + k * S, (k, 0, 0)) for k in range(40)]]))
    corrections = [qstrr.Batch([qstrr.PoseSample("rc", T0 + (39 - b) * S, (-b, 1, 1))],
                               correction=True, batch_id=b + 1) for b in range(30)]
    acks = list(kb.stream_poses(corrections, window=64))
    assert [a.batch_id for a in acks] == list(range(1, 31))
    for b in range(30):
        assert kb.pose_at("rc", T0 + (39 - b) * S).position == (-b, 1, 1)
    assert kb.pose_at("rc", T0 + 9 * S).position == (9, 0, 0)


def test_plain_and_correction_batches_mixed_keep_their_order(kb):
    kb.create_entity("Robot", id="rm", valid_time=BORN)

    def batches():
        for b in range(60):
            if b % 3 == 2:  # corrects the first sample of the batch before it
                yield qstrr.Batch([qstrr.PoseSample("rm", T0 + (b - 1) * S, (b, 9, 9))],
                                  correction=True)
            else:
                yield [qstrr.PoseSample("rm", T0 + b * S, (b, 0, 0))]

    acks = list(kb.stream_poses(batches(), window=32))
    assert [a.batch_id for a in acks] == list(range(1, 61))
    for b in range(60):
        if b % 3 == 1:
            assert kb.pose_at("rm", T0 + b * S).position == (b + 1, 9, 9)
        elif b % 3 == 0:
            assert kb.pose_at("rm", T0 + b * S).position == (b, 0, 0)


def test_the_error_comes_while_the_client_keeps_the_stream_open(kb):
    """The server reads ahead: when a batch is refused while it waits for the next one, the
    stream ends at once (it does not wait for the client to send or close)."""
    kb.create_entity("Robot", id="ro", valid_time=BORN)
    hold = threading.Event()

    def batches():
        yield [qstrr.PoseSample("ro", T0, (0, 0, 0))]
        yield [qstrr.PoseSample("nobody", T0, (0, 0, 0))]
        hold.wait(20)  # a robot with nothing to send for a while

    start = time.monotonic()
    acked = []
    try:
        with pytest.raises(qstrr.QstrrError) as info:
            for a in kb.stream_poses(batches()):
                acked.append(a.batch_id)
    finally:
        hold.set()
    assert time.monotonic() - start < 10
    assert acked == [1]
    assert info.value.code == grpc.StatusCode.NOT_FOUND
    assert "batch 2: samples[0]: entity 'nobody'" in info.value.message


def test_a_stream_after_a_refusal_resumes_from_the_last_acknowledged_batch(kb):
    kb.create_entity("Robot", id="rr", valid_time=BORN)
    requests = [request([("rr", T0 + b * S, (b, 0, 0))], b) for b in range(1, 11)]
    requests[5] = request([("rr", T0, (0, 0, 0))], 6)  # not newer than batch 1's
    acks, error = stream_all(kb, requests)
    assert [a.batch_id for a in acks] == [1, 2, 3, 4, 5]
    assert error.code() == grpc.StatusCode.FAILED_PRECONDITION
    # Resent after the last acknowledged one, fixed: the stream takes them.
    fixed = [request([("rr", T0 + b * S, (b, 0, 0))], b) for b in range(6, 11)]
    acks, error = stream_all(kb, fixed)
    assert error is None and [a.batch_id for a in acks] == list(range(6, 11))
    assert [s.position for s in kb.poses("rr")] == [(b, 0, 0) for b in range(1, 11)]
