#include "methods/atlas3d/l_stand.h"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include <Eigen/Geometry>
#include <ceres/jet.h>

#include "engine/mesh/boundary_loops.h"
#include "engine/sim/build_sim_model.h"
#include "engine/sim/placed_body.h"
#include "engine/sim/simulate.h"
#include "engine/sim/step_loop.h"
#include "methods/atlas3d/mass_properties_vjp.h"

namespace atlas {
namespace {

// The state as 13 numbers: x_com, q (x y z w), v, w.
using StateVec = Eigen::Matrix<double, 13, 1>;

// What the forward run keeps for the reverse pass.
struct Recording {
  SimModel<double> model;
  std::vector<SimState<double>> states;         // s_0 .. s_N
  std::vector<int> touched;                     // candidate columns touching, step after step
  std::vector<size_t> offsets;                  // step k's columns: touched[offsets[k] .. offsets[k+1])
  std::vector<ContactWrench<double>> wrenches;  // step k's summed contact force and torque
  double max_depth = 0;
};

// Keeps every state, summed wrench and touching column of the run (the reverse pass needs them).
struct Recorder : StepObserver {
  static constexpr bool kRecordTouches = true;
  Recording* rec;
  long steps;
  Recorder(Recording* r, long n) : rec(r), steps(n) {}
  void restart() {
    rec->states.resize(1);
    rec->wrenches.clear();
    rec->offsets.assign(1, 0);
    rec->touched.clear();
  }
  void on_step(long k, const ContactWrench<double>& c, const SimState<double>& after, const ContactScratch& scratch) {
    rec->wrenches.push_back(c);
    rec->states.push_back(after);
    rec->offsets.push_back(scratch.touched.size());
    if (k + 1 == steps) rec->touched = scratch.touched;  // the run's touching columns, step after step
  }
};

// The recorded run of `placed` from rest for `steps` steps, on the hull-band candidates where the
// platform allows it, falling back to every vertex (the one stepping loop's rule).
Recording forward(const Mesh& placed, const MassProperties& mp, const StandSettings& st, double band, long steps,
                  ClusterHierarchy* hull_layout) {
  Recording r{
      build_sim_model(placed, mp, st.profile, st.platform, ContactSet::kAuto, band, hull_layout), {}, {}, {0}, {}, 0.0};
  r.wrenches.reserve(static_cast<size_t>(steps));
  r.states.reserve(static_cast<size_t>(steps) + 1);
  r.offsets.reserve(static_cast<size_t>(steps) + 1);
  // From the mesh's pose, its lowest vertex a thickness inside the contact shell: the lifted start
  // of PlacedBody::start would put that vertex on the contact law's kink (d = 0), where L_stand
  // has no derivative. The two starts differ by 1e-5 m.
  r.states.push_back(rest_state(r.model));
  SimSettings sim;
  sim.dt = st.dt;
  sim.sample_dt = st.dt;
  sim.T = static_cast<double>(steps) * st.dt;
  Recorder recorder(&r, steps);
  std::optional<SimModel<double>> all;
  bool fell_back = false;
  const LoopEnd end = step_loop_with_fallback(
      r.model,
      [&]() -> const SimModel<double>& {
        all = build_sim_model(placed, mp, st.profile, st.platform, ContactSet::kAll, band);
        return *all;
      },
      band, r.states.front(), sim, recorder, &fell_back);
  if (end.diverged)
    throw std::runtime_error(placed.source + ": L_stand simulation diverged at t = " + std::to_string(end.t) + " s");
  if (end.unstable)
    throw IntegrationUnstable(placed.source +
                              ": L_stand: " + integration_unstable_message(mp.mass, r.model.height, st.dt, end));
  if (fell_back) r.model = std::move(*all);
  r.max_depth = end.max_depth;
  return r;
}

// The contact law's value f(vel, n, d) and its 3 x 7 Jacobian over (vel, n, d), from Jets. On a
// plane the normal is the same everywhere, so only (vel, d) are seeded and the n columns are zero.
struct LawJacobian {
  Eigen::Vector3d f;
  Eigen::Matrix<double, 3, 7> J;
};

LawJacobian law_jacobian(const ContactMaterial& mat, const Eigen::Vector3d& vel, const Eigen::Vector3d& n, double d,
                         bool normal_varies) {
  LawJacobian out;
  out.J.setZero();
  if (normal_varies) {
    using J7 = ceres::Jet<double, 7>;
    Eigen::Matrix<J7, 3, 1> velj, nj;
    for (int i = 0; i < 3; ++i) {
      velj[i] = J7(vel[i], i);
      nj[i] = J7(n[i], 3 + i);
    }
    const Eigen::Matrix<J7, 3, 1> fj = contact_force<J7>(mat, velj, nj, J7(d, 6));
    for (int i = 0; i < 3; ++i) {
      out.f[i] = fj[i].a;
      out.J.row(i) = fj[i].v.transpose();
    }
  } else {
    using J4 = ceres::Jet<double, 4>;
    Eigen::Matrix<J4, 3, 1> velj, nj;
    for (int i = 0; i < 3; ++i) {
      velj[i] = J4(vel[i], i);
      nj[i] = J4(n[i]);
    }
    const Eigen::Matrix<J4, 3, 1> fj = contact_force<J4>(mat, velj, nj, J4(d, 3));
    for (int i = 0; i < 3; ++i) {
      out.f[i] = fj[i].a;
      out.J.block<1, 3>(i, 0) = fj[i].v.head<3>().transpose();
      out.J(i, 6) = fj[i].v[3];
    }
  }
  return out;
}

/// What the reverse pass carries from step to step: the state's adjoint, and dL/d of the
/// parameters the steps share (the candidates' body-frame points, the mass, the inertia).
struct Adjoints {
  StateVec state = StateVec::Zero();
  Eigen::MatrixX3d points;  ///< dL/dc per contact candidate
  double mass = 0;
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

using J3 = ceres::Jet<double, 3>;
using J4 = ceres::Jet<double, 4>;
using J10 = ceres::Jet<double, 10>;
using J19 = ceres::Jet<double, 19>;

/// L = ||R(q_N) - I||_F^2 of the last state, and its adjoint on q_N (the rest of the state's is 0).
StateVec terminal_adjoint(const Eigen::Quaterniond& q_end, double* value) {
  StateVec adjoint = StateVec::Zero();
  Eigen::Quaternion<J4> q;
  for (int k = 0; k < 4; ++k) q.coeffs()[k] = J4(q_end.coeffs()[k], k);
  const J4 L = (q.toRotationMatrix() - Eigen::Matrix<J4, 3, 3>::Identity()).squaredNorm();
  *value = L.a;
  adjoint.segment<4>(3) = L.v;
  return adjoint;
}

/// The linear half of step k (v1 = v + dt (F / m + g), x1 = x + dt v1), pulled back by hand:
/// into the step's state adjoint and the force's (g_wrench.head), and onto the mass.
void pull_back_linear_half(const SimModel<double>& m, const ContactWrench<double>& wrench, double dt,
                           const StateVec& adjoint, StateVec& g_state, Eigen::Matrix<double, 6, 1>& g_wrench,
                           double& g_mass) {
  const Eigen::Vector3d g_v1 = adjoint.segment<3>(7) + dt * adjoint.head<3>();
  g_state.head<3>() = adjoint.head<3>();
  g_state.segment<3>(7) = g_v1;
  g_wrench.head<3>() = (dt / m.mass) * g_v1;
  g_mass -= dt / (m.mass * m.mass) * wrench.force.dot(g_v1);
}

/// The angular half of step k, pulled back through Jets over (q 4, w 3, torque 3) and, with
/// `through_inertia`, the inertia (9): into the step's state adjoint, the torque's (g_wrench.tail)
/// and the inertia's.
void pull_back_angular_half(const SimModel<double>& m, const SimState<double>& s, const ContactWrench<double>& wrench,
                            double dt, bool through_inertia, const StateVec& adjoint, StateVec& g_state,
                            Eigen::Matrix<double, 6, 1>& g_wrench, Eigen::Matrix3d& g_inertia) {
  auto angular = [&](auto seed_inertia) {
    using J = std::conditional_t<decltype(seed_inertia)::value, J19, J10>;
    Eigen::Quaternion<J> q;
    Eigen::Matrix<J, 3, 1> w, tau;
    for (int i = 0; i < 4; ++i) q.coeffs()[i] = J(s.q.coeffs()[i], i);
    for (int i = 0; i < 3; ++i) {
      w[i] = J(s.w[i], 4 + i);
      tau[i] = J(wrench.torque[i], 7 + i);
    }
    if constexpr (decltype(seed_inertia)::value) {
      Eigen::Matrix<J, 3, 3> I;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) I(r, c) = J(m.inertia_body(r, c), 10 + 3 * r + c);
      const Eigen::Matrix<J, 3, 3> I_inv = I.inverse();
      integrate_angular(I, I_inv, m.angular_damping, tau, dt, q, w);
    } else {
      integrate_angular(m.inertia_body, m.inv_inertia_body, m.angular_damping, tau, dt, q, w);
    }
    decltype(q.coeffs()[0].v) g = decltype(q.coeffs()[0].v)::Zero();
    for (int i = 0; i < 4; ++i) g += adjoint[3 + i] * q.coeffs()[i].v;
    for (int i = 0; i < 3; ++i) g += adjoint[10 + i] * w[i].v;
    g_state.segment<4>(3) = g.template head<4>();
    g_state.segment<3>(10) = g.template segment<3>(4);
    g_wrench.tail<3>() = g.template segment<3>(7);
    if constexpr (decltype(seed_inertia)::value)
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) g_inertia(r, c) += g[10 + 3 * r + c];
  };
  if (through_inertia) {
    angular(std::true_type{});
  } else {
    angular(std::false_type{});
  }
}

/// Step k's contacts, pulled back from the wrench's adjoint into the state's and the candidates'.
/// The nonlinear pieces get their Jacobians from Jets: the geometry at the world point p = x + R c
/// (3 variables: contact point, normal, depth) and the law f(vel, n, d) (7, or 4 on a plane); the
/// kinematics between them (r = point - x, vel = v + w x r, torque r x f) are linear or bilinear
/// and pulled back by hand. R(q)'s adjoint goes to q through a 4-variable Jet once per step.
void pull_back_contacts(const Recording& rec, size_t k, const Eigen::Matrix<double, 6, 1>& g_wrench, StateVec& g_state,
                        Eigen::MatrixX3d& g_points) {
  const SimModel<double>& m = rec.model;
  const SimState<double>& s = rec.states[k];
  const Eigen::Matrix3d R = s.q.toRotationMatrix();
  const size_t begin = rec.offsets[k], end = rec.offsets[k + 1];
  const bool normal_varies = m.platform.kind != Platform::Kind::kPlane;
  Eigen::Matrix3d g_R = Eigen::Matrix3d::Zero();
  const Eigen::Vector3d g_force = g_wrench.head<3>(), g_torque = g_wrench.tail<3>();
  for (size_t t = begin; t < end; ++t) {
    const int col = rec.touched[t];
    const Eigen::Vector3d c = m.contact_points.col(col);
    Eigen::Matrix<J3, 3, 1> pj;
    const Eigen::Vector3d p = s.x_com + R * c;
    for (int i = 0; i < 3; ++i) pj[i] = J3(p[i], i);
    const ContactPoint<J3> geo = contact_at<J3>(m.platform, m.thickness, pj);
    const Eigen::Vector3d pc(geo.point[0].a, geo.point[1].a, geo.point[2].a);
    const Eigen::Vector3d n(geo.n[0].a, geo.n[1].a, geo.n[2].a);
    const Eigen::Vector3d r = pc - s.x_com;
    const Eigen::Vector3d vel = s.v + s.w.cross(r);
    const LawJacobian law = law_jacobian(m.material, vel, n, geo.d.a, normal_varies);
    const Eigen::Vector3d& f = law.f;
    // torque = r x f
    const Eigen::Vector3d g_f = g_force + g_torque.cross(r);
    Eigen::Vector3d g_r = f.cross(g_torque);
    // f = law(vel, n, d)
    const Eigen::Matrix<double, 7, 1> g_law = law.J.transpose() * g_f;
    const Eigen::Vector3d g_vel = g_law.head<3>();
    // vel = v + w x r
    g_state.segment<3>(7) += g_vel;
    g_state.segment<3>(10) += r.cross(g_vel);
    g_r += g_vel.cross(s.w);
    // r = point - x
    g_state.head<3>() -= g_r;
    // (point, n, d) = geometry(p)
    Eigen::Vector3d g_p = g_law[6] * geo.d.v;
    for (int i = 0; i < 3; ++i) g_p += g_r[i] * geo.point[i].v + g_law[3 + i] * geo.n[i].v;
    // p = x + R c
    g_state.head<3>() += g_p;
    g_R += g_p * c.transpose();
    g_points.row(col) += (R.transpose() * g_p).transpose();
  }
  if (end > begin) {  // R(q)'s adjoint onto q
    Eigen::Quaternion<J4> qj;
    for (int i = 0; i < 4; ++i) qj.coeffs()[i] = J4(s.q.coeffs()[i], i);
    const Eigen::Matrix<J4, 3, 3> Rj = qj.toRotationMatrix();
    Eigen::Matrix<double, 4, 1> gq = Eigen::Matrix<double, 4, 1>::Zero();
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) gq += g_R(a, b) * Rj(a, b).v;
    g_state.segment<4>(3) += gq;
  }
}

