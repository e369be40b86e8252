// Running the stepper for a simulated duration and keeping the samples the metrics read.
#pragma once

#include <vector>

#include "engine/sim/sim_model.h"
#include "engine/sim/sim_state.h"

namespace atlas {

/// Run length and sampling. `sample_dt` must be a whole number of steps, and `T` of samples.
struct SimSettings {
  double dt = 1e-3;         ///< integration step, s
  double T = 2.0;           ///< simulated time, s
  double sample_dt = 0.02;  ///< spacing of the kept samples (TRD's quadrature step), s
};

/// States at t = 0, sample_dt, 2 sample_dt, ..., T, and what the contacts did on the way.
struct Trajectory {
  std::vector<double> t;
  std::vector<SimState<double>> states;
  int steps = 0;
  double max_depth = 0;  ///< deepest penetration seen, m
  int max_active = 0;    ///< most candidates touching in one step
};

/// The body at rest in its placed pose: rotation identity, centre of mass where the model has it.
SimState<double> rest_state(const SimModel<double>& m);

struct LoopEnd;

/// The step_loop observer that keeps the samples as a Trajectory.
class TrajectoryRecorder {
 public:
  static constexpr bool kRecordTouches = false;
  /// Ready to record a run of `settings` from `s0`.
  TrajectoryRecorder(const SimState<double>& s0, const SimSettings& settings);
  /// Forgets every sample but the start.
  void restart();
  /// Nothing is kept per step.
  template <class Wrench, class Scratch>
  void on_step(long, const Wrench&, const SimState<double>&, const Scratch&) {}
  /// Keeps the sample.
  bool on_sample(long k, double t, const SimState<double>& s);
  /// Copies the run's contact statistics in; throws std::runtime_error if the run diverged.
  void finish(const LoopEnd& end);

  Trajectory trajectory;

 private:
  SimState<double> s0_;
};

/// Steps `s0` forward for settings.T seconds. Throws std::invalid_argument when dt does not divide
/// sample_dt or sample_dt does not divide T, and std::runtime_error if the state stops being finite.
Trajectory simulate(const SimModel<double>& m, const SimState<double>& s0, const SimSettings& settings);

}  // namespace atlas
