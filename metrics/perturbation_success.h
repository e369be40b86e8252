// Success under perturbation (Atlas3D §5, docs/protocol.md §3.2): tilt the upright model by random small angles,
// drop it onto the ground, and count the trials in which its top stays within 3 % of where it began.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/mesh/mass_properties.h"
#include "engine/mesh/mesh.h"
#include "engine/sim/physics_profile.h"
#include "engine/sim/placed_body.h"
#include "engine/sim/platform.h"
#include "engine/sim/simulate.h"

namespace atlas {

/// Which heights a trial is judged on, and against what (the paper: "after a sufficiently long
/// time period, the maximum height of the model stays within 3 % of the initial maximum height").
/// Every reference height is taken on the settled body (PlacedBody::settled_sink), so contact sink
/// is not counted as falling.
enum class SuccessRule {
  kTiltedAll,   ///< every sample, against the tilted start's top
  kTiltedEnd,   ///< the samples of the last `end_window` seconds, against the tilted start's top (the paper's words)
  kUprightEnd,  ///< the same window, against the upright body's top: the body ends standing as placed
};

/// Parses "tilted-all", "tilted-end" or "upright-end"; throws std::invalid_argument naming them.
SuccessRule parse_success_rule(const std::string& text);

/// The rule's name as parse_success_rule reads it.
const char* success_rule_name(SuccessRule rule);

/// The sweep's settings; defaults are the paper's (13 values of phi_max to 0.12 rad, 100 trials).
struct PerturbationSettings {
  std::vector<double> phi_max = {0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08, 0.09, 0.10, 0.11, 0.12};
  int trials = 100;
  uint64_t seed = 0;
  SimSettings sim;                 ///< dt 1 ms, T 2 s; heights checked at every sample (0.02 s)
  double height_tolerance = 0.03;  ///< success: |h(t) - h_ref| <= 3 % of h_ref on the judged samples
  SuccessRule rule = SuccessRule::kUprightEnd;
  double end_window = 0.5;      ///< s: the judged end of the run for the *-end rules
  bool early_exit = true;       ///< stop a trial once its verdict can no longer change
  bool record_samples = false;  ///< keep (t, top height, tilt) at every sample, for replay
};

/// One trial's tilt: phi_x, phi_y uniform in (-phi_max, phi_max), drawn from a counter-based
/// generator keyed by (mesh id, phi_max, trial, seed), so any trial can be replayed alone.
struct TrialTilt {
  double phi_x = 0;
  double phi_y = 0;
};
TrialTilt trial_tilt(const std::string& mesh_id, double phi_max, int trial, uint64_t seed);

/// What happened in one trial.
struct TrialResult {
  bool success = false;
  double initial_height = 0;    ///< top of the model above the ground after placement, m
  double reference_height = 0;  ///< h_ref: the rule's reference top height, settled, m
  double worst_deviation = 0;   ///< largest |h(t) - h_ref| / h_ref over the judged samples
  double final_tilt_deg = 0;    ///< how far the up axis turned from its tilted start
  double t_end = 0;             ///< simulated time when the trial stopped, s
  bool stopped_early = false;
  /// The integration guard stopped the run (PlacedBody's step loop) while the top was below the
  /// band: the body had fallen, then the penalty contact went unstable on the ground. Counted as a
  /// failure.
  bool fell_then_unstable = false;
  /// The guard stopped the run with the top still in the band: no verdict (`success` is false
  /// but means nothing); the sweep leaves the trial out of its rate and counts it.
  bool unstable = false;
  bool hull_fallback = false;
  struct Sample {
    double t, height, tilt_deg;
  };
  std::vector<Sample> samples;  ///< filled when PerturbationSettings::record_samples
};

/// The sweep's result: one success rate per phi_max.
struct PerturbationResult {
  std::vector<double> phi_max;
  std::vector<double> success_rate;
  std::vector<int> fell_then_unstable;  ///< per phi_max: failures whose run the guard stopped after the fall
  std::vector<int> unstable_trials;     ///< per phi_max: trials without a verdict, left out of the rate (NaN if all)
  int trials = 0;
  uint64_t seed = 0;
  double dt = 0;                      ///< the step the trials ran at, s
  bool stable_step_fallback = false;  ///< trials had no verdict at the asked-for step: all ran at the stable one
};

/// One trial: the body started at body.start(phi_x, phi_y), released at rest and simulated; heights
/// are measured above the platform (signed distance).
TrialResult run_trial(const PlacedBody& body, double phi_x, double phi_y, const PerturbationSettings& settings);

/// Runs the whole sweep over `settings.phi_max` x `settings.trials` on the process's task pool;
/// identical for any thread count. When a trial has no verdict at settings.sim.dt (flagged
/// integration_unstable before any fall) and body.fallback_dt gives a step, the whole sweep runs
/// again at that step, so one sweep has one step (a trial the guard stopped after its fall has
/// its verdict, and does not by itself call for the fallback).
PerturbationResult perturbation_sweep(const PlacedBody& body, const std::string& mesh_id,
                                      const PerturbationSettings& settings);

}  // namespace atlas
