#include "geometry/shapes.h"

#include <cmath>
#include <cstdint>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "geometry/internal/cgal_ops.h"
#include "geometry/internal/pinched_prism.h"

namespace qstrr::geometry {
namespace {

absl::Status Invalid(absl::string_view check, absl::string_view where) {
  return absl::InvalidArgumentError(absl::StrCat(check, ": ", where));
}

std::string VertexText(const Eigen::Vector3d& v) {
  return absl::StrCat("(", v.x(), ", ", v.y(), ", ", v.z(), ")");
}

std::uint64_t EdgeKey(std::uint32_t a, std::uint32_t b) { return (std::uint64_t{a} << 32) | b; }

// The purely combinatorial checks, in the order of SolidFromMesh's contract.
absl::Status CheckTopology(const TriangleMesh& mesh) {
  if (mesh.vertices.empty() || mesh.triangles.empty()) {
    return absl::InvalidArgumentError("empty: a mesh needs vertices and triangles");
  }
  if (mesh.vertices.size() > std::numeric_limits<std::uint32_t>::max()) {
    return absl::InvalidArgumentError("too many vertices");
  }
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!mesh.vertices[i].allFinite()) {
      return Invalid("not finite",
                     absl::StrCat("vertex ", i, " is ", VertexText(mesh.vertices[i])));
    }
  }
  const std::uint32_t nv = static_cast<std::uint32_t>(mesh.vertices.size());
  std::vector<bool> used(nv, false);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const auto& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) {
      if (t[k] >= nv) {
        return Invalid("index out of range", absl::StrCat("face ", f, " vertex ", k, " is ", t[k],
                                                          " (", nv, " vertices)"));
      }
      used[t[k]] = true;
    }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      return Invalid("degenerate face", absl::StrCat("face ", f, " repeats a vertex (", t[0], " ",
                                                     t[1], " ", t[2], ")"));
    }
  }
  for (std::uint32_t v = 0; v < nv; ++v) {
    if (!used[v]) return Invalid("unused vertex", absl::StrCat("vertex ", v, " is in no face"));
  }
  if (auto f = internal::FindCollinearFace(mesh)) {
    const auto& t = mesh.triangles[*f];
    return Invalid("degenerate face", absl::StrCat("face ", *f, " has collinear vertices ", t[0],
                                                   " ", t[1], " ", t[2]));
  }
  // Directed edges: each must appear once, with its reverse once (closed, manifold, oriented).
  absl::flat_hash_map<std::uint64_t, std::uint32_t> directed;  // edge -> face
  directed.reserve(mesh.triangles.size() * 3);
  for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f) {
    const auto& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      auto [it, inserted] = directed.emplace(EdgeKey(a, b), f);
      if (!inserted) {
        // Two faces traverse a->b: either three or more faces share the edge, or two faces
        // disagree on orientation.
        const bool reverse_too = directed.contains(EdgeKey(b, a));
        if (reverse_too) {
          return Invalid("not 2-manifold",
                         absl::StrCat("edge (", a, ", ", b, ") is shared by more than two faces (",
                                      it->second, ", ", f, ", ...)"));
        }
        return Invalid("not consistently oriented",
                       absl::StrCat("faces ", it->second, " and ", f, " both traverse edge (", a,
                                    ", ", b, ") from ", a, " to ", b));
      }
    }
  }
  for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f) {
    const auto& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      if (!directed.contains(EdgeKey(b, a))) {
        return Invalid("not closed", absl::StrCat("edge (", a, ", ", b, ") of face ", f,
                                                  " is on a border (no face on its other side)"));
      }
    }
  }
  // Vertex manifoldness: the faces around each vertex form one fan. Walk each fan through the
  // map "outgoing edge (v, a) of face f -> next outgoing edge around v".
  absl::flat_hash_map<std::uint64_t, std::uint32_t> next_around;  // (v, a) -> b, face (v, a, b)
  std::vector<std::uint32_t> degree(nv, 0);
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = t[k], a = t[(k + 1) % 3], b = t[(k + 2) % 3];
      next_around.emplace(EdgeKey(v, a), b);
      ++degree[v];
    }
  }
  std::vector<bool> visited(nv, false);
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = t[k];
      if (visited[v]) continue;
      visited[v] = true;
      // Face (v, a, b) is followed around v by the face across its edge (b, v), which holds
      // the outgoing edge (v, b). One fan visits all of v's faces.
      std::uint32_t a = t[(k + 1) % 3];
      std::uint32_t steps = 0;
      std::uint32_t cur = a;
      do {
        cur = next_around.at(EdgeKey(v, cur));
        ++steps;
      } while (cur != a && steps <= degree[v]);
      if (steps != degree[v]) {
        return Invalid("not 2-manifold",
                       absl::StrCat("vertex ", v, " ", VertexText(mesh.vertices[v]),
                                    " joins faces that do not form one fan (a pinch point)"));
      }
    }
  }
  return absl::OkStatus();
}

