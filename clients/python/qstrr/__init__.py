"""qstrr: the Python client of the qstrr knowledge base (qualitative spatio-temporal
representation and reasoning inside buildings).

    import qstrr

    with qstrr.Client("127.0.0.1:50051") as kb:
        room = kb.create_entity("Room", id="lab", shape=qstrr.box((0, 0, 0), (8, 6, 3)))

See clients/python/README.md. The generated API lives in qstrr.v1 (entity_pb2, ...), the standard
health and reflection services in qstrr._std.
"""

from qstrr._time import Time, now, to_ns, to_timestamp
from qstrr.client import DEFAULT_ADDRESS, Client
from qstrr.errors import QstrrError
from qstrr.events import CameraFloor, Coverage, Event, FloorCoverage, RelationAt, RoomFloor
from qstrr.ingest import Candidate, Changes, MapInfo, Session
from qstrr.motion import HINGE, RIGID, SLIDER, JointValue
from qstrr.reasoning import (AxiomViolation, Conflict, ConsistencyReport, Inference,
                             InferredRelation, Related, TopologicalRelation)
from qstrr.shapes import (box, convex_hull, extruded_polygon, frustum, mesh, oriented_box, polygon,
                          pose, shape_kind, triangles, vertices)
from qstrr.types import (Ack, Attributes, Batch, Concept, Entity, EventType, ExportedOntology,
                         Ontology, OntologyChange, PoseSample, Record, Relation, RelationType)

__all__ = [
    "Ack", "Attributes", "AxiomViolation", "Batch", "Candidate", "Changes", "Client", "Concept",
    "CameraFloor", "Conflict", "ConsistencyReport", "Coverage", "DEFAULT_ADDRESS", "Entity",
    "Event", "EventType", "ExportedOntology", "FloorCoverage", "HINGE", "Inference", "InferredRelation", "JointValue", "Ontology",
    "MapInfo", "OntologyChange", "RIGID", "SLIDER", "Session",
    "PoseSample", "QstrrError", "Record", "Related", "Relation", "RelationAt", "RelationType",
    "RoomFloor",
    "Time", "TopologicalRelation", "box", "convex_hull", "extruded_polygon", "frustum", "mesh",
    "now", "oriented_box", "polygon", "pose", "shape_kind", "to_ns", "to_timestamp", "triangles",
    "vertices",
]
