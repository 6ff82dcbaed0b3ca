"""Maps from mapping workers (IngestService): sessions with sequence numbers, chunked uploads
that commit only when complete and checksummed, resume after an interruption or a SIGKILL of
qstrrd, bad input refused with nothing stored, and the command line's PLY, PCD and XYZ."""

import datetime
import struct
import threading
import zlib

import grpc
import pytest

import qstrr
from qstrr.v1 import ingest_pb2, ingest_pb2_grpc

T0 = datetime.datetime(2026, 12, 12, 5, 0, 0)


def stub(kb):
    return ingest_pb2_grpc.IngestServiceStub(kb.channel)


def points(n, offset=0.0):
    return [(i * 0.01 + offset, (i % 7) * 0.5, (i % 3) * 0.25) for i in range(n)]


def packed(pts):
    return b"".join(struct.pack("<3f", *p) for p in pts)


class Upload:
    """The chunks of one map upload of `pts`, `per` points a chunk."""

    def __init__(self, session, upload_id, pts, per, intensity=False):
        self.session, self.upload_id = session, upload_id
        self.parts = [pts[i:i + per] for i in range(0, len(pts), per)]
        self.intensity = intensity
        self.total = 0
        for p in self.parts:
            self.total = zlib.crc32(self.arrays(p), self.total)
        self.count = len(pts)

    def arrays(self, part):
        xyz = packed(part)
        return xyz + (struct.pack(f"<{len(part)}f", *range(len(part))) if self.intensity else b"")

    def chunk(self, index, seq):
        part = self.parts[index]
        c = ingest_pb2.MapChunk(session_id=self.session, seq=seq, upload_id=self.upload_id,
                                index=index, xyz=packed(part))
        if self.intensity:
            c.intensity = struct.pack(f"<{len(part)}f", *range(len(part)))
        c.crc32 = zlib.crc32(self.arrays(part))
        if index == 0:
            h = c.header
            h.frame_id = "map"
            h.acquisition_time.FromDatetime(T0)
            h.point_count = self.count
            h.chunk_count = len(self.parts)
            h.has_intensity = self.intensity
            h.crc32 = self.total
        return c


def register(kb, worker="mapper-1", robot="robot-1"):
    return stub(kb).RegisterWorker(ingest_pb2.RegisterWorkerRequest(
        worker_id=worker, robot_id=robot, map_frame="map"))


def send(kb, chunks):
    """The acks of the chunks over one UploadMap stream."""
    return list(stub(kb).UploadMap(iter(chunks)))