// The 12 triangles of the box [min, max], outward.
TriangleMesh BoxMesh(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(),
                            (i & 4) ? hi.z() : lo.z());
  }
  // Quads (counter-clockwise seen from outside), two triangles each.
  const std::uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                     {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

}  // namespace

absl::StatusOr<Solid> SolidFromMesh(TriangleMesh mesh, MeshRepairs* repairs) {
  // A prism whose footprint rings touch at points is pinched (not 2-manifold, or touching
  // itself) but bounds a regular region: it is rebuilt from its footprint instead of refused.
  auto pinched_prism = [&](absl::Status refusal) -> absl::StatusOr<Solid> {
    if (std::optional<Solid> prism = internal::PinchedPrismFromMesh(mesh)) {
      if (repairs != nullptr) repairs->rebuilt_as_prism = true;
      return *std::move(prism);
    }
    return refusal;
  };
  if (absl::Status s = CheckTopology(mesh); !s.ok()) {
    const bool pinch = absl::StartsWith(s.message(), "not 2-manifold");
    return pinch ? pinched_prism(s) : s;
  }
  if (auto pair = internal::FindSelfIntersection(mesh)) {
    return pinched_prism(Invalid("self-intersecting", absl::StrCat("faces ", pair->first, " and ",
                                                                   pair->second, " intersect")));
  }
  const bool flipped = internal::OrientToBoundVolume(&mesh);
  if (repairs != nullptr) repairs->reoriented = flipped;
  // A mesh that is a prism keeps its footprint for the prism path of Relate.
  if (std::optional<Prism> prism = internal::RecognizePrism(mesh)) {
    return Solid(Solid::Kind::kPrism, std::move(mesh), std::move(prism));
  }
  return Solid(Solid::Kind::kMesh, std::move(mesh));
}

absl::StatusOr<Solid> MakeBox(const Eigen::Vector3d& min, const Eigen::Vector3d& max) {
  if (!min.allFinite() || !max.allFinite()) {
    return Invalid("not finite", absl::StrCat("box ", VertexText(min), " to ", VertexText(max)));
  }
  for (int k = 0; k < 3; ++k) {
    if (!(min[k] < max[k])) {
      return Invalid("empty box",
                     absl::StrCat("min.", std::string(1, "xyz"[k]), " = ", min[k],
                                  " is not below max.", std::string(1, "xyz"[k]), " = ", max[k]));
    }
  }
  return Solid(Solid::Kind::kBox, BoxMesh(min, max));
}

absl::StatusOr<Solid> MakeOrientedBox(const Pose& center, const Eigen::Vector3d& half_extents) {
  if (!center.translation.allFinite() || !center.rotation.coeffs().allFinite() ||
      !half_extents.allFinite()) {
    return Invalid("not finite", "oriented box centre, rotation or half extents");
  }
  if (!(half_extents.array() > 0).all()) {
    return Invalid("empty box", absl::StrCat("half extents ", VertexText(half_extents),
                                             " must all be positive"));
  }
  if (std::abs(center.rotation.norm() - 1) > 1e-6) {
    return Invalid("not a unit quaternion", "oriented box rotation");
  }
  const TriangleMesh m = BoxMesh(-half_extents, half_extents);
  const Eigen::Quaterniond q = center.rotation.normalized();
  if (q.x() == 0 && q.y() == 0 && q.z() == 0) {
    return Solid(Solid::Kind::kBox,
                 BoxMesh(center.translation - half_extents, center.translation + half_extents));
  }
  std::vector<Eigen::Vector3d> corners;
  for (const auto& v : m.vertices) corners.push_back(q * v + center.translation);
  return Solid(Solid::Kind::kConvex, internal::ConvexHullMesh(corners));
}

