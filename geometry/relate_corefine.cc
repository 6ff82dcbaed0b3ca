// CGAL translation unit: the exact relation of two surfaces that touch, by one corefinement with
// exact constructions (Epeck) and the classification of its patches. The costly path: used only
// when the surfaces meet without crossing properly.
#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <exception>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "geometry/internal/cgal_mesh.h"
#include "geometry/internal/relate_internal.h"

namespace qstrr::geometry::internal {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

struct PatchClasses {
  bool inside = false;            // some patch lies in the other solid's interior
  bool outside = false;           // some patch lies outside it
  bool on_same_side = false;      // some patch lies on the other's surface, both solids behind it
  bool on_opposite_side = false;  // ... with the solids on opposite sides
};

K::Vector_3 Normal(const Mesh& m, Mesh::Face_index f) {
  auto h = m.halfedge(f);
  const Point& a = m.point(m.source(h));
  const Point& b = m.point(m.target(h));
  const Point& c = m.point(m.target(m.next(h)));
  return CGAL::cross_product(b - a, c - a);
}

// Classifies every patch of `m` (faces between intersection edges) against the solid bounded by
// `other`, by the centroid of one face per patch: after corefinement a patch meets the other
// surface only along its border, or lies in it.
PatchClasses Classify(Mesh& m, Mesh::Property_map<Mesh::Edge_index, bool> constrained,
                      const Mesh& other) {
  auto patch = m.add_property_map<Mesh::Face_index, std::size_t>("f:patch", 0).first;
  const std::size_t n =
      PMP::connected_components(m, patch, PMP::parameters::edge_is_constrained_map(constrained));
  std::vector<Mesh::Face_index> representative(n, Mesh::null_face());
  for (Mesh::Face_index f : m.faces()) {
    if (representative[patch[f]] == Mesh::null_face()) representative[patch[f]] = f;
  }
  const Tree tree(faces(other).first, faces(other).second, other);
  CGAL::Side_of_triangle_mesh<Mesh, K, CGAL::Default, Tree> side(tree);
  PatchClasses classes;
  for (Mesh::Face_index f : representative) {
    auto h = m.halfedge(f);
    const Point c =
        CGAL::centroid(m.point(m.source(h)), m.point(m.target(h)), m.point(m.target(m.next(h))));
    switch (side(c)) {
      case CGAL::ON_BOUNDED_SIDE:
        classes.inside = true;
        break;
      case CGAL::ON_UNBOUNDED_SIDE:
        classes.outside = true;
        break;
      case CGAL::ON_BOUNDARY: {
        // Coplanar with a face of `other` that holds the centroid: compare the normals.
        std::vector<Tree::Primitive_id> holders;
        tree.all_intersected_primitives(c, std::back_inserter(holders));
        const K::Vector_3 n = Normal(m, f);
        for (Mesh::Face_index g : holders) {
          const K::Vector_3 ng = Normal(other, g);
          if (CGAL::cross_product(n, ng) != CGAL::NULL_VECTOR) continue;  // not coplanar
          (CGAL::scalar_product(n, ng) > 0 ? classes.on_same_side : classes.on_opposite_side) =
              true;
          break;
        }
        break;
      }
    }
  }
  return classes;
}

}  // namespace

absl::StatusOr<Rcc8> RelateByCorefinement(const TriangleMesh& a, const TriangleMesh& b) {
  try {
    Mesh ma = ToSurfaceMesh<Point>(a);
    Mesh mb = ToSurfaceMesh<Point>(b);
    auto ca = ma.add_property_map<Mesh::Edge_index, bool>("e:constrained", false).first;
    auto cb = mb.add_property_map<Mesh::Edge_index, bool>("e:constrained", false).first;
    PMP::corefine(ma, mb, PMP::parameters::edge_is_constrained_map(ca),
                  PMP::parameters::edge_is_constrained_map(cb));
    const PatchClasses pa = Classify(ma, ca, mb);
    const PatchClasses pb = Classify(mb, cb, ma);
    const bool overlap = pa.inside || pb.inside || pa.on_same_side || pb.on_same_side;
    if (!overlap) return Rcc8::kEC;
    const bool a_in_b = !pa.outside && !pa.on_opposite_side && !pb.inside;
    const bool b_in_a = !pb.outside && !pb.on_opposite_side && !pa.inside;
    if (a_in_b && b_in_a) return Rcc8::kEQ;
    if (a_in_b) return Rcc8::kTPP;
    if (b_in_a) return Rcc8::kTPPi;
    return Rcc8::kPO;
  } catch (const std::exception& e) {
    return absl::InternalError(absl::StrCat("relate: corefinement failed: ", e.what()));
  }
}

}  // namespace qstrr::geometry::internal
