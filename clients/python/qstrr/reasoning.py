"""The reasoning half of qstrr.Client (ReasoningService): requirements checked against each other
and the measured geometry, relations inferred, hierarchy-expanding queries; and the records it
returns. Every method takes the same context keywords:

- ``at``: the valid time asked about (datetime or int ns; None: now);
- ``as_of``: a record time (what the knowledge base believed then);
- ``tolerance``: metres within which measured relations judge contact (0: exact);
- ``entities``: ids that take part besides those the assertions name.
"""

from dataclasses import dataclass
from typing import Any, Optional, Tuple

from qstrr import _time
from qstrr.types import Relation, _enum_name, _proto_field
from qstrr.v1 import reasoning_pb2


@dataclass(frozen=True)
class TopologicalRelation:
    """What is known of the RCC-8 relation of subject to object: the base relations still
    possible (one when known exactly), the relation types that certainly hold (most specific
    first), and the basis: "MEASURED", "ASSERTED" or "INFERRED"."""
    subject: str
    object: str
    relations: Tuple[str, ...]
    holds: Tuple[str, ...]
    basis: str
    assertion_ids: Tuple[str, ...] = ()
    proto: Any = _proto_field()

    @classmethod
    def from_proto(cls, m):
        return cls(m.subject_id, m.object_id, tuple(m.relations), tuple(m.holds),
                   _enum_name(reasoning_pb2.Basis, m.basis), tuple(m.assertion_ids), m)

    @property
    def relation(self):
        """The base relation when exactly one is possible, else None."""
        return self.relations[0] if len(self.relations) == 1 else None


@dataclass(frozen=True)
class InferredRelation:
    """subject relation object, from the assertions in chain order, by ``rule``."""
    subject: str
    relation: str
    object: str
    assertion_ids: Tuple[str, ...]
    rule: str
    proto: Any = _proto_field()

    @classmethod
    def from_proto(cls, m):
        return cls(m.subject_id, m.relation, m.object_id, tuple(m.assertion_ids), m.rule, m)


@dataclass(frozen=True)
class Inference(TopologicalRelation):
    """What infer_relation returns: the TopologicalRelation, and in ``inferred`` the relations of
    the other types between the two (either way round) that follow from their axioms."""
    inferred: Tuple[InferredRelation, ...] = ()

    @classmethod
    def from_response(cls, m):
        t = m.relation
        return cls(t.subject_id, t.object_id, tuple(t.relations), tuple(t.holds),
                   _enum_name(reasoning_pb2.Basis, t.basis), tuple(t.assertion_ids), m,
                   tuple(map(InferredRelation.from_proto, m.inferred)))


@dataclass(frozen=True)
class Conflict:
    """An assertion that cannot hold with ``with_assertions`` and the ``measured`` relations
    (a minimal set of them unless ``minimal`` is false: the search was cut short)."""
    message: str
    assertion: Optional[Relation]
    with_assertions: Tuple[Relation, ...]
    measured: Tuple[TopologicalRelation, ...]
    minimal: bool = True
    proto: Any = _proto_field()

    @classmethod
    def from_proto(cls, m):
        return cls(m.message, Relation.from_proto(m.assertion) if m.HasField("assertion") else None,
                   tuple(map(Relation.from_proto, m.with_assertions)),
                   tuple(map(TopologicalRelation.from_proto, m.measured)), m.minimal, m)


@dataclass(frozen=True)
class AxiomViolation:
    message: str
    relation: str
    axiom: str
    assertion_ids: Tuple[str, ...]

    @classmethod
    def from_proto(cls, m):
        return cls(m.message, m.relation, m.axiom, tuple(m.assertion_ids))


@dataclass(frozen=True)
class ConsistencyReport:
    consistent: bool
    conflicts: Tuple[Conflict, ...]
    violations: Tuple[AxiomViolation, ...]
    entities: int = 0
    assertions: int = 0
    measured: int = 0
    proto: Any = _proto_field()

    def __bool__(self):
        return self.consistent

    @classmethod
    def from_proto(cls, m):
        return cls(m.consistent, tuple(map(Conflict.from_proto, m.conflicts)),
                   tuple(map(AxiomViolation.from_proto, m.violations)), m.entities, m.assertions,
                   m.measured, m)


