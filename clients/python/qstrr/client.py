"""qstrr.Client: one method per RPC of the qstrr.v1 services, in the terms of a design tool's
script.

    with qstrr.Client("127.0.0.1:50051") as kb:
        kb.create_entity("Room", id="lab", shape=qstrr.box((0, 0, 0), (8, 6, 3)))
        for e in kb.list_entities(concept="Furniture"):
            print(e.id, e.concept)

Conventions of every method:
- Times are taken as datetime (naive means UTC) or int nanoseconds, returned as qstrr.Time.
- ``as_of`` (a record time) makes a read answer what the knowledge base believed then.
- A refusal raises qstrr.QstrrError with the gRPC status code and the server's message.
- Listing methods that page (list_entities, poses, relations) are generators that fetch the
  next page when the previous one is used up; the others return lists or single records.
"""

import itertools
import threading

import grpc
from google.protobuf import field_mask_pb2

from qstrr import _time, types
from qstrr._std import health_pb2, health_pb2_grpc
from qstrr.errors import QstrrError
from qstrr.events import EventsMixin
from qstrr.ingest import IngestMixin
from qstrr.motion import MotionMixin, set_attachment
from qstrr.reasoning import ReasoningMixin
from qstrr.shapes import pose as _pose
from qstrr.v1 import (entity_pb2, entity_pb2_grpc, event_pb2_grpc, ingest_pb2_grpc,
                      ontology_pb2, ontology_pb2_grpc, pose_pb2, pose_pb2_grpc,
                      reasoning_pb2_grpc, relation_pb2, relation_pb2_grpc)

DEFAULT_ADDRESS = "127.0.0.1:50051"

_UNSET = object()

# Large shapes and maps come back in one message; the server bounds what it sends.
_CHANNEL_OPTIONS = [
    ("grpc.max_receive_message_length", 256 * 1024 * 1024),
    ("grpc.max_send_message_length", 256 * 1024 * 1024),
]


def _parents(value):
    if value is None:
        return ()
    if isinstance(value, str):
        return (value,)
    return tuple(value)


def _entity_proto(concept, id=None, label=None, shape=None, mass=None,  # noqa: A002
                  center_of_mass=None, inertia=None, material=None, friction=None,
                  restitution=None, attributes=None, building=None, placement=None):
    """A qstrr.v1.Entity from create_entity's keywords."""
    loose = dict(mass=mass, center_of_mass=center_of_mass, inertia=inertia,
                 material=material, friction=friction, restitution=restitution)
    loose = {k: v for k, v in loose.items() if v is not None}
    if attributes is not None and loose:
        raise TypeError("give physical attributes as keywords or as attributes=, not both")
    attrs = types.Attributes.of(attributes) if attributes is not None else (
        types.Attributes(**loose) if loose else None)
    e = entity_pb2.Entity(id=id or "", concept_name=concept, label=label or "",
                          building_id=building or "")
    if attrs is not None:
        attrs.to_proto(e.attributes)
    if shape is not None:
        e.shape.CopyFrom(shape)
    if placement is not None:
        _placement(placement, e.placement)
    return e


def _placement(placement, out):
    """A Building's placement: a qstrr.pose, or (position, orientation)."""
    if isinstance(placement, tuple) and len(placement) == 2 and len(placement[0]) == 3:
        _pose(placement[0], placement[1], out=out)
    else:
        _pose(placement, out=out)


def _read(request, as_of):
    _time.set_time(request.read, "as_of", as_of)
    return request