/// Step k of the reverse pass: the adjoint of s_{k+1} becomes that of s_k, and the parameters'
/// adjoints grow by the step's share (the integrator's halves, then every contact of the step).
void reverse_step(const Recording& rec, size_t k, double dt, bool through_inertia, Adjoints& a) {
  const SimState<double>& s = rec.states[k];
  const ContactWrench<double>& wrench = rec.wrenches[k];
  StateVec g_state = StateVec::Zero();
  Eigen::Matrix<double, 6, 1> g_wrench;
  pull_back_linear_half(rec.model, wrench, dt, a.state, g_state, g_wrench, a.mass);
  pull_back_angular_half(rec.model, s, wrench, dt, through_inertia, a.state, g_state, g_wrench, a.inertia);
  pull_back_contacts(rec, k, g_wrench, g_state, a.points);
  a.state = g_state;
}

/// The gradient on the vertices of `placed` from the reverse pass's adjoints. The candidates are
/// c_i = X_i - com; the body starts at rest with x_com = com and q = identity; the centre of mass
/// (and, differentiated, mass and inertia) depends on every vertex through the profile's mass
/// properties.
void vertex_gradient(const Mesh& placed, const SimModel<double>& m, const StandSettings& st, bool through_inertia,
                     const Adjoints& a, Eigen::MatrixX3d& gradient) {
  Eigen::Vector3d g_com = a.state.head<3>();
  for (Eigen::Index col = 0; col < m.contact_points.cols(); ++col) {
    gradient.row(m.contact_vertex[static_cast<size_t>(col)]) += a.points.row(col);
    g_com -= a.points.row(col).transpose();
  }
  if (st.profile.mass != MassConvention::kExact) {
    signed_volume_centroid_vjp(placed.V, placed.F, g_com, gradient, placed.centroid_origin);
    return;
  }
  // An open surface is weighed capped (mass_properties): each cap's centre is the mean of its
  // loop, so its gradient is shared out over the loop's vertices.
  const Mesh solid = cap_boundary_loops(placed);
  Eigen::MatrixX3d g = Eigen::MatrixX3d::Zero(solid.V.rows(), 3);
  exact_mass_properties_vjp(solid.V, solid.F, st.profile.density, through_inertia ? a.mass : 0.0, g_com,
                            through_inertia ? a.inertia : Eigen::Matrix3d::Zero(), g);
  const Eigen::Index n = placed.V.rows();
  gradient += g.topRows(n);
  Eigen::Index cap = n;
  for (const std::vector<int>& loop : boundary_loops(placed.F)) {
    if (loop.size() < 3) continue;
    for (int v : loop) gradient.row(v) += g.row(cap) / double(loop.size());
    ++cap;
  }
}

}  // namespace

