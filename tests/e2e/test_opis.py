"""Objects of potential interest reported by mapping workers: an entity whose shape is the
convex hull of the points, or merged with the object already there; its relations and events
derived on arrival; retries applied once; bad reports refused; a restarted qstrrd goes on."""

import datetime
import struct
from pathlib import Path

import grpc
import pytest

import qstrr
from qstrr.v1 import ingest_pb2, ingest_pb2_grpc

T1 = datetime.datetime(2026, 12, 12, 14, 3, 0)
BEFORE = T1 - datetime.timedelta(days=1)


def stub(kb):
    return ingest_pb2_grpc.IngestServiceStub(kb.channel)


def cube(x, y, side=0.4, z=0.05, n=5):
    pts = [(x + side * i / (n - 1), y + side * j / (n - 1), z + side * k / (n - 1))
           for i in range(n) for j in range(n) for k in range(n)]
    return b"".join(struct.pack("<3f", *p) for p in pts)


def building(kb):
    kb.create_entity("Hall", id="hall-2", shape=qstrr.box((0, 0, 0), (30, 20, 5)),
                     valid_time=BEFORE)
    kb.create_entity("CameraRangeSpace", id="cam-7-view", shape=qstrr.box((5, 5, 0), (15, 15, 3)),
                     valid_time=BEFORE)
    return kb.register_worker("mapper-1", "robot-1", "map")


def report(session, seq, label, xyz, at=T1, confidence=0.9):
    r = ingest_pb2.OpiReport(session_id=session.id, seq=seq, label=label, confidence=confidence,
                             xyz=xyz)
    r.observed.FromDatetime(at)
    return r


def send(kb, *reports):
    return list(stub(kb).ReportOpis(ingest_pb2.ReportOpisRequest(reports=reports)).outcomes)


def test_a_backpack_appears_in_hall_2(kb):
    s = building(kb)
    out, = send(kb, report(s, 1, "backpack", cube(10, 10)))
    assert out.concept_name == "Backpack" and not out.merged and out.observations == 1
    assert {(r.entity_id, r.relation) for r in out.relations} == {("hall-2", "NTPP"),
                                                                 ("cam-7-view", "NTPP")}
    backpack = out.entity_id
    got = sorted((e.type, e.object_id) for e in out.events)
    assert got == [("onEnter", "cam-7-view"), ("onEnter", "hall-2"),
                   ("onStartInside", "cam-7-view"), ("onStartInside", "hall-2")]
    events = list(kb.events(entity=backpack))
    assert {e.time.ns for e in events} == {qstrr.to_ns(T1)}  # "at 14:03"
    r = kb.relation_at(backpack, "hall-2", at=T1 + datetime.timedelta(minutes=1))
    assert r.relation == "NTPP" and r.since.ns == qstrr.to_ns(T1)
    e = kb.get_entity(backpack)
    assert e.concept == "Backpack" and e.shape.WhichOneof("kind") == "convex_hull"
    # Seen again a little further on: the same backpack, two observations, nothing new happened.
    again, = send(kb, report(s, 2, "Backpack", cube(10.1, 10), at=T1 + datetime.timedelta(hours=1)))
    assert again.merged and again.entity_id == backpack and again.observations == 2
    assert list(again.events) == []
    # A suitcase in the same place is another object.
    other, = send(kb, report(s, 3, "suitcase", cube(10, 10)))
    assert not other.merged and other.entity_id != backpack
    observations = stub(kb).ListObservations(
        ingest_pb2.ListObservationsRequest(entity_id=backpack)).observations
    assert [o.seq for o in observations] == [1, 2] and observations[0].point_count == 125


