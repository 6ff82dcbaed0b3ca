#include "geometry/mass_properties.h"

#include <array>
#include <cstdint>

#include "Eigen/Core"
#include "Eigen/Geometry"
#include "gtest/gtest.h"

namespace qstrr::geometry {
namespace {

// A box [0, size] (before `transform`), 12 triangles counter-clockwise seen from outside.
TriangleMesh Box(const Eigen::Vector3d& size,
                 const Eigen::Isometry3d& transform = Eigen::Isometry3d::Identity()) {
  TriangleMesh mesh;
  for (int i = 0; i < 8; ++i) {
    // Vertex i has x = bit 0, y = bit 1, z = bit 2.
    Eigen::Vector3d corner((i & 1) * size.x(), ((i >> 1) & 1) * size.y(),
                           ((i >> 2) & 1) * size.z());
    mesh.vertices.push_back(transform * corner);
  }
  mesh.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                    {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return mesh;
}

// The inertia of a solid box of mass m and sides a, b, c about its centre, on its own axes.
Eigen::Matrix3d BoxInertia(double m, const Eigen::Vector3d& s) {
  return Eigen::Vector3d(s.y() * s.y() + s.z() * s.z(), s.x() * s.x() + s.z() * s.z(),
                         s.x() * s.x() + s.y() * s.y())
             .asDiagonal() *
         (m / 12);
}

TriangleMesh Append(TriangleMesh a, const TriangleMesh& b) {
  const auto offset = static_cast<std::uint32_t>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (std::array<std::uint32_t, 3> t : b.triangles) {
    a.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  }
  return a;
}

TEST(MassPropertiesTest, UnitCube) {
  MassProperties p = ComputeMassProperties(Box(Eigen::Vector3d::Ones()), 1000);
  EXPECT_NEAR(p.volume, 1, 1e-15);
  EXPECT_NEAR(p.mass, 1000, 1e-12);
  EXPECT_LT((p.center_of_mass - Eigen::Vector3d::Constant(0.5)).norm(), 1e-15);
  EXPECT_LT((p.inertia - Eigen::Matrix3d::Identity() * (1000.0 / 6)).norm(), 1e-11);
}

TEST(MassPropertiesTest, TranslatedRotatedBox) {
  const Eigen::Vector3d size(2, 0.5, 3);
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -0.5).normalized()).toRotationMatrix();
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() = r;
  transform.translation() = Eigen::Vector3d(-4, 7.5, 2);
  const double density = 2700;  // aluminium
  MassProperties p = ComputeMassProperties(Box(size, transform), density);
  const double mass = density * size.prod();
  EXPECT_NEAR(p.volume, size.prod(), 1e-13);
  EXPECT_NEAR(p.mass, mass, 1e-9);
  EXPECT_LT((p.center_of_mass - transform * (0.5 * size)).norm(), 1e-13);
  const Eigen::Matrix3d expected = r * BoxInertia(mass, size) * r.transpose();
  EXPECT_LT((p.inertia - expected).norm(), 1e-12 * expected.norm()) << p.inertia << "\n\n"
                                                                    << expected;
  EXPECT_LT((p.inertia - p.inertia.transpose()).norm(), 1e-12 * expected.norm());
}

TEST(MassPropertiesTest, Tetrahedron) {
  // The corner of the unit cube: V = 1/6, centre (1/4, 1/4, 1/4); about the centre,
  // int x^2 = 1/60 - V/16 = 1/160 and int xy = 1/120 - V/16 = -1/480.
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  MassProperties p = ComputeMassProperties(mesh, 6);
  EXPECT_NEAR(p.volume, 1.0 / 6, 1e-15);
  EXPECT_NEAR(p.mass, 1, 1e-15);
  EXPECT_LT((p.center_of_mass - Eigen::Vector3d::Constant(0.25)).norm(), 1e-15);
  Eigen::Matrix3d expected;
  expected << 1.0 / 80, 1.0 / 480, 1.0 / 480,  //
      1.0 / 480, 1.0 / 80, 1.0 / 480,          //
      1.0 / 480, 1.0 / 480, 1.0 / 80;
  EXPECT_LT((p.inertia - 6 * expected).norm(), 1e-15);
}

TEST(MassPropertiesTest, AccurateFarFromTheOrigin) {
  // Integrals about the origin would lose about 12 of the 16 digits here (x^2 ~ 1e12 minus
  // m c^2 ~ 1e12): the result would be off by ~1e-4.
  const Eigen::Vector3d size(1, 2, 0.5);
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  transform.translation() = Eigen::Vector3d(1e6, -1e6, 1e6);
  MassProperties p = ComputeMassProperties(Box(size, transform), 1);
  EXPECT_NEAR(p.volume, 1, 1e-9);
  EXPECT_LT((p.center_of_mass - transform * (0.5 * size)).norm(), 1e-9);
  const Eigen::Matrix3d expected =
      transform.linear() * BoxInertia(1, size) * transform.linear().transpose();
  EXPECT_LT((p.inertia - expected).norm(), 1e-9);
}

TEST(MassPropertiesTest, TwoComponentsAdd) {
  const Eigen::Vector3d a_size(1, 1, 1), b_size(2, 1, 1);
  const Eigen::Vector3d b_at(5, 0, 0);
  TriangleMesh mesh =
      Append(Box(a_size), Box(b_size, Eigen::Isometry3d(Eigen::Translation3d(b_at))));
  MassProperties p = ComputeMassProperties(mesh, 1);
  EXPECT_NEAR(p.volume, 3, 1e-14);
  // Centres (0.5, 0.5, 0.5) of mass 1 and (6, 0.5, 0.5) of mass 2.
  const Eigen::Vector3d ca(0.5, 0.5, 0.5), cb(6, 0.5, 0.5);
  const Eigen::Vector3d c = (1 * ca + 2 * cb) / 3;
  EXPECT_LT((p.center_of_mass - c).norm(), 1e-14);
  auto shifted = [&](double m, const Eigen::Vector3d& size, const Eigen::Vector3d& at) {
    const Eigen::Vector3d d = at - c;
    return Eigen::Matrix3d(BoxInertia(m, size) +
                           m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  const Eigen::Matrix3d expected = shifted(1, a_size, ca) + shifted(2, b_size, cb);
  EXPECT_LT((p.inertia - expected).norm(), 1e-13);
}

TEST(MassPropertiesTest, InwardComponentIsACavity) {
  TriangleMesh inner = Box(Eigen::Vector3d::Ones(),
                           Eigen::Isometry3d(Eigen::Translation3d(Eigen::Vector3d::Ones())));
  for (auto& t : inner.triangles) std::swap(t[1], t[2]);
  MassProperties p = ComputeMassProperties(Append(Box(Eigen::Vector3d::Constant(3)), inner), 1);
  EXPECT_NEAR(p.volume, 26, 1e-13);
  EXPECT_LT((p.center_of_mass - Eigen::Vector3d::Constant(1.5)).norm(), 1e-14);
  const Eigen::Matrix3d expected =
      BoxInertia(27, Eigen::Vector3d::Constant(3)) - BoxInertia(1, Eigen::Vector3d::Ones());
  EXPECT_LT((p.inertia - expected).norm(), 1e-12);
}

TEST(MassPropertiesTest, EmptyAndFlatMeshes) {
  MassProperties empty = ComputeMassProperties(TriangleMesh{}, 1);
  EXPECT_EQ(empty.volume, 0);
  EXPECT_EQ(empty.center_of_mass, Eigen::Vector3d::Zero());
  // A two-sided square encloses nothing.
  TriangleMesh flat;
  flat.vertices = {{0, 0, 1}, {2, 0, 1}, {2, 2, 1}, {0, 2, 1}};
  flat.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 2, 1}, {0, 3, 2}};
  MassProperties p = ComputeMassProperties(flat, 1);
  EXPECT_EQ(p.volume, 0);
  EXPECT_EQ(p.mass, 0);
  EXPECT_EQ(p.center_of_mass, Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(p.inertia, Eigen::Matrix3d::Zero());
}

}  // namespace
}  // namespace qstrr::geometry
