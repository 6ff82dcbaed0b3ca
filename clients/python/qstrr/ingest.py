"""The ingest half of qstrr.Client (IngestService): mapping workers' sessions, map uploads in
resumable, checksummed chunks, reference maps and change detection (docs/ingest.md)."""

import struct
import zlib
from dataclasses import dataclass
from typing import Any, Optional, Tuple

import grpc

from qstrr import _time
from qstrr.errors import QstrrError
from qstrr.types import _proto_field
from qstrr.v1 import ingest_pb2


@dataclass(frozen=True)
class Session:
    """A mapping worker's session; ``last_seq`` is the last sequence number it applied."""
    id: str
    worker: str
    robot: str
    frame: str
    last_seq: int

    @classmethod
    def from_proto(cls, m):
        return cls(m.session_id, m.worker_id, m.robot_id, m.map_frame, m.last_seq)


@dataclass(frozen=True)
class MapInfo:
    """A committed map: its header's point count, frame and acquisition time, and the areas it
    is the reference model of."""
    id: str
    session: str
    worker: str
    robot: str
    point_count: int
    frame: str
    acquired: Optional[_time.Time]
    reference_of: Tuple[str, ...] = ()
    proto: Any = _proto_field()

    @classmethod
    def from_proto(cls, m):
        return cls(m.map_id, m.session_id, m.worker_id, m.robot_id, m.header.point_count,
                   m.header.frame_id, _time.field_time(m.header, "acquisition_time"),
                   tuple(m.reference_of), m)


@dataclass(frozen=True)
class Candidate:
    """A candidate object of change detection: its points, bounds, centroid and convex hull."""
    point_count: int
    min: Tuple[float, float, float]
    max: Tuple[float, float, float]
    centroid: Tuple[float, float, float]
    hull: Tuple[Tuple[float, float, float], ...]
    points: Tuple[Tuple[float, float, float], ...]

    @classmethod
    def from_proto(cls, m):
        def v(p):
            return (p.x, p.y, p.z)
        return cls(m.point_count, v(m.min), v(m.max), v(m.centroid), tuple(v(p) for p in m.hull),
                   _unpack(m.xyz))


@dataclass(frozen=True)
class OpiOutcome:
    """What an OPI report became: its entity (new or merged into), its relations (entity id,
    RCC-8 of the OPI to it) and the events of its arrival."""
    seq: int
    entity: str
    concept: str
    merged: bool
    observations: int
    relations: Tuple[Tuple[str, str], ...]
    events: Tuple[Any, ...]

    @classmethod
    def from_proto(cls, m):
        from qstrr.events import Event
        return cls(m.seq, m.entity_id, m.concept_name, m.merged, m.observations,
                   tuple((r.entity_id, r.relation) for r in m.relations),
                   tuple(Event.from_proto(e) for e in m.events))


@dataclass(frozen=True)
class Changes:
    reference_map: str
    appeared: Tuple[Candidate, ...]
    disappeared: Tuple[Candidate, ...]
    opi_points: int
    missing_points: int


def _pack(points):
    """Packed little-endian float32 x, y, z from bytes-like data or (x, y, z) triples."""
    if isinstance(points, (bytes, bytearray, memoryview)):
        return bytes(points)
    if hasattr(points, "tobytes"):  # an array of float32 (n, 3), e.g. numpy's
        return points.tobytes()
    flat = [float(c) for p in points for c in p]
    return struct.pack(f"<{len(flat)}f", *flat)


def _unpack(data):
    n = len(data) // 12
    flat = struct.unpack(f"<{3 * n}f", data[:12 * n])
    return tuple(flat[3 * i:3 * i + 3] for i in range(n))


