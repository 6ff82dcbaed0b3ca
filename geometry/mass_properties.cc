#include "geometry/mass_properties.h"

#include <array>
#include <cstdint>

#include "Eigen/Core"
#include "Eigen/Geometry"

namespace qstrr::geometry {
namespace {

// Eberly's subexpressions for one coordinate w of a triangle's three vertices: f1, f2 and f3
// are the sums of its monomials of degree 1, 2 and 3, g0..g2 enter the mixed products.
struct Sub {
  double f1, f2, f3, g0, g1, g2;
};

Sub Subexpressions(double w0, double w1, double w2) {
  const double t0 = w0 + w1;
  const double t1 = w0 * w0;
  const double t2 = t1 + w1 * t0;
  Sub s;
  s.f1 = t0 + w2;
  s.f2 = t2 + w2 * s.f1;
  s.f3 = w0 * t1 + w1 * t2 + w2 * s.f2;
  s.g0 = s.f2 + w0 * (s.f1 + w0);
  s.g1 = s.f2 + w1 * (s.f1 + w1);
  s.g2 = s.f2 + w2 * (s.f1 + w2);
  return s;
}

}  // namespace

MassProperties ComputeMassProperties(const TriangleMesh& mesh, double density) {
  MassProperties result;
  if (mesh.vertices.empty()) return result;
  const Aabb box = BoundingBox(mesh);
  const Eigen::Vector3d reference = 0.5 * (box.min + box.max);

  // Integrals over the solid of 1, x, y, z, x^2, y^2, z^2, xy, yz, zx, with x, y, z measured
  // from `reference`, each times 6, 24, 24, 24, 60, 60, 60, 120, 120, 120.
  std::array<double, 10> integral{};
  for (const std::array<std::uint32_t, 3>& t : mesh.triangles) {
    const Eigen::Vector3d p0 = mesh.vertices[t[0]] - reference;
    const Eigen::Vector3d p1 = mesh.vertices[t[1]] - reference;
    const Eigen::Vector3d p2 = mesh.vertices[t[2]] - reference;
    const Eigen::Vector3d d = (p1 - p0).cross(p2 - p0);  // twice the area times the normal
    const Sub x = Subexpressions(p0.x(), p1.x(), p2.x());
    const Sub y = Subexpressions(p0.y(), p1.y(), p2.y());
    const Sub z = Subexpressions(p0.z(), p1.z(), p2.z());
    integral[0] += d.x() * x.f1;
    integral[1] += d.x() * x.f2;
    integral[2] += d.y() * y.f2;
    integral[3] += d.z() * z.f2;
    integral[4] += d.x() * x.f3;
    integral[5] += d.y() * y.f3;
    integral[6] += d.z() * z.f3;
    integral[7] += d.x() * (p0.y() * x.g0 + p1.y() * x.g1 + p2.y() * x.g2);
    integral[8] += d.y() * (p0.z() * y.g0 + p1.z() * y.g1 + p2.z() * y.g2);
    integral[9] += d.z() * (p0.x() * z.g0 + p1.x() * z.g1 + p2.x() * z.g2);
  }
  constexpr std::array<double, 10> kScale = {1.0 / 6,  1.0 / 24, 1.0 / 24,  1.0 / 24,  1.0 / 60,
                                             1.0 / 60, 1.0 / 60, 1.0 / 120, 1.0 / 120, 1.0 / 120};
  for (int i = 0; i < 10; ++i) integral[i] *= kScale[i];

  const double volume = integral[0];
  result.volume = volume;
  result.mass = density * volume;
  result.center_of_mass = reference;
  if (volume == 0) return result;
  // The centre of mass relative to `reference`, then the second moments moved to it (parallel
  // axis theorem); `c` is small, so little cancels.
  const Eigen::Vector3d c = Eigen::Vector3d(integral[1], integral[2], integral[3]) / volume;
  result.center_of_mass = reference + c;
  const double xx = integral[4] - volume * c.x() * c.x();
  const double yy = integral[5] - volume * c.y() * c.y();
  const double zz = integral[6] - volume * c.z() * c.z();
  const double xy = integral[7] - volume * c.x() * c.y();
  const double yz = integral[8] - volume * c.y() * c.z();
  const double zx = integral[9] - volume * c.z() * c.x();
  Eigen::Matrix3d& inertia = result.inertia;
  inertia << yy + zz, -xy, -zx,  //
      -xy, xx + zz, -yz,         //
      -zx, -yz, xx + yy;
  inertia *= density;
  return result;
}

}  // namespace qstrr::geometry
