#include "sim/simulate.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/step_loop.h"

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
  if (stride < 1) throw std::invalid_argument("sample step " + std::to_string(settings.sample_dt) + " s is not a whole number of dt = " + std::to_string(settings.dt) + " s");
  if (samples < 1) throw std::invalid_argument("T = " + std::to_string(settings.T) + " s is not a whole number of sample steps " + std::to_string(settings.sample_dt) + " s");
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

void TrajectoryRecorder::finish(const LoopEnd& end) {
  if (end.diverged)
    throw std::runtime_error("simulation diverged (non-finite state) at t = " + std::to_string(end.t) + " s");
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
