#include "methods/atlas3d/l_stand.h"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include <Eigen/Geometry>
#include <ceres/jet.h>

#include "engine/mesh/boundary_loops.h"
#include "engine/parallel/task_pool.h"
#include "engine/sim/build_sim_model.h"
#include "engine/sim/placed_body.h"
#include "engine/sim/simulate.h"
#include "engine/sim/step_loop.h"
#include "methods/atlas3d/mass_properties_vjp.h"
#include "methods/atlas3d/step_vjp.h"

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
};

// Keeps every state, summed wrench and touching column of the run (the reverse pass needs them).
struct Recorder : StepObserver {
  static constexpr bool kRecordTouches = true;
  Recording* rec;
  long steps;
  Recorder(Recording* r, long n) : rec(r), steps(n) {}
  void on_step(long k, const ContactWrench<double>& c, const SimState<double>& after, const ContactScratch& scratch) {
    rec->wrenches.push_back(c);
    rec->states.push_back(after);
    rec->offsets.push_back(scratch.touched.size());
    if (k + 1 == steps) rec->touched = scratch.touched;  // the run's touching columns, step after step
  }
};

/// The whole number of dt steps in T; throws std::invalid_argument when T is not one.
long stand_steps(const StandSettings& st) {
  const long steps = std::lround(st.T / st.dt);
  if (!(st.dt > 0) || steps < 1 || std::abs(steps * st.dt - st.T) > 1e-9 * st.T)
    throw std::invalid_argument("L_stand: T = " + std::to_string(st.T) +
                                " s is not a positive whole number of dt = " + std::to_string(st.dt) + " s");
  return steps;
}

/// The body L_stand simulates. With mass and inertia held in profile atlas3d only the centre of
/// mass is the iterate's (one pass over the faces); otherwise the profile's mass properties.
MassProperties stand_mass_properties(const Mesh& placed, const StandSettings& st) {
  if (st.held_mass_inertia && st.profile.mass == MassConvention::kAtlas3d) {
    MassProperties mp;
    mp.mass = st.held_mass_inertia->mass;
    mp.volume = mp.mass / st.profile.density;  // the held body's, for the model's solidity check
    mp.inertia = st.held_mass_inertia->inertia;
    mp.com = signed_volume_centroid(placed.V, placed.F, placed.centroid_origin);
    return mp;
  }
  MassProperties mp = mass_properties(placed, st.profile.mass, st.profile.density);
  if (st.held_mass_inertia) {
    mp.mass = st.held_mass_inertia->mass;
    mp.inertia = st.held_mass_inertia->inertia;
  }
  return mp;
}

/// Runs `model` of `placed` from rest for `steps` steps of st.dt, telling `observer` every step;
/// throws for a run that diverged or was flagged integration_unstable.
template <class Observer>
LoopEnd stand_run(const Mesh& placed, const SimModel<double>& model, const StandSettings& st, long steps,
                  const SimState<double>& start, Observer& observer) {
  SimSettings sim;
  sim.dt = st.dt;
  sim.sample_dt = st.dt;
  sim.T = static_cast<double>(steps) * st.dt;
  const LoopEnd end = step_loop(model, start, sim, observer);
  if (end.diverged)
    throw std::runtime_error(placed.source + ": L_stand simulation diverged at t = " + std::to_string(end.t) + " s");
  if (end.unstable)
    throw IntegrationUnstable(placed.source +
                              ": L_stand: " + integration_unstable_message(model.mass, model.height, st.dt, end));
  return end;
}

/// The model L_stand simulates: every vertex a contact candidate (the touching set, and so the run,
/// is the hull-band set's), the clustering refit from `layout` when one is kept.
SimModel<double> stand_model(const Mesh& placed, const MassProperties& mp, const StandSettings& st,
                             CandidateLayout* layout) {
  return build_sim_model(placed, mp, st.profile, st.platform, ContactSet::kAll, default_hull_band(placed), layout);
}

/// The body's mass properties, and the kept layout fit around `placed` at the same time (on the
/// task pool's two threads when it has them: neither needs the other).
MassProperties weigh_and_fit(const Mesh& placed, const StandSettings& st, CandidateLayout* layout) {
  MassProperties mp;
  parallel_for(layout != nullptr ? 2 : 1, [&](size_t k) {
    if (k == 0)
      mp = stand_mass_properties(placed, st);
    else
      fit_candidate_layout(placed, *layout);
  });
  return mp;
}

