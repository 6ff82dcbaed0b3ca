"""The plain Python values the wrapper returns, and their conversion from and to the API's
messages.

Records are frozen dataclasses with the fields a script reads; times are :class:`qstrr.Time`,
vectors are tuples, enum values are their names ("RANGE_SPACE", "TOPOLOGICAL"). Shapes stay
``qstrr.v1.Shape`` messages (see qstrr.shapes). Every record returned by the server keeps the
message it came from in ``.proto`` for anything not surfaced here.
"""

import dataclasses
from dataclasses import dataclass, field
from typing import Any, Optional, Tuple

from qstrr import _time
from qstrr.v1 import entity_pb2, ontology_pb2, pose_pb2


def _proto_field():
    return field(default=None, compare=False, repr=False)


def _enum_value(enum, value, what):
    """The number of an enum value given as a number, its name, or its name in lower case
    (as in the ontology file: "range_space")."""
    if value is None:
        return 0
    if isinstance(value, int):
        return value
    try:
        return enum.Value(str(value).upper())
    except ValueError:
        names = ", ".join(n for n in enum.keys() if not n.endswith("_UNSPECIFIED"))
        raise ValueError(f"{what}: unknown value {value!r} (one of {names})") from None


def _enum_name(enum, number):
    try:
        return enum.Name(number)
    except ValueError:
        return number


def _vec(v):
    return (v.x, v.y, v.z)


def _quat(q):
    return (q.w, q.x, q.y, q.z)


# --- The ontology -------------------------------------------------------------------------------

@dataclass(frozen=True)
class Concept:
    name: str
    parents: Tuple[str, ...] = ()
    qualitative_type: Optional[str] = None
    doc: str = ""
    proto: Any = _proto_field()
    # Whether its entities block lines of sight (cameras do not see through them).
    opaque: Optional[bool] = None

    @classmethod
    def from_proto(cls, m):
        return cls(m.name, tuple(m.parents),
                   _enum_name(ontology_pb2.QualitativeType, m.qualitative_type), m.doc, m,
                   m.opaque if m.HasField("opaque") else None)


@dataclass(frozen=True)
class RelationType:
    name: str
    parents: Tuple[str, ...] = ()
    family: Optional[str] = None
    transitive: bool = False
    symmetric: bool = False
    reflexive: bool = False
    irreflexive: bool = False
    asymmetric: bool = False
    inverse_of: str = ""
    doc: str = ""
    proto: Any = _proto_field()

    @classmethod
    def from_proto(cls, m):
        return cls(m.name, tuple(m.parents), _enum_name(ontology_pb2.RelationFamily, m.family),
                   m.transitive, m.symmetric, m.reflexive, m.irreflexive, m.asymmetric,
                   m.inverse_of, m.doc, m)


@dataclass(frozen=True)
class EventType:
    name: str
    sequence: Tuple[str, ...] = ()
    subject_concept: str = ""
    object_concept: str = ""
    doc: str = ""
    proto: Any = _proto_field()

    @classmethod
    def from_proto(cls, m):
        return cls(m.name, tuple(m.sequence), m.subject_concept, m.object_concept, m.doc, m)


@dataclass(frozen=True)
class Ontology:
    """The whole ontology at one version."""
    version: int
    concepts: Tuple[Concept, ...]
    relation_types: Tuple[RelationType, ...]
    event_types: Tuple[EventType, ...]
    proto: Any = _proto_field()

    @classmethod
    def from_proto(cls, m):
        return cls(m.version, tuple(map(Concept.from_proto, m.concepts)),
                   tuple(map(RelationType.from_proto, m.relation_types)),
                   tuple(map(EventType.from_proto, m.event_types)), m)

    def concept(self, name):
        """The concept of that name, or None."""
        return next((c for c in self.concepts if c.name == name), None)

    def relation_type(self, name):
        """The relation type of that name, or None."""
        return next((r for r in self.relation_types if r.name == name), None)

    def event_type(self, name):
        """The event type of that name, or None."""
        return next((e for e in self.event_types if e.name == name), None)