def test_retries_apply_once_and_bad_reports_change_nothing(kb):
    s = building(kb)
    first, = send(kb, report(s, 1, "trash_bin", cube(2, 2)))
    retry, = send(kb, report(s, 1, "trash_bin", cube(2, 2)))
    assert retry.entity_id == first.entity_id and list(retry.events) == []
    assert len(list(kb.list_entities(concept="TrashBin"))) == 1

    def refused(r, code, words):
        with pytest.raises(grpc.RpcError) as e:
            send(kb, r)
        assert e.value.code() == code and words in e.value.details(), e.value.details()

    refused(report(s, 5, "backpack", cube(3, 3)), grpc.StatusCode.FAILED_PRECONDITION,
            "expected 2")
    refused(report(s, 2, "gizmo", cube(3, 3)), grpc.StatusCode.INVALID_ARGUMENT, "'gizmo'")
    three = b"".join(struct.pack("<3f", *p) for p in ((0, 0, 0), (1, 0, 0), (0, 1, 0)))
    refused(report(s, 2, "backpack", three), grpc.StatusCode.INVALID_ARGUMENT,
            "at least 4 points")
    flat = b"".join(struct.pack("<3f", i, j, 0) for i in range(3) for j in range(3))
    refused(report(s, 2, "backpack", flat), grpc.StatusCode.INVALID_ARGUMENT, "one plane")
    nan = cube(3, 3)[:4] + struct.pack("<f", float("nan")) + cube(3, 3)[8:]
    refused(report(s, 2, "backpack", nan), grpc.StatusCode.INVALID_ARGUMENT, "finite")
    refused(report(s, 2, "backpack", cube(3, 3), confidence=1.5),
            grpc.StatusCode.INVALID_ARGUMENT, "confidence")
    # A batch is all or nothing: the second report is bad, the first is not applied either.
    refused(ingest_pb2.OpiReport(), grpc.StatusCode.INVALID_ARGUMENT, "observed: required")
    with pytest.raises(grpc.RpcError):
        send(kb, report(s, 2, "backpack", cube(3, 3)), report(s, 3, "gizmo", cube(4, 4)))
    assert kb.session(s.id).last_seq == 1
    assert list(kb.list_entities(concept="Backpack")) == []


def test_a_retried_batch_writes_no_points_again(kb, qstrrd):
    s = building(kb)
    batch = [report(s, 1, "backpack", cube(2, 2)), report(s, 2, "suitcase", cube(6, 6))]
    first = send(kb, *batch)
    points = Path(str(qstrrd.db_path) + "-points")
    size = points.stat().st_size
    assert size >= 2 * 125 * 12
    again = send(kb, *batch)
    assert [o.entity_id for o in again] == [o.entity_id for o in first]
    assert points.stat().st_size == size
    # A retry and a new report in one batch: only the new one's points are written.
    mixed = send(kb, batch[1], report(s, 3, "backpack", cube(9, 9)))
    assert mixed[0].entity_id == first[1].entity_id and mixed[1].observations == 1
    assert points.stat().st_size == size + 125 * 12


def test_a_restarted_qstrrd_knows_where_the_objects_are(qstrrd_factory):
    first = qstrrd_factory()
    with qstrr.Client(first.address) as kb:
        s = building(kb)
        backpack = send(kb, report(s, 1, "backpack", cube(10, 10)))[0].entity_id
    first.kill()
    second = qstrrd_factory(db_path=first.db_path)
    with qstrr.Client(second.address) as kb:
        s = kb.register_worker("mapper-1", "robot-1", "map")
        assert s.last_seq == 1
        again, = send(kb, report(s, 2, "backpack", cube(10.05, 10),
                                 at=T1 + datetime.timedelta(hours=2)))
        # Merged, and no second onEnter: the restarted monitor knows it is in the hall already.
        assert again.merged and again.entity_id == backpack and list(again.events) == []
        assert len(list(kb.events(entity=backpack))) == 4


