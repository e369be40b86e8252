// Reverse-mode products of the mass properties with respect to the vertices: given how a loss
// changes with the mass, the centre of mass and the inertia, how it changes with every vertex.
#pragma once

#include <Eigen/Core>

namespace atlas {

/// Adds (dc/dV)^T g_com to `grad` for c = signed_volume_centroid(V, F, about) (Atlas3D's centre
/// of mass about the fixed point `about`; the vertex mean when the signed volume is zero).
///   V  #V by 3, F  #F by 3, g_com  dL/dc, grad  #V by 3 (accumulated into)
void signed_volume_centroid_vjp(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Eigen::Vector3d& g_com,
                                Eigen::MatrixX3d& grad, const Eigen::Vector3d& about = Eigen::Vector3d::Zero());

/// Adds the vertex gradient of g_mass dm + g_com . dc + <g_inertia, dI> to `grad`, for the mass,
/// centre of mass and inertia (about the centre of mass) of exact_mass_properties(V, F, density).
void exact_mass_properties_vjp(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, double density, double g_mass,
                               const Eigen::Vector3d& g_com, const Eigen::Matrix3d& g_inertia, Eigen::MatrixX3d& grad);

}  // namespace atlas
