// Quickhull against CGAL's convex_hull_3: the same vertices in general position, the same volume
// always, every point on the inner side of every face, a closed sphere of non-degenerate faces.
#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <tuple>

#include "Eigen/Geometry"
#include "geometry/internal/cgal_ops.h"
#include "geometry/mass_properties.h"
#include "gtest/gtest.h"

namespace qstrr::geometry::internal {
namespace {

using Cloud = std::vector<Eigen::Vector3d>;

std::set<std::tuple<double, double, double>> VertexSet(const TriangleMesh& m) {
  std::set<std::tuple<double, double, double>> out;
  for (const auto& v : m.vertices) out.emplace(v.x(), v.y(), v.z());
  return out;
}

// What every hull of `points` must be, whichever algorithm made it.
void ExpectHullOf(const TriangleMesh& hull, const Cloud& points, double volume) {
  // Closed, 2-manifold, genus 0: every directed edge once, its reverse once; V - E + F = 2.
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const auto& t : hull.triangles) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_TRUE(edges.emplace(t[k], t[(k + 1) % 3]).second) << "directed edge twice";
    }
  }
  for (const auto& [a, b] : edges) EXPECT_TRUE(edges.count({b, a})) << "open edge " << a << b;
  EXPECT_EQ(2 * hull.vertices.size(), hull.triangles.size() + 4);
  EXPECT_EQ(FindCollinearFace(hull), std::nullopt);
  // Vertices from the cloud; the cloud on the inner side of every face (to rounding).
  std::set<std::tuple<double, double, double>> cloud;
  double scale = 0;
  for (const auto& p : points) {
    cloud.emplace(p.x(), p.y(), p.z());
    scale = std::max(scale, p.cwiseAbs().maxCoeff());
  }
  for (const auto& v : hull.vertices) EXPECT_TRUE(cloud.count({v.x(), v.y(), v.z()}));
  for (const auto& t : hull.triangles) {
    const Eigen::Vector3d& a = hull.vertices[t[0]];
    const Eigen::Vector3d n = (hull.vertices[t[1]] - a).cross(hull.vertices[t[2]] - a).normalized();
    double worst = -std::numeric_limits<double>::infinity();
    for (const auto& p : points) worst = std::max(worst, n.dot(p - a));
    EXPECT_LE(worst, 1e-12 * (scale + 1));
  }
  EXPECT_NEAR(ComputeMassProperties(hull, 1).volume, volume, 1e-9 * volume);
}

Cloud Uniform(std::mt19937& rng, int n, const Eigen::Vector3d& at, double size) {
  std::uniform_real_distribution<float> u(0, static_cast<float>(size));
  Cloud out;
  for (int i = 0; i < n; ++i) {
    // float32 as OPIs come, offset as in a building's frame
    out.emplace_back(static_cast<float>(at.x() + u(rng)), static_cast<float>(at.y() + u(rng)),
                     static_cast<float>(at.z() + u(rng)));
  }
  return out;
}

TEST(QuickhullTest, MatchesCgalInGeneralPosition) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0, 1);
  for (int seed = 0; seed < 40; ++seed) {
    std::vector<Cloud> clouds;
    clouds.push_back(Uniform(rng, 2000, {12.5, -40, 0.75}, 0.4));
    clouds.push_back(Uniform(rng, 50 + 13 * seed, {0, 0, 0}, 1));
    Cloud sphere, gauss;
    for (int i = 0; i < 500; ++i) {
      Eigen::Vector3d d(g(rng), g(rng), g(rng));
      gauss.push_back(d);
      sphere.push_back(Eigen::Vector3d(100, 200, 3) + d.normalized());  // all extreme
    }
    clouds.push_back(sphere);
    clouds.push_back(gauss);
    for (const Cloud& cloud : clouds) {
      auto quick = QuickhullMesh(cloud);
      ASSERT_TRUE(quick.has_value()) << "seed " << seed;
      const TriangleMesh cgal = CgalConvexHullMesh(cloud);
      EXPECT_EQ(VertexSet(*quick), VertexSet(cgal)) << "seed " << seed;
      ExpectHullOf(*quick, cloud, ComputeMassProperties(cgal, 1).volume);
    }
  }
}