class IngestMixin:
    """The IngestService methods of qstrr.Client (which sets ``ingest_stub``)."""

    def register_worker(self, worker, robot, frame):
        """The worker's session: its open one when the robot and frame are the same."""
        return Session.from_proto(self._call(self.ingest_stub.RegisterWorker,
                                             ingest_pb2.RegisterWorkerRequest(
                                                 worker_id=worker, robot_id=robot,
                                                 map_frame=frame), "RegisterWorker"))

    def session(self, session_id):
        return Session.from_proto(self._call(self.ingest_stub.GetSession,
                                             ingest_pb2.GetSessionRequest(session_id=session_id),
                                             "GetSession"))

    def upload_map(self, session, upload_id, points, acquired, frame=None, sensor_pose=None,
                   chunk_points=1_000_000, label=""):
        """Uploads `points` ((x, y, z) triples, or packed float32 bytes) as a map in chunks and
        returns its MapInfo. An upload of the same id interrupted before goes on from its last
        acknowledged chunk; the sequence numbers continue the session's. ``session`` is a
        Session or its id."""
        session = session if isinstance(session, Session) else self.session(session)
        xyz = _pack(points)
        per = 12 * chunk_points
        parts = [xyz[i:i + per] for i in range(0, len(xyz), per)] or [b""]
        total = 0
        for p in parts:
            total = zlib.crc32(p, total)
        start, map_id = 0, ""
        try:
            status = self.ingest_stub.GetUpload(ingest_pb2.GetUploadRequest(
                session_id=session.id, upload_id=upload_id), timeout=self.timeout)
            start, map_id = status.chunks_received, status.map_id
        except grpc.RpcError as e:
            if e.code() != grpc.StatusCode.NOT_FOUND:
                raise QstrrError.from_rpc_error(e, "GetUpload") from None
        if not map_id:
            seq = self.session(session.id).last_seq

            def chunks():
                for i in range(start, len(parts)):
                    c = ingest_pb2.MapChunk(session_id=session.id, seq=seq + 1 + i - start,
                                            upload_id=upload_id, index=i, xyz=parts[i],
                                            crc32=zlib.crc32(parts[i]))
                    if i == 0:
                        h = c.header
                        h.frame_id = frame or session.frame
                        _time.set_time(h, "acquisition_time", acquired)
                        h.point_count = len(xyz) // 12
                        h.chunk_count = len(parts)
                        h.crc32 = total
                        h.label = label
                        if sensor_pose is not None:
                            from qstrr.shapes import pose
                            pose(sensor_pose, out=h.sensor_pose)
                    yield c
            try:
                for ack in self.ingest_stub.UploadMap(chunks()):
                    map_id = ack.map_id or map_id
            except grpc.RpcError as e:
                raise QstrrError.from_rpc_error(e, "UploadMap") from None
        return self.map_info(map_id)

    def map_info(self, map_id):
        """A committed map's MapInfo (without its points)."""
        return MapInfo.from_proto(self._call(self.ingest_stub.DescribeMap,
                                             ingest_pb2.GetMapRequest(map_id=map_id),
                                             "DescribeMap"))

    def map_points(self, map_id):
        """The map's points as (x, y, z) triples."""
        try:
            data = b"".join(c.xyz for c in self.ingest_stub.GetMap(
                ingest_pb2.GetMapRequest(map_id=map_id)))
        except grpc.RpcError as e:
            raise QstrrError.from_rpc_error(e, "GetMap") from None
        return _unpack(data)

    def maps(self, session=None, as_of=None):
        """Generator of the committed maps (of a session), in commit order."""
        req = ingest_pb2.ListMapsRequest(session_id=session or "")
        if as_of is not None:
            _time.set_time(req.read, "as_of", as_of)
        for m in self._pages(self.ingest_stub.ListMaps, req, "ListMaps", "maps"):
            yield MapInfo.from_proto(m)

    def set_reference_map(self, map_id, area):
        return MapInfo.from_proto(self._call(self.ingest_stub.SetReferenceMap,
                                             ingest_pb2.SetReferenceMapRequest(
                                                 map_id=map_id, area_id=area),
                                             "SetReferenceMap"))

    def reference_map(self, area, as_of=None):
        req = ingest_pb2.GetReferenceMapRequest(area_id=area)
        if as_of is not None:
            _time.set_time(req.read, "as_of", as_of)
        return MapInfo.from_proto(self._call(self.ingest_stub.GetReferenceMap, req,
                                             "GetReferenceMap"))

    def report_opis(self, session, reports):
        """Reports objects of potential interest atomically: ``reports`` are dicts with
        ``label``, ``points`` ((x, y, z) triples or packed float32), ``observed`` and optionally
        ``confidence`` (default 1), ``sensor_pose``, ``scan_map``. Their sequence numbers follow
        the session's. Returns an OpiOutcome each."""
        session = session if isinstance(session, Session) else self.session(session)
        seq = self.session(session.id).last_seq
        req = ingest_pb2.ReportOpisRequest()
        for i, r in enumerate(reports):
            m = req.reports.add(session_id=session.id, seq=seq + 1 + i, label=r["label"],
                                confidence=r.get("confidence", 1.0), xyz=_pack(r["points"]),
                                scan_map_id=r.get("scan_map", ""))
            _time.set_time(m, "observed", r["observed"])
            if r.get("sensor_pose") is not None:
                from qstrr.shapes import pose
                pose(r["sensor_pose"], out=m.sensor_pose)
        out = self._call(self.ingest_stub.ReportOpis, req, "ReportOpis")
        return [OpiOutcome.from_proto(o) for o in out.outcomes]

    def detect_changes(self, scan_map, reference_map=None, area=None, radius=0.0,
                       cluster_radius=0.0, min_cluster_points=0, detect_missing=False,
                       coverage_radius=0.0):
        """Change detection of a committed scan against a map (or an area's reference map):
        Changes with the appeared (and, with detect_missing, disappeared) Candidates."""
        r = self._call(self.ingest_stub.DetectChanges, ingest_pb2.DetectChangesRequest(
            scan_map_id=scan_map, reference_map_id=reference_map or "", area_id=area or "",
            radius=radius, cluster_radius=cluster_radius, min_cluster_points=min_cluster_points,
            detect_missing=detect_missing, coverage_radius=coverage_radius), "DetectChanges")
        return Changes(r.reference_map_id, tuple(Candidate.from_proto(c) for c in r.appeared),
                       tuple(Candidate.from_proto(c) for c in r.disappeared), r.opi_points,
                       r.missing_points)


__all__ = ["Candidate", "Changes", "IngestMixin", "MapInfo", "OpiOutcome", "Session"]
