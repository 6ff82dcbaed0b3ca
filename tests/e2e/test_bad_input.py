"""Every way each RPC can be refused, as a table: the status code, that the message names the
field or the problem, and that nothing was written (a snapshot of everything readable is the same
before and after).

Codes follow DESIGN.md: INVALID_ARGUMENT for bad input whatever the state, NOT_FOUND and
ALREADY_EXISTS for ids, FAILED_PRECONDITION for a wrong state, OUT_OF_RANGE for a time outside
recorded history, RESOURCE_EXHAUSTED for oversized payloads. Where DESIGN.md leaves the choice
between two codes open (an unknown name used as a filter: INVALID_ARGUMENT like "an unknown
relation name", or NOT_FOUND like an id), a case accepts both.
"""

import math
from dataclasses import dataclass, field
from typing import Callable, Tuple

import grpc
import pytest
from google.protobuf import field_mask_pb2

import qstrr
from qstrr._std import health_pb2
from qstrr.v1 import entity_pb2, ontology_pb2, pose_pb2, relation_pb2, shape_pb2

C = grpc.StatusCode
S = 1_000_000_000
T0 = 1_735_689_600 * S  # 2025-01-01T00:00:00Z
NAN = float("nan")
INF = float("inf")

# --- The state every case runs against ----------------------------------------------------------


@pytest.fixture(scope="module")
def kb(module_qstrrd):
    with qstrr.Client(module_qstrrd.address) as client:
        before = T0 - 3600 * S
        client.create_entity("Room", id="room-1", shape=qstrr.box((0, 0, 0), (5, 5, 3)),
                             valid_time=before)
        client.create_entity("Chair", id="chair-1", mass=5.0, valid_time=before)
        client.create_entity("Robot", id="robot-1", valid_time=before)
        client.create_entity("Robot", id="robot-s", valid_time=before)
        client.create_entity("Chair", id="gone-1", valid_time=before)
        client.delete_entity("gone-1", valid_time=T0)
        client.append_poses([qstrr.PoseSample("robot-1", T0, (0, 0, 0)),
                             qstrr.PoseSample("robot-1", T0 + S, (1, 0, 0))])
        client.assert_relation("chair-1", "TPP", "room-1", begin=T0, id="rel-1")
        client.assert_relation("chair-1", "EC", "room-1", begin=T0, id="rel-gone")
        client.retract_relation("rel-gone")
        yield client


KNOWN_IDS = ("room-1", "chair-1", "robot-1", "robot-s", "gone-1")


def snapshot(kb):
    """Everything a client can read, as messages."""
    o = kb.ontology_stub
    e = kb.entity_stub
    p = kb.pose_stub
    r = kb.relation_stub
    return {
        "ontology": o.GetOntology(ontology_pb2.GetOntologyRequest()),
        "export": o.ExportOntology(ontology_pb2.ExportOntologyRequest()),
        "entities": e.ListEntities(entity_pb2.ListEntitiesRequest(page_size=1000)),
        "histories": {i: e.GetEntityHistory(entity_pb2.GetEntityHistoryRequest(id=i))
                      for i in KNOWN_IDS},
        "poses": {i: p.ListPoses(pose_pb2.ListPosesRequest(entity_id=i)) for i in KNOWN_IDS
                  if i != "gone-1"},
        "relations": r.ListRelations(relation_pb2.ListRelationsRequest(include_retracted=True,
                                                                       page_size=1000)),
    }


# --- Building bad requests ----------------------------------------------------------------------

def entity(concept="Chair", id="new-1", **kw):  # noqa: A002
    e = entity_pb2.Entity(id=id, concept_name=concept)
    for k, v in kw.items():
        if k == "shape":
            e.shape.CopyFrom(v)
        elif k == "attributes":
            e.attributes.CopyFrom(v)
        else:
            setattr(e, k, v)
    return e


def create(**kw):
    valid_time = kw.pop("valid_time", None)
    req = entity_pb2.CreateEntityRequest(entity=entity(**kw))
    if valid_time is not None:
        req.valid_time.CopyFrom(valid_time)
    return lambda kb: kb.entity_stub.CreateEntity(req)


def with_shape(build):
    s = shape_pb2.Shape()
    build(s)
    return create(shape=s)