LossValue L_stand(const Mesh& placed, const StandSettings& st, ClusterHierarchy* hull_layout) {
  const long steps = std::lround(st.T / st.dt);
  if (!(st.dt > 0) || steps < 1 || std::abs(steps * st.dt - st.T) > 1e-9 * st.T)
    throw std::invalid_argument("L_stand: T = " + std::to_string(st.T) +
                                " s is not a positive whole number of dt = " + std::to_string(st.dt) + " s");
  // Mass and inertia are differentiated only in the exact profile, and only when not held.
  const bool through_inertia = st.profile.mass == MassConvention::kExact && !st.held_mass_inertia;
  MassProperties mp = mass_properties(placed, st.profile.mass, st.profile.density);
  if (st.held_mass_inertia) {
    mp.mass = st.held_mass_inertia->mass;
    mp.inertia = st.held_mass_inertia->inertia;
  }
  const Recording rec = forward(placed, mp, st, default_hull_band(placed), steps, hull_layout);
  LossValue out;
  Adjoints a;
  a.state = terminal_adjoint(rec.states.back().q, &out.value);
  a.points = Eigen::MatrixX3d::Zero(rec.model.contact_points.cols(), 3);
  for (long k = steps - 1; k >= 0; --k) reverse_step(rec, static_cast<size_t>(k), st.dt, through_inertia, a);
  out.gradient = Eigen::MatrixX3d::Zero(placed.V.rows(), 3);
  vertex_gradient(placed, rec.model, st, through_inertia, a, out.gradient);
  return out;
}

}  // namespace atlas
