"""The events half of qstrr.Client (EventService): what the monitor derived as things moved, the
events of the ontology's event types (onEnter, onLeave, ...) and the relation of a pair at a
time."""

from dataclasses import dataclass
from typing import Any, Optional

import grpc

from qstrr import _time
from qstrr.errors import QstrrError
from qstrr.types import _proto_field
from qstrr.v1 import event_pb2


@dataclass(frozen=True)
class Event:
    """``type`` happened between subject and object at ``time`` (valid time); ``seq`` increases
    over the store; ``record_time`` is when the samples that caused it were recorded.
    ``supersedes`` is set (a seq) on a supersession record: a correction of past samples
    recomputed what followed them, and that event no longer holds. ``building`` is the building
    it happened in ("" the default one)."""
    seq: int
    type: str
    subject: str
    object: str
    time: Optional[_time.Time]
    record_time: Optional[_time.Time] = None
    supersedes: int = 0
    building: str = ""
    proto: Any = _proto_field()

    @classmethod
    def from_proto(cls, m):
        return cls(m.seq, m.type, m.subject_id, m.object_id, _time.field_time(m, "valid_time"),
                   _time.field_time(m, "record_time"), m.supersedes_seq, m.building_id, m)


@dataclass(frozen=True)
class RelationAt:
    """The relation of subject to object at a time, and since when (None: always, as far as the
    monitor followed them)."""
    relation: str
    since: Optional[_time.Time]


@dataclass(frozen=True)
class Coverage:
    """The CCTV evaluation: ``visible`` maps each range space to its (begin, end) spans in which
    the subject's interior overlaps it; ``blind`` the spans when it overlaps none (while it is in
    the area watched, when one was given); ``in_area`` the spans in which it is in that area."""
    visible: Any
    blind: Any
    proto: Any = _proto_field()
    in_area: Any = ()


def _polygons(ps):
    """Polygons as lists of rings, each a list of (x, y); the first ring the outer one."""
    def ring(r):
        return [(r.xy[i], r.xy[i + 1]) for i in range(0, len(r.xy) - 1, 2)]
    return [[ring(p.outer)] + [ring(h) for h in p.holes] for p in ps]


@dataclass(frozen=True)
class CameraFloor:
    """What one camera sees of the floor: polygons (lists of rings of (x, y), the outer ring
    first) and their area in m^2; ``center`` its optical centre (x, y, z)."""
    range_space: str
    center: Any
    seen: Any
    area: float


@dataclass(frozen=True)
class RoomFloor:
    """A room's floor within the region (m^2), what of it one camera or more see, two or more."""
    id: str
    label: str
    area: float
    seen_area: float
    redundant_area: float

    @property
    def seen_fraction(self):
        return self.seen_area / self.area if self.area > 0 else 0.0


@dataclass(frozen=True)
class FloorCoverage:
    """Which parts of a floor the cameras see at a height (``z`` in the building's frame): the
    floor, seen (by one camera or more), blind (by none) and redundant (by two or more) as
    polygons with their areas in m^2; ``cameras`` what each sees; ``rooms`` each room's share;
    ``parts`` the area seen by exactly each set of cameras ({(camera, ...): m^2}) and
    ``part_regions`` where it is ({(camera, ...): polygons}); ``obstacles`` the opaque
    entities' sections there ({id: polygons})."""
    z: float
    floor: Any
    floor_area: float
    seen: Any
    seen_area: float
    blind: Any
    blind_area: float
    redundant: Any
    redundant_area: float
    cameras: Any
    rooms: Any
    parts: Any
    obstacles: Any
    part_regions: Any = None
    proto: Any = _proto_field()

    @property
    def seen_fraction(self):
        return self.seen_area / self.floor_area if self.floor_area > 0 else 0.0

    @classmethod
    def from_proto(cls, r):
        return cls(r.z, _polygons(r.floor), r.floor_area, _polygons(r.seen), r.seen_area,
                   _polygons(r.blind), r.blind_area, _polygons(r.redundant), r.redundant_area,
                   [CameraFloor(c.range_space_id, (c.center.x, c.center.y, c.center.z),
                                _polygons(c.seen), c.seen_area) for c in r.cameras],
                   [RoomFloor(m.entity_id, m.label, m.area, m.seen_area, m.redundant_area)
                    for m in r.rooms],
                   {tuple(p.range_space_ids): p.area for p in r.parts},
                   {o.entity_id: _polygons(o.section) for o in r.obstacles},
                   {tuple(p.range_space_ids): _polygons(p.region) for p in r.parts}, r)


