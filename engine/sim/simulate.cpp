#include "engine/sim/simulate.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "engine/sim/step_loop.h"

namespace atlas {
namespace {

// n such that n * unit == total, or -1 when total is not a whole multiple of unit.
long whole_multiple(double total, double unit) {
  const double ratio = total / unit;
  const long n = std::lround(ratio);
  return std::abs(ratio - static_cast<double>(n)) < 1e-6 ? n : -1;
}

}  // namespace

LoopShape loop_shape(const SimSettings& settings) {
  if (!(settings.dt > 0)) throw std::invalid_argument("dt must be positive");
  const long stride = whole_multiple(settings.sample_dt, settings.dt);
  const long samples = whole_multiple(settings.T, settings.sample_dt);
  if (stride < 1)
    throw std::invalid_argument("sample step " + std::to_string(settings.sample_dt) +
                                " s is not a whole number of dt = " + std::to_string(settings.dt) + " s");
  if (samples < 1)
    throw std::invalid_argument("T = " + std::to_string(settings.T) + " s is not a whole number of sample steps " +
                                std::to_string(settings.sample_dt) + " s");
  return {stride, samples};
}

SimState<double> rest_state(const SimModel<double>& m) {
  SimState<double> s;
  s.x_com = m.com_body;
  return s;
}

TrajectoryRecorder::TrajectoryRecorder(const SimState<double>& s0, const SimSettings& settings) : s0_(s0) {
  const size_t n = static_cast<size_t>(loop_shape(settings).samples) + 1;
  trajectory.t.reserve(n);
  trajectory.states.reserve(n);
  restart();
}

void TrajectoryRecorder::restart() {
  trajectory.t.clear();
  trajectory.states.clear();
  trajectory.t.push_back(0.0);
  trajectory.states.push_back(s0_);
}

bool TrajectoryRecorder::on_sample(long /*k*/, double t, const SimState<double>& s) {
  trajectory.t.push_back(t);
  trajectory.states.push_back(s);
  return true;
}

double kinetic_energy(const SimModel<double>& m, const SimState<double>& s) {
  const Eigen::Vector3d w_body = s.q.conjugate() * s.w;
  return 0.5 * m.mass * s.v.squaredNorm() + 0.5 * w_body.dot(m.inertia_body * w_body);
}

double energy_gain(const SimModel<double>& m, const SimState<double>& s0, const SimState<double>& s) {
  return kinetic_energy(m, s) - kinetic_energy(m, s0) - m.mass * m.gravity.dot(s.x_com - s0.x_com);
}

std::string integration_unstable_message(double mass, double height, double dt, const LoopEnd& end, double stable_dt) {
  char bound[160] = "";
  if (stable_dt > 0)
    std::snprintf(bound, sizeof bound,
                  " is stable for this body up to dt = %.3g s (kd n dt / m < 2 and "
                  "dt sqrt(ke n / m) < 2, each halved)",
                  stable_dt);
  else
    std::snprintf(bound, sizeof bound, " is unstable when kd n dt / m > 2 or dt sqrt(ke n / m) > 2");
  char text[720];
  std::snprintf(text, sizeof text,
                "integration_unstable at t = %g s: a body of %.4g kg and %.4g m height rose %.3g m above its start "
                "and gained %.3g J that no force supplies, at dt = %g s; the likely cause is a body too light for "
                "that step: the explicit penalty contact%s; take --dt auto (the stable step) or scale the mesh "
                "with --extent 1",
                end.t, mass, height, end.rise, end.energy_gain, dt, bound);
  return text;
}

void TrajectoryRecorder::finish(const LoopEnd& end) {
  if (end.diverged)
    throw std::runtime_error("simulation diverged (non-finite state) at t = " + std::to_string(end.t) + " s");
  if (end.unstable)
    throw IntegrationUnstable("integration_unstable at t = " + std::to_string(end.t) + " s: the body rose " +
                              std::to_string(end.rise) + " m and gained " + std::to_string(end.energy_gain) +
                              " J that no force supplies");
  trajectory.steps = static_cast<int>(end.steps);
  trajectory.max_depth = end.max_depth;
  trajectory.max_active = end.max_active;
}

Trajectory simulate(const SimModel<double>& m, const SimState<double>& s0, const SimSettings& settings) {
  TrajectoryRecorder recorder(s0, settings);
  recorder.finish(step_loop(m, s0, settings, recorder));
  return std::move(recorder.trajectory);
}

}  // namespace atlas