def map_points(kb, map_id):
    data = b"".join(c.xyz for c in stub(kb).GetMap(ingest_pb2.GetMapRequest(map_id=map_id)))
    return [struct.unpack_from("<3f", data, 12 * i) for i in range(len(data) // 12)]


def test_an_upload_commits_with_its_last_chunk(kb):
    s = register(kb)
    assert s.last_seq == 0 and s.session_id.startswith("session-")
    pts = points(2500)
    up = Upload(s.session_id, "scan-1", pts, 1000, intensity=True)
    acks = send(kb, [up.chunk(0, 1), up.chunk(1, 2)])
    assert [a.points_received for a in acks] == [1000, 2000] and not acks[-1].map_id
    # Not visible before it is complete.
    assert list(stub(kb).ListMaps(ingest_pb2.ListMapsRequest()).maps) == []
    status = stub(kb).GetUpload(ingest_pb2.GetUploadRequest(session_id=s.session_id,
                                                            upload_id="scan-1"))
    assert status.chunks_received == 2 and status.points_received == 2000
    last = send(kb, [up.chunk(2, 3)])[0]
    assert last.map_id.startswith("map-")
    maps = stub(kb).ListMaps(ingest_pb2.ListMapsRequest()).maps
    assert [m.map_id for m in maps] == [last.map_id] and maps[0].header.point_count == 2500
    assert map_points(kb, last.map_id) == [tuple(struct.unpack("<3f", struct.pack("<3f", *p)))
                                          for p in pts]
    # The same worker on the same robot and frame resumes its session.
    again = register(kb)
    assert again.session_id == s.session_id and again.last_seq == 3


def test_retries_apply_once_and_gaps_are_refused(kb):
    s = register(kb)
    up = Upload(s.session_id, "scan-1", points(30), 10)
    first = send(kb, [up.chunk(0, 1)])[0]
    # The same message again (a retry after a lost acknowledgement): the same answer, once.
    again = send(kb, [up.chunk(0, 1)])[0]
    assert again.points_received == first.points_received == 10
    with pytest.raises(grpc.RpcError) as e:
        send(kb, [up.chunk(1, 5)])
    assert e.value.code() == grpc.StatusCode.FAILED_PRECONDITION
    assert "expected 2" in e.value.details()
    with pytest.raises(grpc.RpcError) as e:
        send(kb, [up.chunk(2, 2)])  # out of order: chunk 1 is next
    assert e.value.code() == grpc.StatusCode.FAILED_PRECONDITION
    assert "expected chunk 1" in e.value.details()
    bad = up.chunk(1, 2)
    bad.session_id = "session-unknown"
    with pytest.raises(grpc.RpcError) as e:
        send(kb, [bad])
    assert e.value.code() == grpc.StatusCode.NOT_FOUND
    acks = send(kb, [up.chunk(1, 2), up.chunk(2, 3)])
    assert acks[-1].map_id and len(map_points(kb, acks[-1].map_id)) == 30


def damaged(field):
    def change(c):
        if field == "nan":
            c.xyz = c.xyz[:4] + struct.pack("<f", float("nan")) + c.xyz[8:]
        elif field == "inf":
            c.xyz = c.xyz[:8] + struct.pack("<f", float("inf")) + c.xyz[12:]
        elif field == "lengths":
            c.intensity = b"\0" * 8
        elif field == "crc":
            c.crc32 ^= 1
        elif field == "total crc":
            c.header.crc32 ^= 1
        elif field == "empty":
            c.header.point_count = 0
        elif field == "too big":
            c.header.point_count = 10**12
        elif field == "no frame":
            c.header.frame_id = ""
        elif field == "odd bytes":
            c.xyz = c.xyz[:-1]
        return c
    return change


@pytest.mark.parametrize("field, code, words", [
    ("nan", grpc.StatusCode.INVALID_ARGUMENT, "point 0 (0 of the map): xyz y is not a finite"),
    ("inf", grpc.StatusCode.INVALID_ARGUMENT, "xyz z is not a finite"),
    ("lengths", grpc.StatusCode.INVALID_ARGUMENT, "intensity holds 8 bytes"),
    ("crc", grpc.StatusCode.INVALID_ARGUMENT, "checksum"),
    ("total crc", grpc.StatusCode.INVALID_ARGUMENT, "the upload's checksum"),
    ("empty", grpc.StatusCode.INVALID_ARGUMENT, "at least one point"),
    ("too big", grpc.StatusCode.RESOURCE_EXHAUSTED, "limit"),
    ("no frame", grpc.StatusCode.INVALID_ARGUMENT, "frame_id"),
    ("odd bytes", grpc.StatusCode.INVALID_ARGUMENT, "12 (three float32) a point"),
])
def test_bad_chunks_are_refused_and_store_nothing(kb, field, code, words):
    s = register(kb)
    up = Upload(s.session_id, "scan-1", points(5), 5)
    with pytest.raises(grpc.RpcError) as e:
        send(kb, [damaged(field)(up.chunk(0, 1))])
    assert e.value.code() == code and words in e.value.details(), e.value.details()
    assert register(kb).last_seq == 0
    assert list(stub(kb).ListMaps(ingest_pb2.ListMapsRequest()).maps) == []


def test_concurrent_uploads_survive_a_sigkill(qstrrd_factory):
    server = qstrrd_factory()
    workers = 3
    uploads, acked = {}, {w: [] for w in range(workers)}
    with qstrr.Client(server.address) as kb:
        for w in range(workers):
            s = register(kb, worker=f"mapper-{w}", robot=f"robot-{w}")
            uploads[w] = Upload(s.session_id, f"scan-{w}", points(20000, offset=100.0 * w), 500)
    stop = threading.Event()

    def upload(w):
        try:
            with qstrr.Client(server.address) as kb:
                up = uploads[w]
                for ack in stub(kb).UploadMap(up.chunk(i, i + 1) for i in range(len(up.parts))):
                    acked[w].append(ack.index)
                    if stop.is_set():
                        return
        except grpc.RpcError:
            pass  # killed under it

    threads = [threading.Thread(target=upload, args=(w,)) for w in range(workers)]
    for t in threads:
        t.start()
    while sum(len(a) for a in acked.values()) < 20:
        pass
    server.kill()  # SIGKILL while the three stream
    stop.set()
    for t in threads:
        t.join()
    server = qstrrd_factory(db_path=server.db_path)
    with qstrr.Client(server.address) as kb:
        # Nothing half-written is visible: no map yet; every acknowledged chunk is there.
        assert list(stub(kb).ListMaps(ingest_pb2.ListMapsRequest()).maps) == []
        for w in range(workers):
            s = register(kb, worker=f"mapper-{w}", robot=f"robot-{w}")
            up = uploads[w]
            assert s.session_id == up.session
            status = stub(kb).GetUpload(ingest_pb2.GetUploadRequest(
                session_id=s.session_id, upload_id=up.upload_id))
            assert status.chunks_received >= len(acked[w])
            assert s.last_seq == status.chunks_received
            rest = range(status.chunks_received, len(up.parts))
            acks = send(kb, [up.chunk(i, i + 1) for i in rest])
            assert acks[-1].map_id
            got = map_points(kb, acks[-1].map_id)
            assert len(got) == 20000 and got[0] == pytest.approx((100.0 * w, 0, 0))
        assert len(stub(kb).ListMaps(ingest_pb2.ListMapsRequest()).maps) == workers


def test_the_command_line(qstrrd, qstrr_bin, tmp_path):
    from test_cli import Cli

    cli = Cli(qstrr_bin, qstrrd.address)
    # A binary PLY with normals and an extra property.
    pts = points(1200)
    header = ("ply\nformat binary_little_endian 1.0\nelement vertex 1200\n"
              "property float x\nproperty float y\nproperty float z\n"
              "property float nx\nproperty float ny\nproperty float nz\n"
              "property uchar red\nend_header\n").encode()
    body = b"".join(struct.pack("<6fB", *p, 0, 0, 1, 9) for p in pts)
    scan = tmp_path / "scan.ply"
    scan.write_bytes(header + body)
    out = cli.out("map", "upload", str(scan), "--worker", "mapper-1", "--robot", "robot-1",
                  "--frame", "map", "--chunk-points", "500", "--time", "2026-12-12T05:00:00Z")
    assert out.startswith("map map-") and "1200 points in 3 chunks (3 sent now" in out, out
    map_id = out.split()[1].rstrip(":")
    # The same file again: committed already, nothing sent.
    assert "(0 sent now" in cli.out("map", "upload", str(scan), "--worker", "mapper-1",
                                     "--robot", "robot-1", "--frame", "map")
    rows = [line.split() for line in cli.out("map", "list").splitlines()]
    assert rows[0][:2] == ["MAP", "POINTS"] and rows[1][:2] == [map_id, "1200"]
    for name, extra in (("back.pcd", []), ("back.xyz", []), ("back.ply", ["--ascii"])):
        cli.out("map", "get", map_id, "--out", str(tmp_path / name), *extra)
    xyz = (tmp_path / "back.xyz").read_text().splitlines()
    assert len(xyz) == 1200 and [float(v) for v in xyz[1].split()] == pytest.approx(
        [*pts[1], 0, 0, 1])
    assert (tmp_path / "back.pcd").read_bytes().startswith(b"# .PCD v0.7")
    # The PCD uploads again as another map with the same points.
    out = cli.out("map", "upload", str(tmp_path / "back.pcd"), "--worker", "mapper-1",
                  "--robot", "robot-1", "--frame", "map")
    assert "1200 points in 1 chunks" in out
    # Reference maps of an area.
    with qstrr.Client(qstrrd.address) as kb:
        kb.create_entity("Hall", id="hall-2", shape=qstrr.box((0, 0, 0), (30, 20, 5)))
    assert cli.out("map", "reference", "hall-2", "--set", map_id).startswith(
        f"the reference map of hall-2 is {map_id}")
    assert cli.json("map", "reference", "hall-2")["mapId"] == map_id
    err = cli.error("map", "reference", "hall-1")
    assert "NOT_FOUND" in err
    bad = tmp_path / "bad.xyz"
    bad.write_text("1 2 3\n4 5\n")
    err = cli.error("map", "upload", str(bad), "--worker", "w", "--robot", "r", "--frame", "map",
                    rc=2)
    assert "bad.xyz:2: expected 'x y z'" in err


def test_the_python_client(kb):
    s = kb.register_worker("mapper-9", "robot-9", "map")
    assert s.last_seq == 0
    pts = points(2500)
    info = kb.upload_map(s, "scan-py", pts, T0, chunk_points=1000, label="hall 2")
    assert info.point_count == 2500 and info.frame == "map" and info.id.startswith("map-")
    assert kb.session(s.id).last_seq == 3
    # The same upload again: committed already, nothing sent.
    assert kb.upload_map(s, "scan-py", pts, T0, chunk_points=1000).id == info.id
    assert kb.session(s.id).last_seq == 3
    assert kb.map_points(info.id)[1] == pytest.approx(pts[1])
    assert [m.id for m in kb.maps()] == [info.id]
    kb.create_entity("Hall", id="hall-2", shape=qstrr.box((0, 0, 0), (30, 20, 5)))
    assert kb.set_reference_map(info.id, "hall-2").reference_of == ("hall-2",)
    assert kb.reference_map("hall-2").id == info.id
    # A crate put down: change detection finds it.
    crate = [(10 + 0.05 * i, 5 + 0.05 * j, 1 + 0.05 * k) for i in range(6) for j in range(6)
             for k in range(6)]
    scan = kb.upload_map(s, "scan-2", pts + crate, T0, chunk_points=1000)
    changes = kb.detect_changes(scan.id, area="hall-2")
    assert changes.reference_map == info.id and len(changes.appeared) == 1
    c = changes.appeared[0]
    assert c.point_count == len(crate) and c.min == pytest.approx((10, 5, 1), abs=1e-5)
    assert len(c.hull) == 8 and len(c.points) == len(crate)
    with pytest.raises(qstrr.QstrrError) as e:
        kb.map_info("map-nope")
    assert e.value.code == grpc.StatusCode.NOT_FOUND


def test_a_retry_must_repeat_the_message_and_sessions_are_per_robot(kb):
    s = register(kb)
    up = Upload(s.session_id, "scan-1", points(20), 10)
    send(kb, [up.chunk(0, 1)])
    other = Upload(s.session_id, "scan-1", points(20, offset=5.0), 10)
    with pytest.raises(grpc.RpcError) as e:
        send(kb, [other.chunk(0, 1)])  # seq 1 again, other points
    assert e.value.code() == grpc.StatusCode.FAILED_PRECONDITION
    assert "retry must repeat" in e.value.details()
    # The worker on another robot, then back: its first session again.
    assert register(kb, robot="robot-2").session_id != s.session_id
    back = register(kb)
    assert back.session_id == s.session_id and back.last_seq == 1


def test_a_store_without_its_points_file_does_not_start(qstrrd_factory):
    server = qstrrd_factory()
    with qstrr.Client(server.address) as kb:
        s = register(kb)
        up = Upload(s.session_id, "scan-1", points(10), 10)
        send(kb, [up.chunk(0, 1)])
    server.stop()
    points_file = server.db_path.parent / (server.db_path.name + "-points")
    points_file.write_bytes(b"")  # a restore that forgot it
    again = qstrrd_factory(db_path=server.db_path, start=False)
    with pytest.raises(AssertionError) as e:
        again.start()
    assert "restore it together with the database" in str(e.value)


def room_points():
    """A 6 x 4 x 3 m room sampled every 10 cm on its floor, ceiling and four walls."""
    pts = []
    steps = lambda a, b: [a + 0.1 * i for i in range(int(round((b - a) / 0.1)) + 1)]
    for x in steps(0, 6):
        for y in steps(0, 4):
            pts += [(x, y, 0), (x, y, 3)]
        for z in steps(0.1, 2.9):
            pts += [(x, 0, z), (x, 4, z)]
    for y in steps(0.1, 3.9):
        for z in steps(0.1, 2.9):
            pts += [(0, y, z), (6, y, z)]
    return pts


def test_a_map_segmented_into_floor_ceiling_and_walls(qstrrd, qstrr_bin, tmp_path):
    from test_cli import Cli

    cli = Cli(qstrr_bin, qstrrd.address)
    (tmp_path / "room.xyz").write_text("".join(f"{x:.3f} {y:.3f} {z:.3f}\n"
                                               for x, y, z in room_points()))
    out = cli.out("map", "upload", str(tmp_path / "room.xyz"), "--worker", "mapper-1", "--robot",
                  "robot-1", "--frame", "map", "--sensor-position", "3,2,1.5", "--time",
                  "2026-12-12T05:00:00Z")
    map_id = out.split()[1].rstrip(":")
    doc = cli.json("map", "segment", map_id, "--min-points", "50", "--commit")
    kinds = [s["conceptName"] for s in doc["segments"]]
    assert kinds == ["Floor", "Ceiling", "Wall", "Wall", "Wall", "Wall"], kinds
    assert doc["segments"][0]["normal"]["z"] == pytest.approx(1, abs=0.01)
    assert doc["segments"][1]["normal"]["z"] == pytest.approx(-1, abs=0.01)
    relations = {(r.get("subject", 0), r["relation"], r.get("object", 0)) for r in doc["relations"]}
    assert (1, "above", 0) in relations and (0, "parallel", 1) in relations
    assert sum(1 for r in relations if r[1] == "orthogonal") == 4 * 2 + 4  # walls to slabs, walls
    with qstrr.Client(qstrrd.address) as kb:
        floor = doc["segments"][0]["entityId"]
        assert kb.get_entity(floor).concept == "Floor"
        ceiling = doc["segments"][1]["entityId"]
        assert [r.object for r in kb.relations(entity=ceiling, relation="above")] == [floor]
        assert kb.reference_map  # the client knows the map API
    text = cli.out("map", "segment", map_id, "--min-points", "50")
    assert text.startswith("6 planes, 6 of them a floor, a ceiling or a wall")
    # A map's segmentation is committed once, all of it: again, nothing is written.
    assert floor == f"{map_id}:segment-0"
    err = cli.error("map", "segment", map_id, "--min-points", "50", "--commit")
    assert "ALREADY_EXISTS" in err and "committed already" in err, err
    with qstrr.Client(qstrrd.address) as kb:
        assert len(list(kb.list_entities(concept="Floor"))) == 1
        assert len(list(kb.relations(entity=ceiling, relation="above"))) == 1
    # Without a sensor pose the middle of the cloud stands for the sensor.
    out = cli.out("map", "upload", str(tmp_path / "room.xyz"), "--worker", "mapper-1", "--robot",
                  "robot-1", "--frame", "map", "--upload-id", "room-no-pose")
    doc = cli.json("map", "segment", out.split()[1].rstrip(":"), "--min-points", "50")
    assert [s["conceptName"] for s in doc["segments"]][:2] == ["Floor", "Ceiling"]
    err = cli.error("map", "segment", "map-nope")
    assert "NOT_FOUND" in err


def test_a_map_is_segmented_into_the_building_of_the_robot_that_mapped_it(qstrrd, qstrr_bin,
                                                                          tmp_path):
    from test_cli import Cli

    cli = Cli(qstrr_bin, qstrrd.address)
    with qstrr.Client(qstrrd.address) as kb:
        kb.create_entity("Building", id="depot")
        kb.create_entity("Robot", id="robot-7", building="depot")
    (tmp_path / "room.xyz").write_text("".join(f"{x:.3f} {y:.3f} {z:.3f}\n"
                                               for x, y, z in room_points()))
    out = cli.out("map", "upload", str(tmp_path / "room.xyz"), "--worker", "mapper-7", "--robot",
                  "robot-7", "--frame", "map", "--sensor-position", "3,2,1.5")
    doc = cli.json("map", "segment", out.split()[1].rstrip(":"), "--min-points", "50",
                   "--commit")
    with qstrr.Client(qstrrd.address) as kb:
        segments = {e.id for e in kb.list_entities(building="depot", without_shapes=True)}
        assert {s["entityId"] for s in doc["segments"]} <= segments
        assert len(list(kb.relations(building="depot"))) == len(doc["relations"])