class EventsMixin:
    """The EventService methods of qstrr.Client (which sets ``event_stub``)."""

    def events(self, begin=None, end=None, type=None, entity=None,  # noqa: A002
               concept=None, as_of=None, page_size=None, include_superseded=False,
               building=None):
        """Generator of the events with valid time in [begin, end), of ``type``, whose subject
        or object is ``entity`` (or of ``concept`` or a subconcept), of ``building``, by valid
        time; with ``include_superseded`` also those corrections superseded, and the
        supersession records."""
        req = event_pb2.ListEventsRequest(event_type=type or "", entity_id=entity or "",
                                          concept_name=concept or "", page_size=page_size or 0,
                                          include_superseded=include_superseded,
                                          building_id=building or "")
        _time.set_time(req.window, "begin", begin)
        _time.set_time(req.window, "end", end)
        if as_of is not None:
            _time.set_time(req.read, "as_of", as_of)
        for m in self._pages(self.event_stub.ListEvents, req, "ListEvents", "events"):
            yield Event.from_proto(m)

    def watch_events(self, type=None, entity=None, after_seq=0, building=None):  # noqa: A002
        """Generator of the stored events after ``after_seq`` (0: all), then of new ones as they
        are stored, in sequence order, until closed (``close()`` on the generator cancels the
        call); with ``building``, only that building's. To resume after a disconnect, pass the ``seq`` of the last event received: nothing
        is lost or repeated. A watcher that falls too far behind gets QstrrError
        RESOURCE_EXHAUSTED, whose message names the sequence number to resume after."""
        req = event_pb2.WatchEventsRequest(event_type=type or "", entity_id=entity or "",
                                           after_seq=after_seq, building_id=building or "")
        call = self.event_stub.WatchEvents(req)
        try:
            for r in call:
                for m in r.events:
                    yield Event.from_proto(m)
        except grpc.RpcError as e:
            if e.code() != grpc.StatusCode.CANCELLED:
                raise QstrrError.from_rpc_error(e, "WatchEvents") from None
        finally:
            call.cancel()

    def coverage(self, subject, begin, end, range_spaces=(), as_of=None, area=None,
                 level=None, occlusion=False):
        """When ``subject`` is seen by the range spaces (default: every RangeSpace entity of its
        building) over [begin, end), and its blind spots: a Coverage of qstrr.Time pairs. With
        ``area`` (an entity: the garage, a storey), blind spots only while the subject is in it:
        a car outside the garage is not a blind spot. ``level`` ("detection", "observation",
        "recognition", "identification"): each camera's DORI zone at that level (its frustum
        cut where the pixel density falls below 25, 62, 125, 250 px/m), for frustums with their
        sensor's resolution. ``occlusion``: each camera sees only what its optical centre
        reaches past the opaque entities of its building (walls, pillars, doors), not through
        them."""
        req = event_pb2.GetCoverageRequest(subject_id=subject, range_space_ids=list(range_spaces),
                                           area_id=area or "", occlusion=occlusion)
        if level is not None:
            req.level = event_pb2.DoriLevel.Value("DORI_" + level.upper())
        _time.set_time(req.window, "begin", begin)
        _time.set_time(req.window, "end", end)
        if as_of is not None:
            _time.set_time(req.read, "as_of", as_of)
        r = self._call(self.event_stub.GetCoverage, req, "GetCoverage")

        def spans(intervals):
            return [(_time.field_time(i, "begin"), _time.field_time(i, "end")) for i in intervals]
        return Coverage({c.range_space_id: spans(c.visible) for c in r.range_spaces},
                        spans(r.blind), r, spans(r.in_area))

    def floor_coverage(self, region, height=None, level=None, range_spaces=(), valid_time=None,
                       as_of=None, occlusion=True):
        """Which parts of ``region``'s floor (a storey: the floors of its rooms; a room; any
        entity with a shape) the cameras see at ``height`` m above it (default 1.0, a person's
        torso), at a DORI ``level`` ("detection", "observation", "recognition",
        "identification"; default the whole frusta), past the opaque entities (walls, pillars,
        doors; ``occlusion=False`` for the whole frusta), at ``valid_time`` (default now): a
        FloorCoverage. ``range_spaces`` default to every RangeSpace frustum of the building."""
        req = event_pb2.GetFloorCoverageRequest(region_id=region,
                                                range_space_ids=list(range_spaces),
                                                ignore_occlusion=not occlusion)
        if height is not None:
            req.height = height
        if level is not None:
            req.level = event_pb2.DoriLevel.Value("DORI_" + level.upper())
        if valid_time is not None:
            _time.set_time(req, "valid_time", valid_time)
        if as_of is not None:
            _time.set_time(req.read, "as_of", as_of)
        return FloorCoverage.from_proto(
            self._call(self.event_stub.GetFloorCoverage, req, "GetFloorCoverage"))

    def relation_history(self, subject, object, begin=None, end=None,  # noqa: A002
                         as_of=None):
        """The relation of subject to object over [begin, end) as the monitor derived it: a list
        of (relation, begin, end) in time order, end None for the span that still holds."""
        req = event_pb2.GetRelationHistoryRequest(subject_id=subject, object_id=object)
        _time.set_time(req.window, "begin", begin)
        _time.set_time(req.window, "end", end)
        if as_of is not None:
            _time.set_time(req.read, "as_of", as_of)
        r = self._call(self.event_stub.GetRelationHistory, req, "GetRelationHistory")
        return [(s.relation, _time.field_time(s.valid, "begin"), _time.field_time(s.valid, "end"))
                for s in r.spans]

    def related_over_time(self, entity, relation, concept=None, begin=None, end=None,
                          allen="intersects", as_of=None):
        """The entities whose relation to ``entity`` was one of ``relation``'s (with its
        specialisations: P finds TPP and NTPP) over a span standing in ``allen`` to [begin, end)
        (intersects, during, overlaps, contains, before, after, ...): a list of
        (entity id, (base relations), begin, end) by begin, end None while it holds."""
        req = event_pb2.ListRelatedRequest(entity_id=entity, relation=relation,
                                           concept_name=concept or "", allen=allen or "")
        _time.set_time(req.window, "begin", begin)
        _time.set_time(req.window, "end", end)
        if as_of is not None:
            _time.set_time(req.read, "as_of", as_of)
        r = self._call(self.event_stub.ListRelated, req, "ListRelated")
        return [(s.entity_id, tuple(s.relations), _time.field_time(s.valid, "begin"),
                 _time.field_time(s.valid, "end")) for s in r.spans]

    def relation_at(self, subject, object, at=None, as_of=None):  # noqa: A002
        """The RCC-8 relation of subject to object at ``at`` (default now) as the monitor
        derived it."""
        req = event_pb2.GetRelationAtRequest(subject_id=subject, object_id=object)
        _time.set_time(req, "valid_time", at)
        if as_of is not None:
            _time.set_time(req.read, "as_of", as_of)
        r = self._call(self.event_stub.GetRelationAt, req, "GetRelationAt")
        return RelationAt(r.relation, _time.field_time(r, "since"))


__all__ = ["Coverage", "Event", "EventsMixin", "RelationAt"]