TEST(QuickhullTest, GridWithCoplanarAndCollinearPoints) {
  // A 5 x 5 x 5 grid: every face's plane holds 25 points, every edge 5; the hull is the cube.
  Cloud grid;
  for (int x = 0; x < 5; ++x) {
    for (int y = 0; y < 5; ++y) {
      for (int z = 0; z < 5; ++z) grid.emplace_back(x * 0.25, y * 0.25, z * 0.25 - 3);
    }
  }
  std::shuffle(grid.begin(), grid.end(), std::mt19937(3));
  auto hull = QuickhullMesh(grid);
  ASSERT_TRUE(hull.has_value());
  ExpectHullOf(*hull, grid, 1.0);
  for (const auto& v : hull->vertices) {
    // on the cube's boundary: some coordinate at its least or greatest
    const bool boundary =
        v.x() == 0 || v.x() == 1 || v.y() == 0 || v.y() == 1 || v.z() == -3 || v.z() == -2;
    EXPECT_TRUE(boundary) << v.transpose();
  }
  const auto corners = VertexSet(CgalConvexHullMesh(grid));
  for (const auto& c : corners) EXPECT_TRUE(VertexSet(*hull).count(c));
}

TEST(QuickhullTest, PointsOnTheSurfaceOfABoxAndRepeated) {
  // As a scanner sees a box: points on its faces only, each twice (float32 duplicates).
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  Cloud cloud;
  for (int i = 0; i < 3000; ++i) {
    Eigen::Vector3d p(u(rng) * 0.6, u(rng) * 0.4, u(rng) * 0.3);
    const int axis = i % 3;
    const double extent[3] = {0.6, 0.4, 0.3};
    p[axis] = (i / 3) % 2 ? extent[axis] : 0;
    cloud.push_back(p);
    cloud.push_back(p);
  }
  for (double x : {0.0, 0.6}) {
    for (double y : {0.0, 0.4}) {
      for (double z : {0.0, 0.3}) cloud.emplace_back(x, y, z);
    }
  }
  auto hull = QuickhullMesh(cloud);
  ASSERT_TRUE(hull.has_value());
  ExpectHullOf(*hull, cloud, 0.6 * 0.4 * 0.3);
  EXPECT_EQ(VertexSet(CgalConvexHullMesh(cloud)).size(), 8u);  // the corners
  for (const auto& c : VertexSet(CgalConvexHullMesh(cloud))) {
    EXPECT_TRUE(VertexSet(*hull).count(c));
  }
}

TEST(QuickhullTest, HugeAndTinyCoordinates) {
  std::mt19937 rng(5);
  for (double scale : {1e150, 1e-150}) {
    Cloud cloud = Uniform(rng, 300, {0, 0, 0}, 1);
    for (auto& p : cloud) p *= scale;
    const TriangleMesh cgal = CgalConvexHullMesh(cloud);
    EXPECT_FALSE(cgal.triangles.empty()) << scale;
    auto quick = QuickhullMesh(cloud);
    ASSERT_TRUE(quick.has_value()) << scale;
    EXPECT_EQ(VertexSet(*quick), VertexSet(cgal)) << scale;
  }
}

TEST(QuickhullTest, NoVolumeGivesNothing) {
  EXPECT_FALSE(QuickhullMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}).has_value());
  EXPECT_FALSE(QuickhullMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {3, 2, 0}}).has_value());
  EXPECT_FALSE(QuickhullMesh({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}}).has_value());
  EXPECT_FALSE(QuickhullMesh({{1, 2, 3}, {1, 2, 3}, {1, 2, 3}, {1, 2, 3}}).has_value());
}

TEST(QuickhullTest, SmallestHullIsATetrahedron) {
  const Cloud cloud = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.1, 0.1, 0.1}};
  auto hull = QuickhullMesh(cloud);
  ASSERT_TRUE(hull.has_value());
  EXPECT_EQ(hull->vertices.size(), 4u);
  ExpectHullOf(*hull, cloud, 1.0 / 6);
}

}  // namespace
}  // namespace qstrr::geometry::internal