def test_the_python_client(kb):
    s = building(kb)
    points = [struct.unpack_from("<3f", cube(20, 12), 12 * i) for i in range(125)]
    out, = kb.report_opis(s, [{"label": "Suitcase", "points": points, "observed": T1,
                               "confidence": 0.8}])
    assert out.concept == "Suitcase" and not out.merged
    assert out.relations == (("hall-2", "NTPP"),)
    assert sorted(e.type for e in out.events) == ["onEnter", "onStartInside"]
    with pytest.raises(qstrr.QstrrError) as e:
        kb.report_opis(s, [{"label": "unicorn", "points": points, "observed": T1}])
    assert e.value.code == grpc.StatusCode.INVALID_ARGUMENT and "unicorn" in e.value.message


def test_acknowledged_opis_survive_a_sigkill_once(qstrrd_factory):
    import threading

    server = qstrrd_factory()
    with qstrr.Client(server.address) as kb:
        s = building(kb)
    acked = []
    stop = threading.Event()

    def worker():
        try:
            with qstrr.Client(server.address) as kb:
                for b in range(1000):
                    if stop.is_set():
                        return
                    batch = [report(s, 10 * b + k + 1, "backpack", cube(1 + 2.5 * k, 1 + 1.5 * b % 18))
                             for k in range(10)]
                    out = send(kb, *batch)
                    acked.extend(o.entity_id for o in out)
        except grpc.RpcError:
            pass  # killed under it

    thread = threading.Thread(target=worker)
    thread.start()
    while len(acked) < 50:
        pass
    server.kill()
    stop.set()
    thread.join()
    server = qstrrd_factory(db_path=server.db_path)
    with qstrr.Client(server.address) as kb:
        session = kb.register_worker("mapper-1", "robot-1", "map")
        assert session.last_seq % 10 == 0  # whole batches only
        assert session.last_seq >= len(acked)
        stored = {e.id for e in kb.list_entities(concept="Backpack")}
        assert set(acked) <= stored  # every acknowledged OPI is there
        observations = sum(len(stub(kb).ListObservations(
            ingest_pb2.ListObservationsRequest(entity_id=e)).observations) for e in stored)
        assert observations == session.last_seq  # each report once
        # The worker resumes where the store says it stopped: a retry of the last batch is
        # answered as before and applies nothing.
        last = session.last_seq // 10 - 1
        again = send(kb, *[report(s, 10 * last + k + 1, "backpack",
                                  cube(1 + 2.5 * k, 1 + 1.5 * last % 18)) for k in range(10)])
        assert kb.session(s.id).last_seq == session.last_seq
        assert all(o.entity_id in stored for o in again)


def box_mesh(lo, hi):
    """A box as a closed mesh, its triangles counter-clockwise seen from outside."""
    v = [(x, y, z) for z in (lo[2], hi[2]) for y in (lo[1], hi[1]) for x in (lo[0], hi[0])]
    t = [(0, 2, 1), (1, 2, 3), (4, 5, 6), (5, 7, 6), (0, 1, 4), (1, 5, 4),
         (2, 6, 3), (3, 6, 7), (0, 4, 2), (2, 4, 6), (1, 3, 5), (3, 7, 5)]
    return qstrr.mesh(v, t)


def test_an_opi_given_as_a_mesh(kb):
    s = building(kb)
    r = report(s, 1, "Box", b"")
    r.mesh.CopyFrom(box_mesh((12, 12, 0.1), (12.5, 12.5, 0.6)))
    out, = send(kb, r)
    assert out.concept_name == "Box" and ("hall-2", "NTPP") in {(x.entity_id, x.relation)
                                                               for x in out.relations}
    assert kb.get_entity(out.entity_id).shape.WhichOneof("kind") == "mesh"
    both = report(s, 2, "Box", cube(3, 3))
    both.mesh.CopyFrom(box_mesh((0, 0, 0), (1, 1, 1)))
    with pytest.raises(grpc.RpcError) as e:
        send(kb, both)
    assert e.value.code() == grpc.StatusCode.INVALID_ARGUMENT and "not both" in e.value.details()


