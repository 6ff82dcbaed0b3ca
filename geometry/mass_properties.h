// The mass properties of a solid bounded by a triangle mesh of uniform density: volume, mass,
// centre of mass and inertia tensor, exact for the polyhedron (no sampling or voxels), for
// physics engines and for the reasoner's questions about what is heavy or would tip over.
#ifndef QSTRR_GEOMETRY_MASS_PROPERTIES_H_
#define QSTRR_GEOMETRY_MASS_PROPERTIES_H_

#include "Eigen/Core"
#include "geometry/mesh.h"

namespace qstrr::geometry {

struct MassProperties {
  double volume = 0;                                         // m^3
  double mass = 0;                                           // kg
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();  // m, in the mesh frame
  // kg m^2, about the centre of mass, on the axes of the mesh frame:
  // I = density * integral of (|r|^2 Id - r r^T) dV with r measured from the centre of mass, so
  // the products of inertia off the diagonal carry the minus sign (I_xy = -density * int x y).
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

// Computes the mass properties of the solid that `mesh` bounds, with `density` in kg/m^3 and the
// vertices in metres, by the divergence theorem: the volume integrals of 1, x, y, z, x^2, y^2,
// z^2, xy, yz and zx become exact sums over the triangles (B. Mirtich, "Fast and accurate
// computation of polyhedral mass properties", 1996, in D. Eberly's form, "Polygonal mass
// properties", Geometric Tools). The integrals are taken about the centre of the mesh's bounding
// box, so that the rounding error depends on the mesh's size and not on how far it is from the
// origin.
//
// \pre `mesh` is closed (every edge shared by exactly two triangles, in opposite directions) and
//      oriented outward (counter-clockwise seen from outside). Several closed components add up;
//      a closed component oriented inward counts as a cavity (negative volume), and an open mesh
//      gives meaningless numbers. Nothing is checked here: validate the mesh first.
//
// The density is uniform; mass and inertia are linear in it. A mesh that bounds no volume
// (empty, or flat) gives volume, mass and inertia 0 and the centre of its bounding box (the
// origin for an empty mesh) as the centre of mass.
MassProperties ComputeMassProperties(const TriangleMesh& mesh, double density);

}  // namespace qstrr::geometry

#endif  // QSTRR_GEOMETRY_MASS_PROPERTIES_H_
