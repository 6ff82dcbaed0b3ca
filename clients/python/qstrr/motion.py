"""Motion beyond pose samples, for qstrr.Client: attachments (an entity moving with its parent
through a joint), joint values of hinges and sliders, and planned paths at a speed."""

from dataclasses import dataclass
from typing import Any, Optional

from qstrr import _time, types
from qstrr.shapes import pose as _pose
from qstrr.v1 import pose_pb2, relation_pb2

#: The ontology's attachment relations: rigid, a hinge, a slider.
RIGID = "origins_locked"
HINGE = "free_rotation_around_axis"
SLIDER = "sliding"


@dataclass(frozen=True)
class JointValue:
    """A value of an attached entity's joint at a valid time: a hinge's angle (radians, about
    its axis) or a slider's distance (metres along it)."""
    entity: str
    time: Any  # int ns or datetime on input; qstrr.Time on output
    value: float
    record_time: Optional[_time.Time] = None

    def to_proto(self):
        m = pose_pb2.JointValue(entity_id=self.entity, value=float(self.value))
        _time.set_time(m, "valid_time", self.time)
        return m

    @classmethod
    def from_proto(cls, m):
        return cls(m.entity_id, _time.field_time(m, "valid_time"), m.value,
                   _time.field_time(m, "record_time"))


def set_attachment(assertion, offset=None, axis=None):
    """Makes ``assertion`` (a qstrr.v1.RelationAssertion) an attachment with ``offset`` (a
    qstrr.pose or (position, orientation); None: where the child is) and ``axis`` (x, y, z)."""
    assertion.attachment.SetInParent()
    if offset is not None:
        if isinstance(offset, tuple) and len(offset) == 2 and len(offset[0]) == 3:
            _pose(offset[0], offset[1], out=assertion.attachment.offset)
        else:
            _pose(offset, out=assertion.attachment.offset)
    if axis is not None:
        x, y, z = (float(v) for v in axis)
        assertion.attachment.axis.x, assertion.attachment.axis.y = x, y
        assertion.attachment.axis.z = z


class MotionMixin:
    """The attachment, joint and path methods of qstrr.Client."""

    def attach(self, child, parent, relation=RIGID, begin=None, offset=None, axis=None,
               id=None, source=None):  # noqa: A002
        """Attaches ``child`` to ``parent``: from then on it moves with the parent, rigidly
        (``relation`` RIGID, the default), through a hinge (HINGE, about ``axis``) or a slider
        (SLIDER, along ``axis``), or a subrelation of one of them. ``offset`` (a qstrr.pose or
        (position, orientation)) places the child's attachment frame in the parent's; None
        keeps the child where it is. ``begin`` defaults to now. Returns the stored Relation
        (``.proto.attachment`` holds the offset it got)."""
        a = relation_pb2.RelationAssertion(id=id or "", subject_id=child, relation=relation,
                                           object_id=parent, source=source or "")
        _time.set_time(a.valid, "begin", begin if begin is not None else _time.now())
        set_attachment(a, offset, axis)
        r = self._call(self.relation_stub.AssertRelation,
                       relation_pb2.AssertRelationRequest(assertion=a), "AssertRelation")
        return types.Relation.from_proto(r)

    def append_joint_values(self, values, batch_id=0):
        """Appends JointValues (or (entity, time, value) tuples) atomically; each newer than its
        entity's newest. Returns the Ack once durable."""
        req = pose_pb2.AppendJointValuesRequest(batch_id=batch_id)
        for v in values:
            req.values.append(v.to_proto() if isinstance(v, JointValue) else JointValue(*v)
                              .to_proto())
        r = self._call(self.pose_stub.AppendJointValues, req, "AppendJointValues")
        return types.Ack.from_proto(r)

    def joint_values(self, entity, begin=None, end=None, as_of=None, page_size=None):
        """Generator of the entity's joint values with valid time in [begin, end)."""
        req = pose_pb2.ListJointValuesRequest(entity_id=entity, page_size=page_size or 0)
        if as_of is not None:
            _time.set_time(req.read, "as_of", as_of)
        _time.set_time(req.window, "begin", begin)
        _time.set_time(req.window, "end", end)
        for m in self._pages(self.pose_stub.ListJointValues, req, "ListJointValues", "values"):
            yield JointValue.from_proto(m)

    def append_path(self, entity, waypoints, speed, start, frame="map", correction=False):
        """Drives ``entity`` through ``waypoints`` (positions (x, y, z), or qstrr.pose / sample
        objects) at ``speed`` m/s from ``start``: one pose sample per waypoint, at the time the
        distance so far takes. Returns the Ack."""
        req = pose_pb2.AppendPathRequest(entity_id=entity, frame_id=frame, speed=float(speed),
                                         correction=correction)
        _time.set_time(req, "start", start)
        for w in waypoints:
            _pose(w, out=req.waypoints.add())
        r = self._call(self.pose_stub.AppendPath, req, "AppendPath")
        return types.Ack.from_proto(r)


__all__ = ["HINGE", "JointValue", "MotionMixin", "RIGID", "SLIDER"]