@dataclass(frozen=True)
class OntologyChange:
    """What an extension of the ontology created: its version and record time."""
    version: int
    record_time: _time.Time
    proto: Any = _proto_field()


@dataclass(frozen=True)
class ExportedOntology:
    """The ontology in the readable file format (docs/ontology-format.md)."""
    text: str
    version: int
    proto: Any = _proto_field()

    def __str__(self):
        return self.text


# --- Entities -----------------------------------------------------------------------------------

@dataclass(frozen=True)
class Attributes:
    """Physical attributes: kilograms, metres (local frame), kg m^2 (row-major 3x3 about the
    center of mass). None (or empty) where unknown. ``opaque``: whether it blocks the cameras'
    view, overriding its concept's (a glass wall: False); None as its concept says."""
    mass: Optional[float] = None
    center_of_mass: Optional[Tuple[float, float, float]] = None
    inertia: Tuple[float, ...] = ()
    material: Optional[str] = None
    friction: Optional[float] = None
    restitution: Optional[float] = None
    opaque: Optional[bool] = None

    def is_empty(self):
        return self == Attributes()

    def to_proto(self, out=None):
        m = out if out is not None else entity_pb2.PhysicalAttributes()
        if self.mass is not None:
            m.mass = float(self.mass)
        if self.center_of_mass is not None:
            x, y, z = (float(v) for v in self.center_of_mass)
            m.center_of_mass.x, m.center_of_mass.y, m.center_of_mass.z = x, y, z
        m.inertia.extend(float(v) for v in _flatten(self.inertia))
        if self.material is not None:
            m.material = self.material
        if self.friction is not None:
            m.friction = float(self.friction)
        if self.restitution is not None:
            m.restitution = float(self.restitution)
        if self.opaque is not None:
            m.opaque = bool(self.opaque)
        return m

    @classmethod
    def from_proto(cls, m):
        return cls(
            mass=m.mass if m.HasField("mass") else None,
            center_of_mass=_vec(m.center_of_mass) if m.HasField("center_of_mass") else None,
            inertia=tuple(m.inertia),
            material=m.material or None,
            friction=m.friction if m.HasField("friction") else None,
            restitution=m.restitution if m.HasField("restitution") else None,
            opaque=m.opaque if m.HasField("opaque") else None,
        )

    @classmethod
    def of(cls, value):
        """Attributes from Attributes, a dict of its fields, or a PhysicalAttributes message."""
        if value is None or isinstance(value, Attributes):
            return value
        if isinstance(value, entity_pb2.PhysicalAttributes):
            return cls.from_proto(value)
        return cls(**dict(value))


def _flatten(values):
    values = values.tolist() if hasattr(values, "tolist") else values
    for v in values:
        if isinstance(v, (list, tuple)):
            yield from v
        else:
            yield v


@dataclass(frozen=True)
class Entity:
    """One version of an entity (the latest, or the one asked for by valid or record time)."""
    id: str
    concept: str
    label: str = ""
    shape: Any = None  # a qstrr.v1.Shape message, or None
    attributes: Attributes = Attributes()
    qualitative_type: Optional[str] = None
    valid_from: Optional[_time.Time] = None
    record_time: Optional[_time.Time] = None
    version: int = 0
    deleted: bool = False  # a tombstone (only in entity_history)
    building: str = ""  # the Building it belongs to; "" the default building (or a Building)
    placement: Any = None  # a Building's on the site: a qstrr.v1.Pose message, or None
    proto: Any = _proto_field()

    @classmethod
    def from_proto(cls, m, deleted=False):
        return cls(
            id=m.id, concept=m.concept_name, label=m.label, building=m.building_id,
            placement=m.placement if m.HasField("placement") else None,
            shape=m.shape if m.HasField("shape") else None,
            attributes=Attributes.from_proto(m.attributes),
            qualitative_type=_enum_name(ontology_pb2.QualitativeType, m.qualitative_type),
            valid_from=_time.field_time(m, "valid_from"),
            record_time=_time.field_time(m.record, "record_time"),
            version=m.record.version, deleted=deleted, proto=m)

    @property
    def kind(self):
        """The shape's kind ('box', 'frustum', ...), or None without a shape."""
        return self.shape.WhichOneof("kind") if self.shape is not None else None


