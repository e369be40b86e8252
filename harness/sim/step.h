// One semi-implicit Euler step of Warp 1.0.2's integrate_bodies (SPEC §2), written once for any
// scalar type: double for simulation, a Jet when a caller differentiates through it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim/contact_forces.h"
#include "sim/sim_model.h"
#include "sim/sim_state.h"

namespace atlas {

/// Advances `s` by `dt` under gravity and the given contact wrench (forces from the start-of-step
/// state): linear velocity then position; body-frame angular update with the gyroscopic term;
/// quaternion update with the new world angular velocity; angular damping last.
template <class T>
SimState<T> integrate(const SimModel<T>& m, const SimState<T>& s, const ContactWrench<T>& c, double dt) {
  using Vec3 = Eigen::Matrix<T, 3, 1>;
  SimState<T> n;
  const T h(dt);
  const bool dynamic = m.mass > T(0);
  const Vec3 g = dynamic ? Vec3(m.gravity.template cast<T>()) : Vec3::Zero();
  const T inv_mass = dynamic ? T(1) / m.mass : T(0);
  n.v = s.v + h * (c.force * inv_mass + g);
  n.x_com = s.x_com + h * n.v;

  const Eigen::Matrix<T, 3, 3> R = s.q.toRotationMatrix();
  const Vec3 wb = R.transpose() * s.w;
  const Vec3 tb = R.transpose() * c.torque - wb.cross(m.inertia_body * wb);
  const Vec3 w1 = R * (wb + h * (m.inv_inertia_body * tb));

  const Eigen::Quaternion<T> wq(T(0), w1.x(), w1.y(), w1.z());
  const Eigen::Quaternion<T> dq = wq * s.q;
  Eigen::Quaternion<T> q1;
  q1.coeffs() = s.q.coeffs() + (T(0.5) * h) * dq.coeffs();
  q1.normalize();
  n.q = q1;
  n.w = w1 * (T(1) - T(m.angular_damping) * h);
  return n;
}

/// One full step: contact forces at the current state, then integration.
template <class T>
SimState<T> step(const SimModel<T>& m, const SimState<T>& s, double dt) {
  return integrate(m, s, contact_forces(m, s), dt);
}

}  // namespace atlas