absl::StatusOr<Solid> MakeConvexHull(const std::vector<Eigen::Vector3d>& points) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      return Invalid("not finite", absl::StrCat("point ", i, " is ", VertexText(points[i])));
    }
  }
  if (points.size() < 4) {
    return Invalid("degenerate hull",
                   absl::StrCat(points.size(), " points (a hull needs 4 not in one plane)"));
  }
  if (auto mesh = internal::QuickhullMesh(points)) {
    return Solid(Solid::Kind::kConvex, *std::move(mesh));
  }
  // No volume, as Quickhull judged (or, should it ever be, its faces inconsistent): exactly.
  if (internal::AllCoplanar(points)) {
    return Invalid("degenerate hull",
                   absl::StrCat("all ", points.size(), " points lie in one plane (no volume)"));
  }
  return Solid(Solid::Kind::kConvex, internal::CgalConvexHullMesh(points));
}

absl::StatusOr<Solid> MakeExtrudedPolygon(std::vector<Polygon2> polygons, double z_min,
                                          double z_max) {
  if (!std::isfinite(z_min) || !std::isfinite(z_max)) {
    return Invalid("not finite", absl::StrCat("heights ", z_min, " to ", z_max));
  }
  if (!(z_min < z_max)) {
    return Invalid("empty extrusion",
                   absl::StrCat("z_min = ", z_min, " is not below z_max = ", z_max));
  }
  for (std::size_t p = 0; p < polygons.size(); ++p) {
    auto check = [&](const Ring2& ring, std::string name) -> absl::Status {
      for (std::size_t i = 0; i < ring.size(); ++i) {
        if (!ring[i].allFinite()) {
          return Invalid("not finite", absl::StrCat("polygon ", p, " ", name, " point ", i));
        }
      }
      return absl::OkStatus();
    };
    if (auto s = check(polygons[p].outer, "outer ring"); !s.ok()) return s;
    for (std::size_t h = 0; h < polygons[p].holes.size(); ++h) {
      if (auto s = check(polygons[p].holes[h], absl::StrCat("hole ", h)); !s.ok()) return s;
    }
  }
  if (absl::Status s = internal::ValidateFootprint(polygons); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("invalid footprint: ", s.message()));
  }
  // Outer rings counter-clockwise, holes clockwise: the solid is left of every edge.
  for (Polygon2& p : polygons) {
    if (!internal::IsCounterClockwise(p.outer)) std::reverse(p.outer.begin(), p.outer.end());
    for (Ring2& h : p.holes) {
      if (internal::IsCounterClockwise(h)) std::reverse(h.begin(), h.end());
    }
  }
  TriangleMesh m = internal::ExtrudeFootprint(polygons, z_min, z_max);
  const bool pinched = internal::ResolvePinches(&m);
  if (pinched) internal::OrientToBoundVolume(&m);
  Prism prism{std::move(polygons), z_min, z_max};
  return Solid(Solid::Kind::kPrism, std::move(m), std::move(prism), pinched);
}

absl::StatusOr<Solid> MakeFrustum(const Pose& apex, double hfov, double vfov, double near,
                                  double far) {
  if (!apex.translation.allFinite() || !apex.rotation.coeffs().allFinite() ||
      !std::isfinite(hfov) || !std::isfinite(vfov) || !std::isfinite(near) || !std::isfinite(far)) {
    return Invalid("not finite", "frustum apex, fields of view or distances");
  }
  if (!(hfov > 0 && hfov < M_PI) || !(vfov > 0 && vfov < M_PI)) {
    return Invalid("field of view out of range",
                   absl::StrCat("hfov = ", hfov, ", vfov = ", vfov, " (radians, in (0, pi))"));
  }
  if (!(near >= 0 && far > near)) {
    return Invalid("distances out of range",
                   absl::StrCat("near = ", near, ", far = ", far, " (0 <= near < far)"));
  }
  const double th = std::tan(hfov / 2), tv = std::tan(vfov / 2);
  const Eigen::Quaterniond q = apex.rotation.normalized();
  std::vector<Eigen::Vector3d> corners;
  auto add_rectangle = [&](double d) {
    for (int sy : {-1, 1}) {
      for (int sz : {-1, 1})
        corners.push_back(q * Eigen::Vector3d(d, sy * d * th, sz * d * tv) + apex.translation);
    }
  };
  if (near == 0) {
    corners.push_back(apex.translation);
  } else {
    add_rectangle(near);
  }
  add_rectangle(far);
  return Solid(Solid::Kind::kConvex, internal::ConvexHullMesh(corners));
}

}  // namespace qstrr::geometry