@dataclass(frozen=True)
class Related:
    """The entities found by a query, with why each qualifies."""
    ids: Tuple[str, ...]
    topological: Tuple[TopologicalRelation, ...] = ()
    inferred: Tuple[InferredRelation, ...] = ()
    proto: Any = _proto_field()

    def __iter__(self):
        return iter(self.ids)

    def __len__(self):
        return len(self.ids)

    @classmethod
    def from_proto(cls, m):
        return cls(tuple(m.entity_ids), tuple(map(TopologicalRelation.from_proto, m.topological)),
                   tuple(map(InferredRelation.from_proto, m.inferred)), m)


def _context(message, at, as_of, tolerance, entities):
    c = message.context
    _time.set_time(c, "valid_time", at)
    if as_of is not None:
        _time.set_time(c.read, "as_of", as_of)
    c.tolerance = float(tolerance or 0.0)
    c.entity_ids.extend(entities or ())
    return message


class ReasoningMixin:
    """The ReasoningService methods of qstrr.Client (which sets ``reasoning_stub``)."""

    def check_consistency(self, at=None, as_of=None, tolerance=0.0, entities=(), building=None):
        """The asserted requirements valid at ``at`` checked against each other and against the
        relations measured from geometry: a ConsistencyReport (true when consistent) whose
        conflicts say which assertion breaks which measured relation; with ``building``, only
        that building's requirements."""
        req = _context(reasoning_pb2.CheckConsistencyRequest(building_id=building or ""), at,
                       as_of, tolerance, entities)
        r = self._call(self.reasoning_stub.CheckConsistency, req, "CheckConsistency")
        return ConsistencyReport.from_proto(r)

    def infer_relation(self, subject, object, at=None, as_of=None,  # noqa: A002
                       tolerance=0.0, entities=()):
        """The RCC-8 relation of subject to object as refined by everything known: an Inference
        (a TopologicalRelation, measured when both are placed shapes, with the other relations
        between the two in ``inferred``). FAILED_PRECONDITION when the requirements are
        inconsistent."""
        req = _context(reasoning_pb2.InferRelationRequest(subject_id=subject, object_id=object),
                       at, as_of, tolerance, entities)
        r = self._call(self.reasoning_stub.InferRelation, req, "InferRelation")
        return Inference.from_response(r)

    def inferred(self, entity, at=None, as_of=None, tolerance=0.0, entities=()):
        """What is known or inferred of ``entity``: (topological relations that are not
        universal, InferredRelations of the other relation types)."""
        req = _context(reasoning_pb2.ListInferredRequest(entity_id=entity), at, as_of, tolerance,
                       entities)
        r = self._call(self.reasoning_stub.ListInferred, req, "ListInferred")
        return (tuple(map(TopologicalRelation.from_proto, r.topological)),
                tuple(map(InferredRelation.from_proto, r.inferred)))

    def related(self, entity, relation, concept=None, entity_is_subject=False, at=None,
                as_of=None, tolerance=0.0, entities=()):
        """The entities x of ``concept`` (with its subconcepts) with ``relation(x, entity)``
        (``relation(entity, x)`` when entity_is_subject), the relation expanded by its hierarchy
        and axioms: ``related("room-2", "P", concept="Furniture")`` finds a chair NTPP of it."""
        req = _context(reasoning_pb2.QueryRelatedRequest(
            entity_id=entity, relation=relation, concept_name=concept or "",
            entity_is_subject=entity_is_subject), at, as_of, tolerance, entities)
        r = self._call(self.reasoning_stub.QueryRelated, req, "QueryRelated")
        return Related.from_proto(r)

    def reachable_rooms(self, room, at=None, as_of=None):
        """The room graph: the spaces that can be reached from ``room`` through doors and
        openings, nearest first, as a list of (space id, (door and opening ids of one shortest
        way there)). Two spaces are joined by a Door, or an Opening without a door, that both
        are ``bounded_by`` (as ``qstrr import ifc`` asserts them from IFC's space boundaries)."""
        req = _context(reasoning_pb2.ReachableRoomsRequest(room_id=room), at, as_of, 0.0, ())
        r = self._call(self.reasoning_stub.ReachableRooms, req, "ReachableRooms")
        return [(x.room_id, tuple(x.door_ids)) for x in r.rooms]


__all__ = ["AxiomViolation", "Conflict", "ConsistencyReport", "Inference", "InferredRelation",
           "ReasoningMixin", "Related", "TopologicalRelation"]
