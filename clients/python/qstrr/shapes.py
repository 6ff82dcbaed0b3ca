"""Shape helpers: build the API's qstrr.v1.Shape messages from plain Python values.

Every helper returns a ``qstrr.v1.shape_pb2.Shape`` (what ``create_entity(shape=...)`` takes and
``Entity.shape`` holds). Points are ``(x, y, z)`` triples (or ``(x, y)`` pairs for polygons),
given as tuples, lists, a flat list of numbers, or a numpy array; numpy is not required. Shapes
are in the entity's local frame, in metres; angles in radians.

The helpers check only what Python must know to build the message; the values themselves (finite
numbers, a box with volume, indices inside the vertices ...) are checked by the server, which
answers INVALID_ARGUMENT naming what was wrong.
"""

from qstrr.v1 import common_pb2, shape_pb2

IDENTITY = (1.0, 0.0, 0.0, 0.0)


def _tolist(values):
    return values.tolist() if hasattr(values, "tolist") else values


def _flat(values, dim, what):
    """A flat list of floats from dim-tuples or a flat sequence."""
    values = _tolist(values)
    out = []
    for item in values:
        item = _tolist(item)
        if isinstance(item, (list, tuple)):
            if len(item) != dim:
                raise ValueError(f"{what}: {item!r} does not have {dim} coordinates")
            out.extend(float(v) for v in item)
        else:
            out.append(float(item))
    return out


def _vector3(values, out):
    if isinstance(values, common_pb2.Vector3):
        values = (values.x, values.y, values.z)
    x, y, z = (float(v) for v in _tolist(values))
    out.x, out.y, out.z = x, y, z
    return out


def _quaternion(values, out):
    if isinstance(values, common_pb2.Quaternion):
        values = (values.w, values.x, values.y, values.z)
    w, x, y, z = (float(v) for v in _tolist(values))
    out.w, out.x, out.y, out.z = w, x, y, z
    return out


def pose(position=(0.0, 0.0, 0.0), orientation=IDENTITY, out=None):
    """A qstrr.v1.Pose: position (x, y, z) and a unit quaternion (w, x, y, z).

    ``position`` may also be a Pose message (then ``orientation`` is ignored) or anything with
    ``position`` and ``orientation`` attributes such as a :class:`qstrr.PoseSample`.
    """
    p = out if out is not None else common_pb2.Pose()
    if isinstance(position, common_pb2.Pose):
        p.CopyFrom(position)
        return p
    if hasattr(position, "position") and hasattr(position, "orientation"):
        position, orientation = position.position, position.orientation
    _vector3(position, p.position)
    _quaternion(orientation, p.orientation)
    return p


def box(min, max):  # noqa: A002 - the API's names
    """An axis-aligned box from its min and max corners."""
    s = shape_pb2.Shape()
    _vector3(min, s.box.min)
    _vector3(max, s.box.max)
    return s


def oriented_box(center, half_extents, orientation=IDENTITY):
    """A box of the given half extents centred at ``center``, its axes rotated by
    ``orientation`` (a unit quaternion w, x, y, z)."""
    s = shape_pb2.Shape()
    pose(center, orientation, out=s.oriented_box.center)
    _vector3(half_extents, s.oriented_box.half_extents)
    return s


def convex_hull(points):
    """The convex hull of a set of (x, y, z) points."""
    s = shape_pb2.Shape()
    s.convex_hull.points.extend(_flat(points, 3, "convex_hull points"))
    return s


def polygon(outer, holes=()):
    """A qstrr.v1.Polygon: an outer ring of (x, y) points and hole rings, each not repeating its
    first point."""
    p = shape_pb2.Polygon()
    p.outer.xy.extend(_flat(outer, 2, "polygon outer ring"))
    for h in holes:
        p.holes.add().xy.extend(_flat(h, 2, "polygon hole"))
    return p


