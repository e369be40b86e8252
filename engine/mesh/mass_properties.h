// Mass, centre of mass and inertia of a solid bounded by a triangle mesh, in the harness's two
// physics conventions (docs/protocol.md §2.2, §2.6).
#pragma once

#include <Eigen/Core>

namespace atlas {

/// Mass properties of one rigid body in the mesh's own frame.
struct MassProperties {
  double mass = 0;                                    ///< kg
  double volume = 0;                                  ///< m^3 (as the convention counts it)
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      ///< centre of mass, mesh coordinates
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< kg m^2, about `com`, mesh axes
  int capped_loops = 0;  ///< boundary loops closed to make an open surface a solid (profile exact)
};

/// Physically correct mass properties from signed divergence-theorem integrals.
///   V  #V by 3 vertex positions, F  #F by 3 triangles (outward winding; a mesh wound inside out
///   as a whole is read as the same solid). Cavities (inner shells wound inward) are subtracted.
MassProperties exact_mass_properties(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, double density);

/// What Atlas3D's Warp 1.0.2 run used: Warp's mesh inertia (tetrahedra fanned from the vertex
/// mean, unsigned volumes, 4-point quadrature, inertia about the vertex mean) with only the centre
/// of mass overwritten by the signed-volume centroid about `about` (inertia not shifted).
MassProperties atlas3d_mass_properties(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, double density,
                                       const Eigen::Vector3d& about = Eigen::Vector3d::Zero());

/// The signed-volume centroid about + sum_f s_f (a+b+c)/4 / sum_f s_f, s_f = ((a x b) . c) / 6,
/// with the vertices a, b, c taken relative to `about` (Atlas3D's centre-of-mass formula; the
/// point matters only for open surfaces). The vertex mean when the signed volume is zero.
Eigen::Vector3d signed_volume_centroid(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                                       const Eigen::Vector3d& about = Eigen::Vector3d::Zero());

}  // namespace atlas