@dataclass(frozen=True)
class Record:
    """The record metadata of a write: when the knowledge base learned it, and the version."""
    record_time: _time.Time
    version: int
    proto: Any = _proto_field()

    @classmethod
    def from_proto(cls, m):
        return cls(_time.field_time(m, "record_time"), m.version, m)


# --- Poses --------------------------------------------------------------------------------------

@dataclass(frozen=True)
class PoseSample:
    """A pose of an entity at a valid time, in a named frame (REP 103, metres, unit quaternion
    w, x, y, z). Build them to append; the server returns them with record_time set."""
    entity: str
    time: Any  # int ns or datetime on input; qstrr.Time on output
    position: Tuple[float, float, float] = (0.0, 0.0, 0.0)
    orientation: Tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    frame: str = "map"
    record_time: Optional[_time.Time] = None
    interpolated: bool = False  # set by pose_at
    proto: Any = _proto_field()

    def to_proto(self, out=None):
        m = out if out is not None else pose_pb2.PoseSample()
        m.entity_id = self.entity
        _time.set_time(m, "valid_time", self.time)
        m.frame_id = self.frame
        x, y, z = (float(v) for v in self.position)
        m.pose.position.x, m.pose.position.y, m.pose.position.z = x, y, z
        w, qx, qy, qz = (float(v) for v in self.orientation)
        o = m.pose.orientation
        o.w, o.x, o.y, o.z = w, qx, qy, qz
        return m

    @classmethod
    def from_proto(cls, m, interpolated=False):
        orientation = _quat(m.pose.orientation) if m.pose.HasField("orientation") else (
            1.0, 0.0, 0.0, 0.0)
        return cls(m.entity_id, _time.field_time(m, "valid_time"), _vec(m.pose.position),
                   orientation, m.frame_id, _time.field_time(m, "record_time"), interpolated, m)


def sample_proto(sample):
    """A PoseSample message from a PoseSample, a PoseSample message, or a dict of PoseSample
    fields."""
    if isinstance(sample, pose_pb2.PoseSample):
        return sample
    if isinstance(sample, dict):
        sample = PoseSample(**sample)
    return sample.to_proto()


@dataclass(frozen=True)
class Batch:
    """A batch of samples for stream_poses, when it needs its own id or correction flag."""
    samples: Any
    correction: Optional[bool] = None
    batch_id: Optional[int] = None


@dataclass(frozen=True)
class Ack:
    """The acknowledgement of a batch: it committed, its samples are durable."""
    batch_id: int
    accepted: int
    record_time: Optional[_time.Time]
    proto: Any = _proto_field()

    @classmethod
    def from_proto(cls, m):
        return cls(m.batch_id, m.accepted, _time.field_time(m, "record_time"), m)


# --- Relations ----------------------------------------------------------------------------------

@dataclass(frozen=True)
class Relation:
    """An asserted relation: subject relation object over the valid interval [begin, end)."""
    id: str
    subject: str
    relation: str
    object: str
    begin: Optional[_time.Time]
    end: Optional[_time.Time] = None  # None: still holds
    source: str = ""
    record_time: Optional[_time.Time] = None
    version: int = 0
    retracted_at: Optional[_time.Time] = None
    proto: Any = _proto_field()

    @classmethod
    def from_proto(cls, m):
        return cls(m.id, m.subject_id, m.relation, m.object_id,
                   _time.field_time(m.valid, "begin"), _time.field_time(m.valid, "end"),
                   m.source, _time.field_time(m.record, "record_time"), m.record.version,
                   _time.field_time(m, "retracted_at"), m)

    @property
    def retracted(self):
        return self.retracted_at is not None


def replace(record, **changes):
    """dataclasses.replace for the records here (drops the stale .proto)."""
    return dataclasses.replace(record, proto=None, **changes)


__all__ = [
    "Ack", "Attributes", "Batch", "Concept", "Entity", "EventType", "ExportedOntology",
    "Ontology", "OntologyChange", "PoseSample", "Record", "Relation", "RelationType",
]