def _is_ring(value):
    """True for a sequence of (x, y) points, false for an (outer, holes) pair."""
    value = _tolist(value)
    first = _tolist(value[0]) if len(value) else None
    if not isinstance(first, (list, tuple)):
        return True  # a flat ring: x0, y0, x1, y1, ...
    return len(first) == 0 or not isinstance(_tolist(first[0]), (list, tuple))


def extruded_polygon(polygons, z_min, z_max):
    """One or more polygons with holes, extruded between z_min and z_max.

    ``polygons`` is a list of polygons; each is a ring of (x, y) points (no holes), an
    ``(outer, [hole, ...])`` pair, or what :func:`polygon` returns.
    """
    s = shape_pb2.Shape()
    e = s.extruded_polygon
    for poly in polygons:
        if isinstance(poly, shape_pb2.Polygon):
            e.polygons.add().CopyFrom(poly)
        elif _is_ring(poly):
            e.polygons.add().CopyFrom(polygon(poly))
        else:
            outer, holes = poly
            e.polygons.add().CopyFrom(polygon(outer, holes))
    e.z_min = float(z_min)
    e.z_max = float(z_max)
    return s


def frustum(horizontal_fov, vertical_fov, near, far, apex=(0.0, 0.0, 0.0),
            orientation=IDENTITY, pixels=None):
    """A camera's range space: a truncated pyramid with its apex at ``apex``, looking along the
    apex frame's +x axis (rotated by ``orientation``), full fields of view in radians, cut at
    ``near`` and ``far`` metres. ``pixels``: the sensor's (horizontal, vertical) resolution,
    from which its DORI zones follow (coverage(..., level=))."""
    s = shape_pb2.Shape()
    f = s.frustum
    pose(apex, orientation, out=f.apex)
    f.horizontal_fov = float(horizontal_fov)
    f.vertical_fov = float(vertical_fov)
    f.near = float(near)
    f.far = float(far)
    if pixels is not None:
        f.horizontal_pixels, f.vertical_pixels = (int(p) for p in pixels)
    return s


def mesh(vertices, triangles, single_precision=False):
    """A closed triangle mesh: (x, y, z) vertices and (i, j, k) triangles, counter-clockwise
    seen from outside. ``single_precision`` sends float32 coordinates (half the bytes)."""
    s = shape_pb2.Shape()
    coords = _flat(vertices, 3, "mesh vertices")
    if single_precision:
        s.mesh.vertices_f32.extend(coords)
    else:
        s.mesh.vertices_f64.extend(coords)
    indices = []
    for t in _tolist(triangles):
        t = _tolist(t)
        if isinstance(t, (list, tuple)):
            if len(t) != 3:
                raise ValueError(f"mesh triangles: {t!r} does not have 3 indices")
            indices.extend(int(i) for i in t)
        else:
            indices.append(int(t))
    s.mesh.indices.extend(indices)
    return s


def shape_kind(shape):
    """'box', 'oriented_box', 'convex_hull', 'extruded_polygon', 'frustum', 'mesh', or None for
    no shape."""
    if shape is None:
        return None
    return shape.WhichOneof("kind")


def vertices(shape):
    """The (x, y, z) vertices of a mesh shape (or Mesh message), or the points of a convex
    hull, as a list of tuples."""
    if isinstance(shape, shape_pb2.Shape):
        kind = shape.WhichOneof("kind")
        if kind == "convex_hull":
            flat = list(shape.convex_hull.points)
            return [tuple(flat[i:i + 3]) for i in range(0, len(flat), 3)]
        if kind != "mesh":
            raise ValueError(f"a {kind} shape has no vertex list")
        shape = shape.mesh
    flat = list(shape.vertices_f32) or list(shape.vertices_f64)
    return [tuple(flat[i:i + 3]) for i in range(0, len(flat), 3)]


def triangles(shape):
    """The (i, j, k) triangles of a mesh shape (or Mesh message), as a list of tuples."""
    m = shape.mesh if isinstance(shape, shape_pb2.Shape) else shape
    flat = list(m.indices)
    return [tuple(flat[i:i + 3]) for i in range(0, len(flat), 3)]
