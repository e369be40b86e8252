// One semi-implicit Euler step of Warp 1.0.2's integrate_bodies (docs/protocol.md §2.5), written once for any
// scalar type: double for simulation, a Jet when a caller differentiates through it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/sim/contact_forces.h"
#include "engine/sim/sim_model.h"
#include "engine/sim/sim_state.h"

namespace atlas {

/// The linear half of the step: v <- v + dt (F / m + g), then x <- x + dt v (massless: no gravity).
template <class T, class M>
void integrate_linear(const M& mass, const Eigen::Vector3d& gravity, const Eigen::Matrix<T, 3, 1>& force, double dt,
                      Eigen::Matrix<T, 3, 1>& x_com, Eigen::Matrix<T, 3, 1>& v) {
  using Vec3 = Eigen::Matrix<T, 3, 1>;
  const T h(dt);
  const bool dynamic = scalar_part(mass) > 0;
  const Vec3 g = dynamic ? Vec3(gravity.template cast<T>()) : Vec3::Zero();
  const T inv_mass = dynamic ? T(1) / T(mass) : T(0);
  v = v + h * (force * inv_mass + g);
  x_com = x_com + h * v;
}

/// The angular half: body-frame update with the gyroscopic term, ω_b <- ω_b + dt I⁻¹(τ_b - ω_b × I ω_b);
/// quaternion update with the new world angular velocity, normalised; angular damping last.
template <class T, class M>
void integrate_angular(const Eigen::Matrix<M, 3, 3>& inertia_body, const Eigen::Matrix<M, 3, 3>& inv_inertia_body,
                       double angular_damping, const Eigen::Matrix<T, 3, 1>& torque, double dt, Eigen::Quaternion<T>& q,
                       Eigen::Matrix<T, 3, 1>& w) {
  using Vec3 = Eigen::Matrix<T, 3, 1>;
  const T h(dt);
  const Eigen::Matrix<T, 3, 3> R = q.toRotationMatrix();
  const Eigen::Matrix<T, 3, 3> I = inertia_body.template cast<T>(), I_inv = inv_inertia_body.template cast<T>();
  const Vec3 wb = R.transpose() * w;
  const Vec3 tb = R.transpose() * torque - wb.cross(I * wb);
  const Vec3 w1 = R * (wb + h * (I_inv * tb));

  const Eigen::Quaternion<T> wq(T(0), w1.x(), w1.y(), w1.z());
  const Eigen::Quaternion<T> dq = wq * q;
  Eigen::Quaternion<T> q1;
  q1.coeffs() = q.coeffs() + (T(0.5) * h) * dq.coeffs();
  q1.normalize();
  q = q1;
  w = w1 * (T(1) - T(angular_damping) * h);
}

/// Advances `s` by `dt` under gravity and the given contact wrench (forces from the start-of-step
/// state): the linear half, then the angular half. The body's mass and inertia (about the centre
/// of mass, body axes) are scalars of their own type, so a caller can differentiate them too.
template <class T, class M>
SimState<T> integrate_rigid(const M& mass, const Eigen::Matrix<M, 3, 3>& inertia_body,
                            const Eigen::Matrix<M, 3, 3>& inv_inertia_body, const Eigen::Vector3d& gravity,
                            double angular_damping, const SimState<T>& s, const ContactWrench<T>& c, double dt) {
  SimState<T> n = s;
  integrate_linear(mass, gravity, c.force, dt, n.x_com, n.v);
  integrate_angular(inertia_body, inv_inertia_body, angular_damping, c.torque, dt, n.q, n.w);
  return n;
}

/// integrate_rigid with the model's mass properties and constants.
template <class T>
SimState<T> integrate(const SimModel<T>& m, const SimState<T>& s, const ContactWrench<T>& c, double dt) {
  return integrate_rigid(m.mass, m.inertia_body, m.inv_inertia_body, m.gravity, m.angular_damping, s, c, dt);
}

/// One full step: contact forces at the current state, then integration.
template <class T>
SimState<T> step(const SimModel<T>& m, const SimState<T>& s, double dt) {
  return integrate(m, s, contact_forces(m, s), dt);
}

}  // namespace atlas