class Client(ReasoningMixin, EventsMixin, MotionMixin, IngestMixin):
    """A connection to a qstrrd. Cheap to create; use it as a context manager or call close().

    ``timeout`` is the deadline in seconds of each unary call (None: no deadline); streams have
    none. ``channel`` uses an existing grpc.Channel instead of opening one to ``address``.

    The raw stubs are there for what the wrapper does not cover: ``ontology_stub``,
    ``entity_stub``, ``pose_stub``, ``relation_stub``, ``reasoning_stub``, ``event_stub``,
    ``ingest_stub``, ``health_stub``.
    """

    def __init__(self, address=DEFAULT_ADDRESS, timeout=30.0, channel=None, options=()):
        self.address = address
        self.timeout = timeout
        self._own_channel = channel is None
        self.channel = channel or grpc.insecure_channel(
            address, options=_CHANNEL_OPTIONS + list(options))
        self.ontology_stub = ontology_pb2_grpc.OntologyServiceStub(self.channel)
        self.entity_stub = entity_pb2_grpc.EntityServiceStub(self.channel)
        self.pose_stub = pose_pb2_grpc.PoseServiceStub(self.channel)
        self.relation_stub = relation_pb2_grpc.RelationServiceStub(self.channel)
        self.reasoning_stub = reasoning_pb2_grpc.ReasoningServiceStub(self.channel)
        self.event_stub = event_pb2_grpc.EventServiceStub(self.channel)
        self.ingest_stub = ingest_pb2_grpc.IngestServiceStub(self.channel)
        self.health_stub = health_pb2_grpc.HealthStub(self.channel)

    def close(self):
        if self._own_channel:
            self.channel.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __repr__(self):
        return f"qstrr.Client({self.address!r})"

    def _call(self, method, request, name):
        try:
            return method(request, timeout=self.timeout)
        except grpc.RpcError as e:
            raise QstrrError.from_rpc_error(e, name) from None

    # --- Health ---------------------------------------------------------------------------------

    def health(self, service=""):
        """The serving status of the server ("" for the whole server) or of one service, e.g.
        "qstrr.v1.EntityService": "SERVING", "NOT_SERVING", ..."""
        r = self._call(self.health_stub.Check, health_pb2.HealthCheckRequest(service=service),
                       "Health.Check")
        return health_pb2.HealthCheckResponse.ServingStatus.Name(r.status)

    # --- Ontology -------------------------------------------------------------------------------

    def ontology(self, as_of=None):
        """The whole ontology (concepts, relation types, event types) and its version."""
        r = self._call(self.ontology_stub.GetOntology,
                       _read(ontology_pb2.GetOntologyRequest(), as_of), "GetOntology")
        return types.Ontology.from_proto(r)

    def export_ontology(self, as_of=None):
        """The ontology in its readable file format: ``.text`` and ``.version``."""
        r = self._call(self.ontology_stub.ExportOntology,
                       _read(ontology_pb2.ExportOntologyRequest(), as_of), "ExportOntology")
        return types.ExportedOntology(r.text, r.version, r)

    def concept(self, name, as_of=None):
        """One concept, its qualitative type resolved. NOT_FOUND for an unknown name."""
        r = self._call(self.ontology_stub.GetConcept,
                       _read(ontology_pb2.GetConceptRequest(name=name), as_of), "GetConcept")
        return types.Concept.from_proto(r)

    def concepts(self, under=None, strict=False, as_of=None):
        """All concepts, or ``under`` and its subconcepts (without it when ``strict``)."""
        req = _read(ontology_pb2.ListConceptsRequest(under=under or "", strict=strict), as_of)
        r = self._call(self.ontology_stub.ListConcepts, req, "ListConcepts")
        return [types.Concept.from_proto(c) for c in r.concepts]

    def is_a(self, concept, ancestor, as_of=None):
        """Whether ``concept`` is ``ancestor`` or one of its subconcepts."""
        req = _read(ontology_pb2.IsARequest(concept_name=concept, ancestor=ancestor), as_of)
        return self._call(self.ontology_stub.IsA, req, "IsA").is_a

    def relation_type(self, name, as_of=None):
        """One relation type with its axioms; NOT_FOUND for an unknown name."""
        req = _read(ontology_pb2.GetRelationTypeRequest(name=name), as_of)
        return types.RelationType.from_proto(
            self._call(self.ontology_stub.GetRelationType, req, "GetRelationType"))

    def relation_types(self, under=None, strict=False, as_of=None):
        """All relation types, or ``under`` and its specialisations (P gives PP, TPP, ...)."""
        req = _read(ontology_pb2.ListRelationTypesRequest(under=under or "", strict=strict),
                    as_of)
        r = self._call(self.ontology_stub.ListRelationTypes, req, "ListRelationTypes")
        return [types.RelationType.from_proto(t) for t in r.relation_types]

    def event_types(self, as_of=None):
        """All spatio-temporal event types (onEnter, onLeave, ...)."""
        r = self._call(self.ontology_stub.ListEventTypes,
                       _read(ontology_pb2.ListEventTypesRequest(), as_of), "ListEventTypes")
        return [types.EventType.from_proto(e) for e in r.event_types]

    def _extend(self, request):
        r = self._call(self.ontology_stub.ExtendOntology, request, "ExtendOntology")
        return types.OntologyChange(r.version, _time.field_time(r, "record_time"), r)

    def add_concept(self, name, parents=(), qualitative_type=None, doc="", opaque=None):
        """Adds a concept under ``parents`` (a name or names); ``qualitative_type`` ("RANGE_SPACE",
        ...) and ``opaque`` (whether its entities block lines of sight) are inherited when None.
        Returns the new ontology version and its record time."""
        c = ontology_pb2.Concept(
            name=name, parents=_parents(parents), doc=doc,
            qualitative_type=types._enum_value(ontology_pb2.QualitativeType, qualitative_type,
                                               "qualitative_type"))
        if opaque is not None:
            c.opaque = bool(opaque)
        return self._extend(ontology_pb2.ExtendOntologyRequest(concept_def=c))

    def add_relation_type(self, name, parents=(), family=None, transitive=False, symmetric=False,
                          reflexive=False, irreflexive=False, asymmetric=False, inverse_of="",
                          doc=""):
        """Adds a relation type under ``parents`` with its axioms; ``family`` ("SEMANTIC", ...)
        is inherited when None. Returns the new ontology version and its record time."""
        t = ontology_pb2.RelationType(
            name=name, parents=_parents(parents),
            family=types._enum_value(ontology_pb2.RelationFamily, family, "family"),
            transitive=transitive, symmetric=symmetric, reflexive=reflexive,
            irreflexive=irreflexive, asymmetric=asymmetric, inverse_of=inverse_of or "", doc=doc)
        return self._extend(ontology_pb2.ExtendOntologyRequest(relation_type=t))

    def add_event_type(self, name, sequence, subject_concept="", object_concept="", doc=""):
        """Adds an event type: a sequence of RCC-8 base relations (["DC", "EC", "PO"]), optionally
        restricted to a subject and an object concept. Returns the new version."""
        e = ontology_pb2.EventType(name=name, sequence=list(sequence),
                                   subject_concept=subject_concept or "",
                                   object_concept=object_concept or "", doc=doc)
        return self._extend(ontology_pb2.ExtendOntologyRequest(event_type=e))

    # --- Entities -------------------------------------------------------------------------------

    def create_entity(self, concept, id=None, label=None, shape=None, mass=None,  # noqa: A002
                      center_of_mass=None, inertia=None, material=None, friction=None,
                      restitution=None, attributes=None, valid_time=None, building=None,
                      placement=None):
        """Creates an entity of ``concept``; the server generates the id when None.

        ``building`` is the id of the Building it belongs to (None: the default building; a
        Building itself names none). ``placement`` (a qstrr.pose or (position, orientation)),
        for a Building only: where its frame lies on the site.

        Physical attributes come as keywords or as ``attributes`` (an Attributes, a dict, or a
        PhysicalAttributes message), not both. ``valid_time`` is when it began to exist (default:
        the record time). Returns the stored Entity. ALREADY_EXISTS for a used id.
        """
        e = _entity_proto(concept, id=id, label=label, shape=shape, mass=mass,
                          center_of_mass=center_of_mass, inertia=inertia, material=material,
                          friction=friction, restitution=restitution, attributes=attributes,
                          building=building, placement=placement)
        req = entity_pb2.CreateEntityRequest(entity=e)
        _time.set_time(req, "valid_time", valid_time)
        return types.Entity.from_proto(self._call(self.entity_stub.CreateEntity, req,
                                                  "CreateEntity"))

    def create_entities(self, entities, valid_time=None):
        """Creates many entities in one call and one transaction: all of them, or none.

        Each item is a dict of create_entity's keywords (``{"concept": "Room", "id": "r1",
        "shape": qstrr.box(...)}``) or a qstrr.v1.Entity message. ``valid_time`` is when they all
        began to exist (default: the record time). At most 10,000 a call (RESOURCE_EXHAUSTED
        above). Returns the created Entities in the order given, without their shapes (``shape``
        is None; get_entity reads one back). A refusal names the entity as ``entities[i]``.
        """
        req = entity_pb2.CreateEntitiesRequest()
        for i, item in enumerate(entities):
            if isinstance(item, entity_pb2.Entity):
                req.entities.append(item)
            elif isinstance(item, dict):
                try:
                    req.entities.append(_entity_proto(**item))
                except TypeError as e:
                    raise TypeError(f"create_entities: entities[{i}]: {e}") from None
            else:
                raise TypeError(f"create_entities: entities[{i}] is a {type(item).__name__}, "
                                "not a dict or a qstrr.v1.Entity")
        _time.set_time(req, "valid_time", valid_time)
        resp = self._call(self.entity_stub.CreateEntities, req, "CreateEntities")
        return [types.Entity.from_proto(e) for e in resp.entities]

    def apply_changes(self, create=(), update=(), delete=(), retract=(), relations=(),
                      valid_time=None):
        """A revision of a design in one call and one transaction: all of it, or nothing.

        ``create``: entities as create_entities takes them. ``update``: dicts of
        create_entity's keywords with the ``id`` (concept, label, shape and attributes all
        replaced; the building is the entity's: update_entity(building=...) moves one), or Entity messages; a dict
        may hold ``expected_version``, the version it was computed from (ABORTED when the entity
        changed since). ``delete``: ids, or (id, expected_version) pairs. ``retract``: relation
        assertion ids. ``relations``: dicts of assert_relation's keywords; one with ``offset``
        or ``axis`` (as attach takes them), or ``attach=True``, attaches an entity ``create``
        makes (a door hinged to its wall). Applied in the order
        retract, create, update, delete, relations; a relation that stops holding is ended by
        retracting it and asserting it again with its end. ``valid_time`` is when the entity
        changes hold from (default: the record time). Returns (entities, relations): the new
        versions in the order create, update, delete (a deletion's with ``.deleted``), and the
        asserted Relations. A refusal names the change: ``entities[i]`` (counted in that
        order), ``retractions[i]``, ``relations[i]``."""
        req = entity_pb2.ApplyChangesRequest()
        for what, items in (("create", create), ("update", update)):
            for i, item in enumerate(items):
                change = req.entities.add()
                target = getattr(change, what)
                if isinstance(item, entity_pb2.Entity):
                    target.CopyFrom(item)
                elif isinstance(item, dict):
                    item = dict(item)
                    expected = item.pop("expected_version", 0)
                    if what == "create" and expected:
                        raise TypeError(f"apply_changes: create[{i}]: a new entity has no "
                                        "expected_version")
                    if what == "update" and not item.get("id"):
                        raise TypeError(f"apply_changes: update[{i}] has no id")
                    try:
                        target.CopyFrom(_entity_proto(**item))
                    except TypeError as e:
                        raise TypeError(f"apply_changes: {what}[{i}]: {e}") from None
                    change.expected_version = int(expected)
                else:
                    raise TypeError(f"apply_changes: {what}[{i}] is a {type(item).__name__}, "
                                    "not a dict or a qstrr.v1.Entity")
        for item in delete:
            change = req.entities.add()
            if isinstance(item, str):
                change.delete_id = item
            else:
                change.delete_id, change.expected_version = item[0], int(item[1])
        req.retractions.extend(retract)
        for i, item in enumerate(relations):
            item = dict(item)
            try:
                a = req.relations.add(subject_id=item.pop("subject"), relation=item.pop("relation"),
                                      object_id=item.pop("object"), id=item.pop("id", None) or "",
                                      source=item.pop("source", None) or "")
            except KeyError as e:
                raise TypeError(f"apply_changes: relations[{i}] has no {e}") from None
            _time.set_time(a.valid, "begin", item.pop("begin", None))
            _time.set_time(a.valid, "end", item.pop("end", None))
            if item.pop("attach", False) or "offset" in item or "axis" in item:
                set_attachment(a, item.pop("offset", None), item.pop("axis", None))
            if item:
                raise TypeError(f"apply_changes: relations[{i}]: unknown keys {sorted(item)}")
        _time.set_time(req, "valid_time", valid_time)
        resp = self._call(self.entity_stub.ApplyChanges, req, "ApplyChanges")
        return ([types.Entity.from_proto(v.entity, deleted=v.deleted) for v in resp.entities],
                [types.Relation.from_proto(a) for a in resp.relations])

    def update_entity(self, id, concept=_UNSET, label=_UNSET, shape=_UNSET,  # noqa: A002
                      attributes=_UNSET, valid_time=None, placement=_UNSET, building=_UNSET):
        """Appends a new version of an entity with the given parts replaced; the others are kept.

        ``shape=None`` removes the shape; ``attributes`` replaces all physical attributes at once
        (an Attributes, a dict or a message; None clears them). ``building`` moves the entity to
        that Building ("" or None: the default building) from ``valid_time`` on: its poses from
        then on are in that building's frame, its relations with the one it leaves end then
        (onLeave), those with the one it enters begin (onEnter); FAILED_PRECONDITION for an
        attached entity, or while an asserted relation with another building's entity holds
        after then. ``valid_time`` is when the new version began to hold (default: the record
        time). NOT_FOUND for an unknown or deleted id.
        """
        e = entity_pb2.Entity(id=id)
        paths = []
        if concept is not _UNSET:
            e.concept_name = concept or ""
            paths.append("concept_name")
        if label is not _UNSET:
            e.label = label or ""
            paths.append("label")
        if attributes is not _UNSET:
            if attributes is not None:
                types.Attributes.of(attributes).to_proto(e.attributes)
            paths.append("attributes")
        if shape is not _UNSET:
            if shape is not None:
                e.shape.CopyFrom(shape)
            paths.append("shape")
        if placement is not _UNSET:
            if placement is not None:
                _placement(placement, e.placement)
            paths.append("placement")
        if building is not _UNSET:
            e.building_id = building or ""
            paths.append("building_id")
        if not paths:
            raise TypeError("update_entity: give at least one of concept, label, shape, "
                            "attributes, placement, building")
        req = entity_pb2.UpdateEntityRequest(entity=e,
                                             update_mask=field_mask_pb2.FieldMask(paths=paths))
        _time.set_time(req, "valid_time", valid_time)
        return types.Entity.from_proto(self._call(self.entity_stub.UpdateEntity, req,
                                                  "UpdateEntity"))

    def delete_entity(self, id, valid_time=None):  # noqa: A002
        """Deletes an entity from ``valid_time`` on (a tombstone; its history stays). Returns the
        tombstone's Record."""
        req = entity_pb2.DeleteEntityRequest(id=id)
        _time.set_time(req, "valid_time", valid_time)
        r = self._call(self.entity_stub.DeleteEntity, req, "DeleteEntity")
        return types.Record.from_proto(r.record)

    def correct_valid_from(self, id, valid_from):  # noqa: A002
        """The entity existed from ``valid_from``, earlier than recorded: a new version from then
        (reads as of before see the old beginning), with the relations and events that follow
        derived again. FAILED_PRECONDITION for a time not before its present beginning."""
        req = entity_pb2.CorrectValidFromRequest(id=id)
        _time.set_time(req, "valid_from", valid_from)
        return types.Entity.from_proto(
            self._call(self.entity_stub.CorrectValidFrom, req, "CorrectValidFrom"))

    def get_entity(self, id, at=None, as_of=None):  # noqa: A002
        """The entity as it was at valid time ``at`` (default: its latest version), as the
        knowledge base knew it at record time ``as_of`` (default: now). NOT_FOUND for an unknown
        id, a deleted entity, or a time before it existed."""
        req = _read(entity_pb2.GetEntityRequest(id=id), as_of)
        _time.set_time(req, "valid_time", at)
        return types.Entity.from_proto(self._call(self.entity_stub.GetEntity, req, "GetEntity"))

    def list_entities(self, concept=None, at=None, as_of=None, page_size=None,
                      without_shapes=False, building=None):
        """Generator of the entities of ``concept`` and its subconcepts (all when None), in id
        order, following the pages; with ``building``, only that building's (and the Building
        itself)."""
        req = _read(entity_pb2.ListEntitiesRequest(concept_name=concept or "",
                                                   page_size=page_size or 0,
                                                   without_shapes=without_shapes,
                                                   building_id=building or ""), as_of)
        _time.set_time(req, "valid_time", at)
        for m in self._pages(self.entity_stub.ListEntities, req, "ListEntities", "entities"):
            yield types.Entity.from_proto(m)

    def entity_history(self, id, as_of=None):  # noqa: A002
        """Every version of an entity, oldest record first, tombstones included (``.deleted``)."""
        req = _read(entity_pb2.GetEntityHistoryRequest(id=id), as_of)
        r = self._call(self.entity_stub.GetEntityHistory, req, "GetEntityHistory")
        return [types.Entity.from_proto(v.entity, deleted=v.deleted) for v in r.versions]

    def _pages(self, method, request, name, items):
        while True:
            r = self._call(method, request, name)
            yield from getattr(r, items)
            if not r.next_page_token:
                return
            request.page_token = r.next_page_token

    # --- Poses ----------------------------------------------------------------------------------

    @staticmethod
    def _batch(samples, correction, batch_id):
        req = pose_pb2.AppendPosesRequest(correction=bool(correction), batch_id=batch_id or 0)
        req.samples.extend(types.sample_proto(s) for s in samples)
        return req

    def append_poses(self, samples, correction=False, batch_id=0):
        """Appends a batch of PoseSamples atomically: all or none. Without ``correction`` each
        must be newer than its entity's newest stored sample (else FAILED_PRECONDITION); with it
        they supersede or insert into the past, history kept. Returns the Ack once durable."""
        r = self._call(self.pose_stub.AppendPoses, self._batch(samples, correction, batch_id),
                       "AppendPoses")
        return types.Ack.from_proto(r)

    def append_pose(self, entity, time, position, orientation=(1.0, 0.0, 0.0, 0.0), frame="map",
                    correction=False):
        """Appends one sample; see append_poses."""
        return self.append_poses([types.PoseSample(entity, time, tuple(position),
                                                   tuple(orientation), frame)], correction)

    def stream_poses(self, batches, correction=False, window=32):
        """Streams batches over one StreamPoses call; a generator of their Acks, in order.

        ``batches`` is any iterable (a generator is fine) of lists of samples, of qstrr.Batch
        (with its own correction flag or batch id) or of AppendPosesRequest messages. Batches
        without an id are numbered 1, 2, ... in the order sent. Up to ``window`` batches are
        sent ahead of their Acks (1: each waits for the Ack of the one before); the next is
        taken from ``batches`` only when there is room. An Ack means the batch is durable. A
        refused batch ends the stream with QstrrError: the batches acknowledged before it stay,
        and none sent after it is applied.
        """
        if int(window) < 1:
            raise ValueError(f"window must be at least 1, not {window}")
        counter = itertools.count(1)
        room = threading.Semaphore(int(window))
        over = threading.Event()

        def requests():
            for b in batches:
                while not room.acquire(timeout=0.05):
                    if over.is_set():
                        return
                if over.is_set():
                    return
                n = next(counter)
                if isinstance(b, pose_pb2.AppendPosesRequest):
                    yield b
                elif isinstance(b, types.Batch):
                    c = correction if b.correction is None else b.correction
                    yield self._batch(b.samples, c, b.batch_id if b.batch_id is not None else n)
                else:
                    yield self._batch(b, correction, n)

        call = self.pose_stub.StreamPoses(requests())
        try:
            for r in call:
                room.release()
                yield types.Ack.from_proto(r)
        except grpc.RpcError as e:
            raise QstrrError.from_rpc_error(e, "StreamPoses") from None
        finally:
            over.set()
            call.cancel()  # a no-op once the call is over; ends it when the caller stops early

    def pose_at(self, entity, t, as_of=None):
        """The entity's pose at valid time ``t``: interpolated between the samples around it
        (linear position, slerp orientation; ``.interpolated`` says so), held after the newest.
        OUT_OF_RANGE before the first sample."""
        req = _read(pose_pb2.GetPoseRequest(entity_id=entity), as_of)
        _time.set_time(req, "time", t)
        r = self._call(self.pose_stub.GetPose, req, "GetPose")
        return types.PoseSample.from_proto(r.sample, interpolated=r.interpolated)

    def poses(self, entity, begin=None, end=None, as_of=None, page_size=None):
        """Generator of the entity's stored samples with valid time in [begin, end) (None:
        unbounded), ascending, following the pages."""
        req = _read(pose_pb2.ListPosesRequest(entity_id=entity, page_size=page_size or 0), as_of)
        _time.set_time(req.window, "begin", begin)
        _time.set_time(req.window, "end", end)
        for m in self._pages(self.pose_stub.ListPoses, req, "ListPoses", "samples"):
            yield types.PoseSample.from_proto(m)

    # --- Relations ------------------------------------------------------------------------------

    def assert_relation(self, subject, relation, object, begin, end=None,  # noqa: A002
                        id=None, source=None):  # noqa: A002
        """Asserts ``subject relation object`` over the valid interval [begin, end) (end None:
        still holds). Returns the stored Relation, its id generated when None."""
        a = relation_pb2.RelationAssertion(id=id or "", subject_id=subject, relation=relation,
                                           object_id=object, source=source or "")
        _time.set_time(a.valid, "begin", begin)
        _time.set_time(a.valid, "end", end)
        r = self._call(self.relation_stub.AssertRelation,
                       relation_pb2.AssertRelationRequest(assertion=a), "AssertRelation")
        return types.Relation.from_proto(r)

    def retract_relation(self, id):  # noqa: A002
        """Retracts an assertion (history keeps it); returns the retraction's record time."""
        r = self._call(self.relation_stub.RetractRelation,
                       relation_pb2.RetractRelationRequest(id=id), "RetractRelation")
        return _time.field_time(r, "record_time")

    def relations(self, entity=None, relation=None, begin=None, end=None, as_of=None,
                  include_retracted=False, page_size=None, building=None):
        """Generator of assertions whose subject or object is ``entity`` (belongs to
        ``building``), of ``relation`` or one of its specialisations (P finds TPP), whose
        interval meets [begin, end)."""
        req = _read(relation_pb2.ListRelationsRequest(
            entity_id=entity or "", relation=relation or "",
            include_retracted=include_retracted, page_size=page_size or 0,
            building_id=building or ""), as_of)
        _time.set_time(req.window, "begin", begin)
        _time.set_time(req.window, "end", end)
        for m in self._pages(self.relation_stub.ListRelations, req, "ListRelations",
                             "assertions"):
            yield types.Relation.from_proto(m)