// The recorded run of `placed` from rest for `steps` steps.
Recording forward(const Mesh& placed, const StandSettings& st, long steps, CandidateLayout* layout) {
  const MassProperties mp = weigh_and_fit(placed, st, layout);
  Recording r{stand_model(placed, mp, st, layout), {}, {}, {0}, {}};
  r.wrenches.reserve(static_cast<size_t>(steps));
  r.states.reserve(static_cast<size_t>(steps) + 1);
  r.offsets.reserve(static_cast<size_t>(steps) + 1);
  // From the mesh's pose, its lowest vertex a thickness inside the contact shell: the lifted start
  // of PlacedBody::start would put that vertex on the contact law's kink (d = 0), where L_stand
  // has no derivative. The two starts differ by 1e-5 m.
  r.states.push_back(rest_state(r.model));
  Recorder recorder(&r, steps);
  stand_run(placed, r.model, st, steps, r.states.front(), recorder);
  return r;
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

/// Step k's contacts, pulled back from the wrench's adjoint into the state's and the candidates',
/// and into `g_R`, the adjoint of the step's rotation R(q). The geometry at the world point
/// p = x + R c (contact point, normal, depth) is pulled back in closed form on a plane and through a
/// 3-variable Jet elsewhere; the law and the kinematics around it (r = point - x, vel = v + w x r,
/// torque r x f) by hand.
void pull_back_contacts(const Recording& rec, size_t k, const Eigen::Matrix<double, 6, 1>& g_wrench, StateVec& g_state,
                        Eigen::MatrixX3d& g_points, Eigen::Matrix3d& g_R) {
  const SimModel<double>& m = rec.model;
  const SimState<double>& s = rec.states[k];
  const Eigen::Matrix3d R = s.q.toRotationMatrix();
  const size_t begin = rec.offsets[k], end = rec.offsets[k + 1];
  const Eigen::Vector3d g_force = g_wrench.head<3>(), g_torque = g_wrench.tail<3>();
  const bool plane = m.platform.kind == Platform::Kind::kPlane;
  for (size_t t = begin; t < end; ++t) {
    const int col = rec.touched[t];
    const Eigen::Vector3d c = m.contact_points.col(col);
    const Eigen::Vector3d p = s.x_com + R * c;
    // The geometry at p: on a plane the normal is constant, the point is p - thickness n and the
    // depth (point - platform point) . n, so d(point)/dp = I and d(depth)/dp = n; elsewhere the
    // Jacobians come from a 3-variable Jet.
    Eigen::Vector3d pc, n;
    double depth = 0;
    std::optional<ContactPoint<J3>> geo;
    if (plane) {
      n = m.platform.normal;
      pc = p - m.thickness * n;
      depth = m.platform.signed_distance(pc);
    } else {
      Eigen::Matrix<J3, 3, 1> pj;
      for (int i = 0; i < 3; ++i) pj[i] = J3(p[i], i);
      geo = contact_at<J3>(m.platform, m.thickness, pj);
      pc = Eigen::Vector3d(geo->point[0].a, geo->point[1].a, geo->point[2].a);
      n = Eigen::Vector3d(geo->n[0].a, geo->n[1].a, geo->n[2].a);
      depth = geo->d.a;
    }
    const Eigen::Vector3d r = pc - s.x_com;
    const Eigen::Vector3d vel = s.v + s.w.cross(r);
    // torque = r x f, so f's adjoint is the force's plus the torque's share
    const Eigen::Vector3d g_f = g_force + g_torque.cross(r);
    const ContactLawVjp law = contact_law_vjp(m.material, vel, n, depth, g_f);
    Eigen::Vector3d g_r = law.f.cross(g_torque);
    // vel = v + w x r
    g_state.segment<3>(7) += law.g_vel;
    g_state.segment<3>(10) += r.cross(law.g_vel);
    g_r += law.g_vel.cross(s.w);
    // r = point - x
    g_state.head<3>() -= g_r;
    // (point, n, d) = geometry(p)
    Eigen::Vector3d g_p;
    if (plane) {
      g_p = law.g_d * n + g_r;
    } else {
      g_p = law.g_d * geo->d.v;
      for (int i = 0; i < 3; ++i) g_p += g_r[i] * geo->point[i].v + law.g_n[i] * geo->n[i].v;
    }
    // p = x + R c
    g_state.head<3>() += g_p;
    g_R += g_p * c.transpose();
    g_points.row(col) += (R.transpose() * g_p).transpose();
  }
}

/// Step k of the reverse pass: the adjoint of s_{k+1} becomes that of s_k, and the parameters'
/// adjoints grow by the step's share (the integrator's halves, then every contact of the step;
/// R(q)'s adjoint from both is pulled onto q once).
void reverse_step(const Recording& rec, size_t k, double dt, bool through_inertia, Adjoints& a) {
  const SimModel<double>& m = rec.model;
  const SimState<double>& s = rec.states[k];
  const ContactWrench<double>& wrench = rec.wrenches[k];
  StateVec g_state = StateVec::Zero();
  Eigen::Matrix<double, 6, 1> g_wrench;
  pull_back_linear_half(m, wrench, dt, a.state, g_state, g_wrench, a.mass);
  const AngularVjp ang = angular_step_vjp(m.inertia_body, m.inv_inertia_body, m.angular_damping, wrench.torque, dt, s.q,
                                          s.w, a.state.segment<4>(3), a.state.segment<3>(10), through_inertia);
  g_state.segment<4>(3) = ang.g_q;
  g_state.segment<3>(10) = ang.g_w;
  g_wrench.tail<3>() = ang.g_torque;
  if (through_inertia) a.inertia += ang.g_inertia;
  Eigen::Matrix3d g_R = ang.g_R;
  pull_back_contacts(rec, k, g_wrench, g_state, a.points, g_R);
  g_state.segment<4>(3) += rotation_vjp(s.q, g_R);
  a.state = g_state;
}

/// The gradient on the vertices of `placed` from the reverse pass's adjoints. The candidates are
/// c_i = X_i - com; the body starts at rest with x_com = com and q = identity; the centre of mass
/// (and, differentiated, mass and inertia) depends on every vertex through the profile's mass
/// properties.
void vertex_gradient(const Mesh& placed, const SimModel<double>& m, const StandSettings& st, bool through_inertia,
                     const Adjoints& a, Eigen::MatrixX3d& gradient) {
  // Column by column into the vertices, then onto the centre of mass in vertex order, so that the
  // sum does not depend on how the candidates were clustered.
  for (Eigen::Index col = 0; col < m.contact_points.cols(); ++col)
    gradient.row(m.contact_vertex[static_cast<size_t>(col)]) += a.points.row(col);
  Eigen::Vector3d g_com = a.state.head<3>();
  for (Eigen::Index v = 0; v < gradient.rows(); ++v) g_com -= gradient.row(v).transpose();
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

LossValue L_stand(const Mesh& placed, const StandSettings& st, CandidateLayout* layout) {
  const long steps = stand_steps(st);
  // Mass and inertia are differentiated only in the exact profile, and only when not held.
  const bool through_inertia = st.profile.mass == MassConvention::kExact && !st.held_mass_inertia;
  const Recording rec = forward(placed, st, steps, layout);
  LossValue out;
  Adjoints a;
  a.state = terminal_adjoint(rec.states.back().q, &out.value);
  a.points = Eigen::MatrixX3d::Zero(rec.model.contact_points.cols(), 3);
  for (long k = steps - 1; k >= 0; --k) reverse_step(rec, static_cast<size_t>(k), st.dt, through_inertia, a);
  out.gradient = Eigen::MatrixX3d::Zero(placed.V.rows(), 3);
  vertex_gradient(placed, rec.model, st, through_inertia, a, out.gradient);
  return out;
}

double L_stand_value(const Mesh& placed, const StandSettings& st, CandidateLayout* layout) {
  const long steps = stand_steps(st);
  const SimModel<double> model = stand_model(placed, weigh_and_fit(placed, st, layout), st, layout);
  StepObserver nothing_kept;
  const LoopEnd end = stand_run(placed, model, st, steps, rest_state(model), nothing_kept);
  double value = 0;
  terminal_adjoint(end.state.q, &value);
  return value;
}

}  // namespace atlas
