// Vector-Jacobian products of the pieces of one simulation step (engine/sim/step.h and the contact
// law of engine/sim/contact_forces.h), written out by hand for L_stand's reverse pass: each takes
// the adjoint of a piece's output and returns the adjoints of its inputs, for the cost of a few
// evaluations of the piece instead of a Jacobian.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/sim/physics_profile.h"

namespace atlas {

/// The adjoint of quaternion q (coefficients x y z w, as Eigen stores them) from the adjoint
/// `g_R` of R = q.toRotationMatrix() (Eigen's formula, which does not assume |q| = 1).
Eigen::Vector4d rotation_vjp(const Eigen::Quaterniond& q, const Eigen::Matrix3d& g_R);

/// The contact law f = contact_force(mat, vel, n, d) at one touching point, and the adjoints of
/// its inputs for the adjoint `g_f` of f (the branches taken are those of the forward law).
struct ContactLawVjp {
  Eigen::Vector3d f;      ///< the force, N
  Eigen::Vector3d g_vel;  ///< dL/dvel
  Eigen::Vector3d g_n;    ///< dL/dn
  double g_d = 0;         ///< dL/dd
};
ContactLawVjp contact_law_vjp(const ContactMaterial& mat, const Eigen::Vector3d& vel, const Eigen::Vector3d& n,
                              double d, const Eigen::Vector3d& g_f);

/// What the angular half of a step (integrate_angular) passes back: the adjoints of the start
/// quaternion (x y z w; all but the part through R(q)), of R(q) itself (for the caller to add its
/// own uses of the same rotation to and pull onto q once, with rotation_vjp), of the angular
/// velocity and the torque, and of the body inertia (zero unless asked for).
struct AngularVjp {
  Eigen::Vector4d g_q = Eigen::Vector4d::Zero();
  Eigen::Matrix3d g_R = Eigen::Matrix3d::Zero();
  Eigen::Vector3d g_w = Eigen::Vector3d::Zero();
  Eigen::Vector3d g_torque = Eigen::Vector3d::Zero();
  Eigen::Matrix3d g_inertia = Eigen::Matrix3d::Zero();  ///< through I and I^-1 = inverse(I) both
};

/// The pullback of integrate_angular(I, I_inv, damping, torque, dt, q, w) from the adjoints of the
/// q and w it leaves (`g_q1`, `g_w1`). With `through_inertia`, I_inv is taken as inverse(I) and
/// the inertia's adjoint is filled.
AngularVjp angular_step_vjp(const Eigen::Matrix3d& inertia, const Eigen::Matrix3d& inv_inertia, double angular_damping,
                            const Eigen::Vector3d& torque, double dt, const Eigen::Quaterniond& q,
                            const Eigen::Vector3d& w, const Eigen::Vector4d& g_q1, const Eigen::Vector3d& g_w1,
                            bool through_inertia);

}  // namespace atlas