def test_reports_out_of_order_or_changed_are_refused(kb):
    s = building(kb)
    with pytest.raises(grpc.RpcError) as e:  # one seq twice in a batch
        send(kb, report(s, 1, "backpack", cube(3, 3)), report(s, 1, "suitcase", cube(6, 3)))
    assert e.value.code() == grpc.StatusCode.INVALID_ARGUMENT and "not after" in e.value.details()
    send(kb, report(s, 1, "backpack", cube(3, 3)))
    with pytest.raises(grpc.RpcError) as e:  # a "retry" that is another report
        send(kb, report(s, 1, "suitcase", cube(8, 8)))
    assert e.value.code() == grpc.StatusCode.FAILED_PRECONDITION
    assert "retry must repeat" in e.value.details()
    later = T1 + datetime.timedelta(hours=2)
    send(kb, report(s, 2, "backpack", cube(3.05, 3), at=later))
    with pytest.raises(grpc.RpcError) as e:  # seen again, but before the newest observation
        send(kb, report(s, 3, "backpack", cube(3.1, 3), at=T1 + datetime.timedelta(hours=1)))
    assert e.value.code() == grpc.StatusCode.FAILED_PRECONDITION and "time order" in e.value.details()
    assert kb.session(s.id).last_seq == 2


def test_an_opi_is_not_merged_into_a_building_part(kb):
    s = building(kb)
    kb.create_entity("Wall", id="wall-north", shape=qstrr.box((0, 19.8, 0), (30, 20, 5)),
                     valid_time=BEFORE)
    out, = send(kb, report(s, 1, "wall", cube(10, 19.7)))
    assert not out.merged and out.entity_id != "wall-north"
    assert kb.get_entity("wall-north").shape.WhichOneof("kind") == "box"


def test_an_opi_belongs_to_the_building_of_the_robot_that_saw_it(kb):
    """Two depots with a hall each at the same local coordinates; robot-1 drives in the north
    one. Its backpack is the north depot's: related to the north hall only, and a backpack of
    the south depot at the same coordinates is another object, never merged with it."""
    for depot in ("north", "south"):
        kb.create_entity("Building", id=depot, valid_time=BEFORE)
        kb.create_entity("Hall", id=f"hall-{depot}", building=depot,
                         shape=qstrr.box((0, 0, 0), (30, 20, 5)), valid_time=BEFORE)
        kb.create_entity("Robot", id=f"robot-{depot}", building=depot,
                         shape=qstrr.box((0, 0, 0), (0.5, 0.5, 0.5)), valid_time=BEFORE)
    north = kb.register_worker("mapper-1", "robot-north", "map")
    south = kb.register_worker("mapper-2", "robot-south", "map")
    seen, = send(kb, report(north, 1, "backpack", cube(10, 10)))
    assert {(r.entity_id, r.relation) for r in seen.relations} == {("hall-north", "NTPP")}
    assert kb.get_entity(seen.entity_id).building == "north"
    assert [e.object for e in kb.events(entity=seen.entity_id)] == ["hall-north"] * 2
    other, = send(kb, report(south, 1, "backpack", cube(10, 10)))
    assert not other.merged and other.entity_id != seen.entity_id
    assert kb.get_entity(other.entity_id).building == "south"
    assert {(r.entity_id, r.relation) for r in other.relations} == {("hall-south", "NTPP")}
    # Seen again by the north robot: merged with the north one.
    again, = send(kb, report(north, 2, "backpack", cube(10.1, 10),
                             at=T1 + datetime.timedelta(minutes=5)))
    assert again.merged and again.entity_id == seen.entity_id
    # A robot that is no entity reports into the default building, as before buildings.
    lost = kb.register_worker("mapper-3", "robot-x", "map")
    loose, = send(kb, report(lost, 1, "backpack", cube(10, 10)))
    assert kb.get_entity(loose.entity_id).building == "" and not loose.relations