def attrs(**kw):
    a = entity_pb2.PhysicalAttributes()
    for k, v in kw.items():
        if k == "center_of_mass":
            a.center_of_mass.x, a.center_of_mass.y, a.center_of_mass.z = v
        elif k == "inertia":
            a.inertia.extend(v)
        else:
            setattr(a, k, v)
    return create(attributes=a)


def ts(seconds=0, nanos=0):
    from google.protobuf import timestamp_pb2
    return timestamp_pb2.Timestamp(seconds=seconds, nanos=nanos)


def bad_ts():
    return ts(T0 // S, -5)  # nanos outside [0, 1e9)


def update(id="chair-1", paths=("label",), valid_time=None, **kw):  # noqa: A002
    req = entity_pb2.UpdateEntityRequest(entity=entity(id=id, **kw),
                                         update_mask=field_mask_pb2.FieldMask(paths=list(paths)))
    if valid_time is not None:
        req.valid_time.CopyFrom(valid_time)
    return lambda kb: kb.entity_stub.UpdateEntity(req)


def sample(entity_id="robot-1", t=T0 + 10 * S, frame="map", xyz=(0, 0, 0), q=(1, 0, 0, 0),
           set_time=True):
    s = pose_pb2.PoseSample(entity_id=entity_id, frame_id=frame)
    if set_time:
        qstrr.to_timestamp(t, s.valid_time)
    s.pose.position.x, s.pose.position.y, s.pose.position.z = xyz
    if q is not None:
        s.pose.orientation.SetInParent()
        s.pose.orientation.w, s.pose.orientation.x, s.pose.orientation.y, s.pose.orientation.z = q
    return s


def append(*samples, correction=False):
    req = pose_pb2.AppendPosesRequest(samples=list(samples), correction=correction)
    return lambda kb: kb.pose_stub.AppendPoses(req)


def stream(*batches):
    reqs = [pose_pb2.AppendPosesRequest(samples=list(b), batch_id=i + 1)
            for i, b in enumerate(batches)]
    return lambda kb: list(kb.pose_stub.StreamPoses(iter(reqs)))


def get_pose(entity_id="robot-1", t=T0 - S, set_time=True):
    req = pose_pb2.GetPoseRequest(entity_id=entity_id)
    if set_time:
        qstrr.to_timestamp(t, req.time)
    return lambda kb: kb.pose_stub.GetPose(req)


def list_poses(entity_id="robot-1", begin=None, end=None, page_size=0, page_token=""):
    req = pose_pb2.ListPosesRequest(entity_id=entity_id, page_size=page_size,
                                    page_token=page_token)
    if begin is not None:
        qstrr.to_timestamp(begin, req.window.begin)
    if end is not None:
        qstrr.to_timestamp(end, req.window.end)
    return lambda kb: kb.pose_stub.ListPoses(req)


def assertion(subject="chair-1", relation="NTPP", object="room-1", begin=T0, end=None,
              id=""):  # noqa: A002
    a = relation_pb2.RelationAssertion(id=id, subject_id=subject, relation=relation,
                                       object_id=object)
    if begin is not None:
        qstrr.to_timestamp(begin, a.valid.begin)
    if end is not None:
        qstrr.to_timestamp(end, a.valid.end)
    req = relation_pb2.AssertRelationRequest(assertion=a)
    return lambda kb: kb.relation_stub.AssertRelation(req)


def list_relations(**kw):
    begin, end = kw.pop("begin", None), kw.pop("end", None)
    req = relation_pb2.ListRelationsRequest(**kw)
    if begin is not None:
        qstrr.to_timestamp(begin, req.window.begin)
    if end is not None:
        qstrr.to_timestamp(end, req.window.end)
    return lambda kb: kb.relation_stub.ListRelations(req)


def extend(**kw):
    req = ontology_pb2.ExtendOntologyRequest(**kw)
    return lambda kb: kb.ontology_stub.ExtendOntology(req)


def concept(name="NewThing", parents=("Furniture",), qualitative_type=0):
    return extend(concept_def=ontology_pb2.Concept(name=name, parents=list(parents),
                                                   qualitative_type=qualitative_type))


def relation_type(name="new_rel", parents=(), family=ontology_pb2.SEMANTIC, **kw):
    return extend(relation_type=ontology_pb2.RelationType(name=name, parents=list(parents),
                                                          family=family, **kw))


def event_type(name="onNewThing", sequence=("DC", "EC", "PO"), **kw):
    return extend(event_type=ontology_pb2.EventType(name=name, sequence=list(sequence), **kw))


def mesh_shape(f64=None, f32=None, indices=None):
    s = shape_pb2.Shape()
    s.mesh.SetInParent()
    if f64 is not None:
        s.mesh.vertices_f64.extend(f64)
    if f32 is not None:
        s.mesh.vertices_f32.extend(f32)
    s.mesh.indices.extend([0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3] if indices is None else indices)
    return create(shape=s)


TETRA = [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1]


# --- The table ----------------------------------------------------------------------------------

@dataclass
class Case:
    name: str
    call: Callable
    codes: Tuple
    # Each item must be in the message (case-insensitive); a tuple item: one of its strings.
    words: Tuple = ()
    marks: Tuple = field(default_factory=tuple)

    def param(self):
        return pytest.param(self, id=self.name, marks=self.marks)


def case(name, call, codes, *words):
    return Case(name, call, codes if isinstance(codes, tuple) else (codes,), words)


IA, NF, AE, FP, OOR = (C.INVALID_ARGUMENT, C.NOT_FOUND, C.ALREADY_EXISTS, C.FAILED_PRECONDITION,
                       C.OUT_OF_RANGE)
UNKNOWN_NAME = (IA, NF)

CASES = [
    # OntologyService.GetConcept / IsA / ListConcepts / GetRelationType / ListRelationTypes
    case("GetConcept.empty_name", lambda kb: kb.concept(""), (IA, NF), "concept"),
    case("GetConcept.unknown", lambda kb: kb.concept("Unicorn"), NF, "Unicorn"),
    case("IsA.unknown_concept", lambda kb: kb.is_a("Unicorn", "PhysicalObject"), UNKNOWN_NAME,
         "Unicorn"),
    case("IsA.unknown_ancestor", lambda kb: kb.is_a("Chair", "Pegasus"), UNKNOWN_NAME,
         "Pegasus"),
    case("ListConcepts.unknown_under", lambda kb: kb.concepts(under="Unicorn"), UNKNOWN_NAME,
         "Unicorn"),
    case("GetConcept.bad_as_of", lambda kb: kb.ontology_stub.GetConcept(
        ontology_pb2.GetConceptRequest(name="Chair", read={"as_of": bad_ts()})), IA, "as_of"),
    case("GetRelationType.unknown", lambda kb: kb.relation_type("XYZ"), NF, "XYZ"),
    case("ListRelationTypes.unknown_under", lambda kb: kb.relation_types(under="XYZ"),
         UNKNOWN_NAME, "XYZ"),
    # OntologyService.ExtendOntology: concepts
    case("ExtendOntology.nothing", extend(), IA,
         ("addition", "concept_def", "relation_type", "event_type")),
    case("ExtendOntology.concept.empty_name", concept(name=""), IA, "name"),
    case("ExtendOntology.concept.bad_name", concept(name="9 lives"), IA, "9 lives"),
    case("ExtendOntology.concept.duplicate", concept(name="Chair"), AE, "Chair"),
    case("ExtendOntology.concept.unknown_parent", concept(parents=["Unicorn"]), IA, "Unicorn"),
    case("ExtendOntology.concept.own_parent", concept(name="Ouroboros", parents=["Ouroboros"]),
         IA, "Ouroboros"),
    case("ExtendOntology.concept.root_without_type", concept(parents=[]), IA,
         ("qualitative", "type")),
    case("ExtendOntology.concept.bad_type", concept(qualitative_type=99), IA,
         ("qualitative", "type")),
    case("ExtendOntology.concept.conflicting_parents",
         concept(parents=["Room", "CameraRangeSpace"]), IA,
         ("conflict", "qualitative", "type")),
    # ... relation types
    case("ExtendOntology.relation.empty_name", relation_type(name=""), IA, "name"),
    case("ExtendOntology.relation.duplicate", relation_type(name="TPP"), AE, "TPP"),
    case("ExtendOntology.relation.unknown_parent", relation_type(parents=["XYZ"]), IA, "XYZ"),
    case("ExtendOntology.relation.unknown_inverse", relation_type(inverse_of="XYZ"), IA, "XYZ"),
    case("ExtendOntology.relation.taken_inverse", relation_type(inverse_of="PPi"), IA, "PPi"),
    case("ExtendOntology.relation.reflexive_and_irreflexive",
         relation_type(reflexive=True, irreflexive=True), IA, "reflexive"),
    case("ExtendOntology.relation.symmetric_and_asymmetric",
         relation_type(symmetric=True, asymmetric=True), IA, "symmetric"),
    case("ExtendOntology.relation.root_without_family",
         relation_type(family=ontology_pb2.RELATION_FAMILY_UNSPECIFIED), IA, "family"),
    case("ExtendOntology.relation.bad_family", relation_type(family=42), IA, "family"),
    # ... event types
    case("ExtendOntology.event.empty_name", event_type(name=""), IA, "name"),
    case("ExtendOntology.event.duplicate", event_type(name="onEnter"), AE, "onEnter"),
    case("ExtendOntology.event.empty_sequence", event_type(sequence=()), IA, "sequence"),
    case("ExtendOntology.event.unknown_relation", event_type(sequence=("DC", "XYZ")), IA, "XYZ"),
    case("ExtendOntology.event.not_rcc8_base", event_type(sequence=("DC", "above")), IA,
         "above"),
    case("ExtendOntology.event.unknown_subject", event_type(subject_concept="Unicorn"), IA,
         "Unicorn"),
    case("ExtendOntology.event.unknown_object", event_type(object_concept="Pegasus"), IA,
         "Pegasus"),

    # EntityService.CreateEntity: ids and concepts
    case("CreateEntity.unknown_concept", create(concept="Unicorn"), UNKNOWN_NAME, "Unicorn"),
    case("CreateEntity.empty_concept", create(concept=""), IA, "concept"),
    case("CreateEntity.bad_id", create(id="a b"), IA, "id"),
    case("CreateEntity.long_id", create(id="x" * 129), IA, "id", "128"),
    case("CreateEntity.duplicate_id", create(id="chair-1"), AE, "chair-1"),
    case("CreateEntity.deleted_id", create(id="gone-1"), AE, "gone-1"),
    case("CreateEntity.bad_valid_time", create(valid_time=bad_ts()), IA, "valid_time"),
    # ... attributes
    case("CreateEntity.mass_nan", attrs(mass=NAN), IA, "mass", "nan"),
    case("CreateEntity.mass_negative", attrs(mass=-1.0), IA, "mass"),
    case("CreateEntity.center_of_mass_inf", attrs(center_of_mass=(0, INF, 0)), IA,
         "center_of_mass"),
    case("CreateEntity.inertia_size", attrs(inertia=[1, 0, 0, 1]), IA, "inertia"),
    case("CreateEntity.inertia_nan", attrs(inertia=[1, 0, 0, 0, NAN, 0, 0, 0, 1]), IA,
         "inertia"),
    case("CreateEntity.inertia_asymmetric", attrs(inertia=[1, 2, 0, 0, 1, 0, 0, 0, 1]), IA,
         "inertia"),
    case("CreateEntity.friction_negative", attrs(friction=-0.1), IA, "friction"),
    case("CreateEntity.restitution_above_1", attrs(restitution=1.5), IA, "restitution"),
    # ... shapes
    case("CreateEntity.box_nan", with_shape(lambda s: (s.box.min.SetInParent(),
                                                         setattr(s.box.max, "x", NAN))),
         IA, "box"),
    case("CreateEntity.box_without_volume",
         create(shape=qstrr.box((0, 0, 0), (1, 0, 1))), IA, "box"),
    case("CreateEntity.oriented_box_not_unit",
         create(shape=qstrr.oriented_box((0, 0, 0), (1, 1, 1), (1, 1, 0, 0))), IA,
         "orientation"),
    case("CreateEntity.oriented_box_negative_extent",
         create(shape=qstrr.oriented_box((0, 0, 0), (1, -1, 1))), IA, "half_extents"),
    case("CreateEntity.convex_hull_too_few",
         create(shape=qstrr.convex_hull([(0, 0, 0), (1, 0, 0), (0, 1, 0)])), IA,
         ("convex", "hull"), "point"),
    case("CreateEntity.convex_hull_not_triples",
         create(shape=qstrr.convex_hull([0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 5])), IA,
         ("convex", "hull")),
    case("CreateEntity.convex_hull_nan",
         create(shape=qstrr.convex_hull([(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, NAN)])), IA,
         ("convex", "hull"), "nan"),
    case("CreateEntity.extruded_z_order",
         create(shape=qstrr.extruded_polygon([[(0, 0), (1, 0), (1, 1)]], 3.0, 1.0)), IA,
         "z_min"),
    case("CreateEntity.extruded_no_polygon",
         create(shape=qstrr.extruded_polygon([], 0.0, 1.0)), IA, "polygon"),
    case("CreateEntity.extruded_ring_two_points",
         create(shape=qstrr.extruded_polygon([[(0, 0), (1, 0)]], 0.0, 1.0)), IA,
         ("ring", "point")),
    case("CreateEntity.extruded_odd_coordinates",
         create(shape=qstrr.extruded_polygon([[0, 0, 1, 0, 1, 1, 7]], 0.0, 1.0)), IA,
         ("ring", "point", "xy")),
    case("CreateEntity.extruded_hole_nan",
         create(shape=qstrr.extruded_polygon(
             [([(0, 0), (4, 0), (4, 4)], [[(1, 1), (2, NAN), (2, 2)]])], 0.0, 1.0)), IA,
         "hole"),
    case("CreateEntity.frustum_fov",
         create(shape=qstrr.frustum(math.pi, 1.0, 0.1, 5.0)), IA,
         ("fov", "field of view", "fields of view")),
    case("CreateEntity.frustum_near_far",
         create(shape=qstrr.frustum(1.0, 1.0, 5.0, 5.0)), IA, "near"),
    case("CreateEntity.frustum_zero_quaternion",
         create(shape=qstrr.frustum(1.0, 1.0, 0.1, 5.0, orientation=(0, 0, 0, 0))), IA,
         "orientation"),
    case("CreateEntity.mesh_index_out_of_range",
         mesh_shape(f64=TETRA, indices=[0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 4]), IA,
         ("index", "indices"), "vert"),
    case("CreateEntity.mesh_vertices_not_triples", mesh_shape(f64=TETRA + [1]), IA, "vert"),
    case("CreateEntity.mesh_indices_not_triples",
         mesh_shape(f64=TETRA, indices=[0, 2, 1, 0]), IA, "indices"),
    case("CreateEntity.mesh_no_triangles", mesh_shape(f64=TETRA, indices=[]), IA,
         ("triangle", "indices")),
    case("CreateEntity.mesh_nan_f32", mesh_shape(f32=TETRA[:4] + [NAN] + TETRA[5:]), IA,
         "vertex", "nan"),
    case("CreateEntity.mesh_both_precisions", mesh_shape(f64=TETRA, f32=TETRA), IA,
         "vertices"),
    # Geometric validation (geometry/shapes.h): one case per check, the message names it and where.
    case("CreateEntity.mesh_open", mesh_shape(f64=TETRA, indices=[0, 2, 1, 0, 1, 3, 0, 3, 2]),
         IA, "entity.shape.mesh", "not closed", "edge"),
    case("CreateEntity.mesh_inconsistent_orientation",
         mesh_shape(f64=TETRA, indices=[0, 2, 1, 0, 1, 3, 0, 2, 3, 1, 2, 3]), IA,
         "not consistently oriented", "faces"),
    case("CreateEntity.mesh_collinear_face",
         mesh_shape(f64=[0, 0, 0, 1, 0, 0, 0, 1, 0, 2, 0, 0]), IA, "degenerate face", "collinear"),
    case("CreateEntity.mesh_repeated_vertex",
         mesh_shape(f64=TETRA, indices=[0, 2, 1, 0, 1, 1, 0, 3, 2, 1, 2, 3]), IA,
         "degenerate face", "face 1"),
    case("CreateEntity.mesh_unused_vertex", mesh_shape(f64=TETRA + [5, 5, 5]), IA,
         "unused vertex", "vertex 4"),
    case("CreateEntity.mesh_edge_of_three_faces",
         mesh_shape(f64=TETRA + [0, 0, -1],
                    indices=[0, 1, 3, 0, 3, 2, 1, 2, 3, 0, 2, 1, 0, 4, 1, 1, 4, 2, 0, 2, 4]), IA,
         "not 2-manifold", "edge"),
    case("CreateEntity.mesh_self_intersecting",
         mesh_shape(f64=TETRA + [x + 0.2 for x in TETRA],
                    indices=[0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3,
                             4, 6, 5, 4, 5, 7, 4, 7, 6, 5, 6, 7]), IA,
         "self-intersecting", "faces"),
    case("CreateEntity.hull_coplanar",
         create(shape=shape_pb2.Shape(convex_hull=shape_pb2.ConvexHull(
             points=[0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0]))), IA,
         "convex_hull", "one plane"),
    case("CreateEntity.footprint_self_intersecting",
         create(shape=shape_pb2.Shape(extruded_polygon=shape_pb2.ExtrudedPolygon(
             polygons=[shape_pb2.Polygon(outer=shape_pb2.Ring(xy=[0, 0, 2, 2, 2, 0, 0, 2]))],
             z_min=0, z_max=1))), IA, "extruded_polygon", "not simple"),
    # Built when run (they are big): past the server's message size limit, past its batch limit.
    case("CreateEntity.oversized", lambda kb: create(label="x" * (65 << 20))(kb),
         C.RESOURCE_EXHAUSTED,
         ("larger", "size", "exceed", "max")),

    # EntityService.UpdateEntity
    case("UpdateEntity.unknown_id", update(id="nope-1"), NF, "nope-1"),
    case("UpdateEntity.deleted", update(id="gone-1"), NF, "gone-1"),
    case("UpdateEntity.empty_id", update(id=""), IA, "id"),
    case("UpdateEntity.bad_mask_path", update(paths=["colour"]), IA, "colour"),
    case("UpdateEntity.unknown_concept", update(paths=["concept_name"], concept="Unicorn"),
         UNKNOWN_NAME, "Unicorn"),
    case("UpdateEntity.bad_shape",
         update(paths=["shape"], shape=qstrr.box((0, 0, 0), (NAN, 1, 1))), IA, "box"),
    case("UpdateEntity.bad_attributes",
         update(paths=["attributes"], attributes=entity_pb2.PhysicalAttributes(mass=NAN)), IA,
         "mass"),
    case("UpdateEntity.before_creation", update(valid_time=ts(T0 // S - 7200)), FP,
         ("valid", "before", "creat", "not exist yet")),
    case("UpdateEntity.bad_valid_time", update(valid_time=bad_ts()), IA, "valid_time"),
    # EntityService.DeleteEntity
    case("DeleteEntity.unknown", lambda kb: kb.delete_entity("nope-1"), NF, "nope-1"),
    case("DeleteEntity.again", lambda kb: kb.delete_entity("gone-1"), NF, "gone-1"),
    case("DeleteEntity.empty_id", lambda kb: kb.delete_entity(""), IA, "id"),
    case("DeleteEntity.before_creation",
         lambda kb: kb.delete_entity("chair-1", valid_time=T0 - 7200 * S), FP,
         ("valid", "before", "creat", "not exist yet")),
    # EntityService.GetEntity / ListEntities / GetEntityHistory
    case("GetEntity.unknown", lambda kb: kb.get_entity("nope-1"), NF, "nope-1"),
    case("GetEntity.deleted", lambda kb: kb.get_entity("gone-1"), NF, "gone-1"),
    case("GetEntity.empty_id", lambda kb: kb.get_entity(""), IA, "id"),
    case("GetEntity.bad_id", lambda kb: kb.get_entity("a b"), IA, "id"),
    case("GetEntity.before_creation", lambda kb: kb.get_entity("chair-1", at=T0 - 7200 * S),
         NF, "chair-1"),
    case("GetEntity.bad_as_of", lambda kb: kb.entity_stub.GetEntity(
        entity_pb2.GetEntityRequest(id="chair-1", read={"as_of": bad_ts()})), IA, "as_of"),
    case("ListEntities.unknown_concept", lambda kb: list(kb.list_entities(concept="Unicorn")),
         UNKNOWN_NAME, "Unicorn"),
    case("ListEntities.negative_page_size", lambda kb: kb.entity_stub.ListEntities(
        entity_pb2.ListEntitiesRequest(page_size=-1)), IA, "page_size"),
    case("ListEntities.bad_page_token", lambda kb: kb.entity_stub.ListEntities(
        entity_pb2.ListEntitiesRequest(page_token="garbage!")), IA, "page_token"),
    case("ListEntities.bad_valid_time", lambda kb: kb.entity_stub.ListEntities(
        entity_pb2.ListEntitiesRequest(valid_time=bad_ts())), IA, "valid_time"),
    case("GetEntityHistory.unknown", lambda kb: kb.entity_history("nope-1"), NF, "nope-1"),
    case("GetEntityHistory.empty_id", lambda kb: kb.entity_history(""), IA, "id"),

    # PoseService.AppendPoses
    case("AppendPoses.unknown_entity", append(sample("nope-1")), NF, "nope-1"),
    case("AppendPoses.deleted_entity", append(sample("gone-1")), (FP, NF), "gone-1"),
    case("AppendPoses.empty_entity", append(sample("")), IA, "entity_id"),
    case("AppendPoses.no_valid_time", append(sample(set_time=False)), IA, "valid_time"),
    case("AppendPoses.bad_valid_time", lambda kb: kb.pose_stub.AppendPoses(
        pose_pb2.AppendPosesRequest(samples=[pose_pb2.PoseSample(
            entity_id="robot-1", frame_id="map", valid_time=bad_ts())])), IA, "valid_time"),
    case("AppendPoses.empty_frame", append(sample(frame="")), IA, "frame_id"),
    case("AppendPoses.frame_with_space", append(sample(frame="my map")), IA, "frame_id"),
    case("AppendPoses.position_nan", append(sample(xyz=(0, NAN, 0))), IA, "position"),
    case("AppendPoses.position_inf", append(sample(xyz=(INF, 0, 0))), IA, "position"),
    case("AppendPoses.not_unit", append(sample(q=(1, 1, 0, 0))), IA, "orientation"),
    case("AppendPoses.zero_quaternion", append(sample(q=(0, 0, 0, 0))), IA, "orientation"),
    case("AppendPoses.older_than_newest", append(sample(t=T0 + S // 2)), FP,
         ("newer", "newest", "older")),
    case("AppendPoses.same_as_newest", append(sample(t=T0 + S)), FP,
         ("newer", "newest", "older")),
    case("AppendPoses.not_increasing_in_batch",
         append(sample(t=T0 + 20 * S), sample(t=T0 + 19 * S)), (IA, FP),
         ("increas", "newer", "order", "older")),
    case("AppendPoses.good_then_nan", append(sample(t=T0 + 20 * S),
                                             sample(t=T0 + 21 * S, xyz=(NAN, 0, 0))), IA,
         "position"),
    case("AppendPoses.good_then_unknown_entity",
         append(sample(t=T0 + 20 * S), sample("nope-1")), NF, "nope-1"),
    case("AppendPoses.good_then_stale_entity",
         append(sample("robot-s", t=T0), sample(t=T0)), FP, ("newer", "newest", "older")),
    case("AppendPoses.oversized",
         lambda kb: append(*[sample(t=T0 + 10 * S + i) for i in range(100_001)])(kb),
         C.RESOURCE_EXHAUSTED, ("larger", "size", "exceed", "at most")),
    # PoseService.StreamPoses: a refused first batch ends the stream, nothing written
    case("StreamPoses.bad_first_batch", stream([sample(xyz=(NAN, 0, 0))], [sample()]), IA,
         "position"),
    case("StreamPoses.stale_first_batch", stream([sample(t=T0)], [sample()]), FP,
         ("newer", "newest", "older")),
    # PoseService.GetPose
    case("GetPose.before_first", get_pose(t=T0 - 1), OOR, ("before", "first", "earliest")),
    case("GetPose.no_samples", get_pose("chair-1", t=T0), (OOR, NF), ("sample", "pose")),
    case("GetPose.unknown_entity", get_pose("nope-1", t=T0), NF, "nope-1"),
    case("GetPose.empty_entity", get_pose("", t=T0), IA, "entity_id"),
    case("GetPose.no_time", get_pose(set_time=False), IA, "time"),
    # PoseService.ListPoses
    case("ListPoses.end_before_begin", list_poses(begin=T0 + S, end=T0), IA,
         ("window", "end")),
    case("ListPoses.unknown_entity", list_poses("nope-1"), NF, "nope-1"),
    case("ListPoses.empty_entity", list_poses(""), IA, "entity_id"),
    case("ListPoses.negative_page_size", list_poses(page_size=-5), IA, "page_size"),
    case("ListPoses.bad_page_token", list_poses(page_token="garbage!"), IA, "page_token"),

    # RelationService.AssertRelation
    case("AssertRelation.unknown_relation", assertion(relation="XYZ"), IA, "XYZ"),
    case("AssertRelation.empty_relation", assertion(relation=""), IA, "relation"),
    case("AssertRelation.concept_as_relation", assertion(relation="Room"), IA, "Room"),
    case("AssertRelation.no_begin", assertion(begin=None), IA, "begin"),
    case("AssertRelation.end_before_begin", assertion(begin=T0, end=T0 - 1), IA,
         ("end", "begin")),
    case("AssertRelation.unknown_subject", assertion(subject="nope-1"), NF, "nope-1"),
    case("AssertRelation.unknown_object", assertion(object="nope-2"), NF, "nope-2"),
    case("AssertRelation.empty_subject", assertion(subject=""), IA, "subject"),
    case("AssertRelation.empty_object", assertion(object=""), IA, "object"),
    case("AssertRelation.bad_id", assertion(id="x y"), IA, "id"),
    case("AssertRelation.duplicate_id", assertion(id="rel-1"), AE, "rel-1"),
    case("AssertRelation.retracted_id", assertion(id="rel-gone"), AE, "rel-gone"),
    case("AssertRelation.subject_deleted_before", assertion(subject="gone-1", begin=T0 + S),
         FP, "gone-1"),
    # RelationService.RetractRelation
    case("RetractRelation.unknown", lambda kb: kb.retract_relation("nope-r"), NF, "nope-r"),
    case("RetractRelation.again", lambda kb: kb.retract_relation("rel-gone"), FP, "rel-gone"),
    case("RetractRelation.empty_id", lambda kb: kb.retract_relation(""), IA, "id"),
    # RelationService.ListRelations
    case("ListRelations.unknown_relation", list_relations(relation="XYZ"), UNKNOWN_NAME, "XYZ"),
    case("ListRelations.end_before_begin", list_relations(begin=T0, end=T0 - S), IA,
         ("window", "end")),
    case("ListRelations.negative_page_size", list_relations(page_size=-1), IA, "page_size"),
    case("ListRelations.bad_page_token", list_relations(page_token="garbage!"), IA,
         "page_token"),

    # grpc.health.v1.Health
    case("Health.unknown_service", lambda kb: kb.health_stub.Check(
        health_pb2.HealthCheckRequest(service="no.such.Service")), NF),
]


def refusal(call, kb):
    """(code, message) of the refused call; fails when it was accepted."""
    try:
        r = call(kb)
        if hasattr(r, "__next__"):
            list(r)
    except qstrr.QstrrError as e:
        return e.code, e.message
    except grpc.RpcError as e:
        return e.code(), e.details() or ""
    pytest.fail("the request was accepted")


def test_case_names_are_unique():
    names = [c.name for c in CASES]
    assert len(names) == len(set(names))


@pytest.mark.parametrize("c", [c.param() for c in CASES])
def test_refused(kb, c):
    before = snapshot(kb)
    code, message = refusal(c.call, kb)
    assert code in c.codes, f"{code.name} ({message!r}), expected {[x.name for x in c.codes]}"
    assert message.strip(), "the message is empty"
    low = message.lower()
    for w in c.words:
        alternatives = w if isinstance(w, tuple) else (w,)
        assert any(a.lower() in low for a in alternatives), (
            f"the message {message!r} does not name {' or '.join(map(repr, alternatives))}")
    after = snapshot(kb)
    for part in before:
        assert after[part] == before[part], f"{part} changed"


def test_stream_keeps_the_batches_before_a_refused_one(kb):
    """The one refusal that does write: the acknowledged batches before it stay."""
    t = T0 + 1000 * S
    batches = [[sample("robot-s", t)], [sample("robot-s", t + S)],
               [sample("robot-s", t + S // 2)],  # older than the newest: refused
               [sample("robot-s", t + 2 * S)]]
    acked = []
    with pytest.raises(qstrr.QstrrError) as info:
        for a in kb.stream_poses(batches):
            acked.append(a.batch_id)
    assert info.value.code == FP
    assert acked == [1, 2]
    assert [s.time.ns for s in kb.poses("robot-s", begin=t)] == [t, t + S]


def test_nothing_written_shows_after_a_restart_either(kb, module_qstrrd):
    """The refusals left nothing on disk that a restart would bring to light."""
    before = snapshot(kb)
    assert module_qstrrd.terminate() == 0
    module_qstrrd.restart()
    with qstrr.Client(module_qstrrd.address) as fresh:
        assert snapshot(fresh) == before
