#include "metrics/perturbation_success.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <stdexcept>

#include <Eigen/Geometry>

#include "engine/mesh/convex_hull.h"
#include "engine/parallel/task_pool.h"
#include "engine/random/counter_rng.h"
#include "engine/sim/build_sim_model.h"
#include "engine/sim/place_on_platform.h"
#include "engine/sim/step_loop.h"
#include "engine/sim/tilt.h"

namespace atlas {
namespace {

// Rest test for early exit: speeds below these for a whole window of samples, after settling.
constexpr double kRestSpeed = 1e-5;    // m/s at the centre of mass, and rad/s
constexpr int kRestSamples = 10;       // 0.2 s at the default 0.02 s sampling
constexpr double kEarliestRest = 0.5;  // s

}  // namespace

TrialTilt trial_tilt(const std::string& mesh_id, double phi_max, int trial, uint64_t seed) {
  uint64_t bits = 0;
  std::memcpy(&bits, &phi_max, sizeof bits);
  uint64_t key = splitmix64(fnv1a(mesh_id) ^ splitmix64(seed));
  key = splitmix64(key ^ bits);
  key = splitmix64(key ^ static_cast<uint64_t>(trial));
  const uint64_t a = splitmix64(key), b = splitmix64(a);
  return TrialTilt{phi_max * (2.0 * unit_interval(a) - 1.0), phi_max * (2.0 * unit_interval(b) - 1.0)};
}

SuccessRule parse_success_rule(const std::string& text) {
  if (text == "tilted-all") return SuccessRule::kTiltedAll;
  if (text == "tilted-end") return SuccessRule::kTiltedEnd;
  if (text == "upright-end") return SuccessRule::kUprightEnd;
  throw std::invalid_argument("unknown success rule '" + text + "' (known: tilted-all, tilted-end, upright-end)");
}

const char* success_rule_name(SuccessRule rule) {
  switch (rule) {
    case SuccessRule::kTiltedAll:
      return "tilted-all";
    case SuccessRule::kTiltedEnd:
      return "tilted-end";
    case SuccessRule::kUprightEnd:
      return "upright-end";
  }
  return "?";
}

TrialResult run_trial(const PlacedBody& body, double phi_x, double phi_y, const PerturbationSettings& st) {
  const SimState<double> s0 = body.start(phi_x, phi_y);
  const Eigen::Quaterniond q0 = s0.q;
  auto top = [&](const SimState<double>& s) { return body.top_height(s); };
  // The trial's observer: the top's deviation at every judged sample, the verdict, the early exit.
  struct TrialObserver : StepObserver {
    const PerturbationSettings& st;
    const decltype(top)& top_of;
    const Eigen::Quaterniond& q0;
    double h0 = 0, h_ref = 0;  // the top at the tilted start; the rule's settled reference
    double window_start = 0;   // first judged time
    TrialResult r;
    int resting = 0;
    const SimModel<double>* model = nullptr;
    double lowest_com = 0;  // the lowest centre-of-mass height at which a judged top can still be in the band
    TrialObserver(const PerturbationSettings& settings, const decltype(top)& t, const Eigen::Quaterniond& q)
        : st(settings), top_of(t), q0(q) {}
    // True when the body can no longer reach the band: its kinetic energy cannot lift its centre of
    // mass to lowest_com (a top within the band is at most `reach` above the centre of mass, and a
    // body started at rest never gains energy).
    bool out_of_reach(const SimState<double>& s) const {
      const double height = model->platform.signed_distance(s.x_com);
      return kinetic_energy(*model, s) < model->mass * model->gravity.norm() * (lowest_com - height);
    }
    void restart() {
      r = TrialResult{};
      r.initial_height = h0;
      r.reference_height = h_ref;
      r.success = true;
      resting = 0;
    }
    bool on_sample(long /*k*/, double t, const SimState<double>& s) {
      r.t_end = t;
      const double h = top_of(s);
      const double dev = std::abs(h - h_ref) / h_ref;
      if (st.record_samples) r.samples.push_back({t, h, tilt_deg(q0, s.q)});
      resting = (s.v.norm() < kRestSpeed && s.w.norm() < kRestSpeed) ? resting + 1 : 0;
      const bool at_rest = resting >= kRestSamples && t >= kEarliestRest;
      // At rest the body stays where it is: every later sample, the judged window included, is this one.
      if (st.early_exit && t < window_start - 1e-9 && out_of_reach(s)) {
        r.success = false;  // decided before the window: it cannot get back up
        return false;
      }
      if (t >= window_start - 1e-9 || (st.early_exit && at_rest)) {
        r.worst_deviation = std::max(r.worst_deviation, std::isfinite(dev) ? dev : HUGE_VAL);
        if (!std::isfinite(dev) || dev > st.height_tolerance) {
          r.success = false;  // the verdict is decided: a judged top has left the band
          if (st.early_exit) return false;
        }
      }
      return !(st.early_exit && at_rest);
    }
  };
  TrialObserver obs(st, top, q0);
  obs.h0 = top(s0);
  const double sink = body.settled_sink();
  obs.h_ref = (st.rule == SuccessRule::kUprightEnd ? top(body.start(0, 0)) : obs.h0) - sink;
  obs.window_start = st.rule == SuccessRule::kTiltedAll ? 0.0 : st.sim.T - st.end_window;
  obs.model = &body.first();
  obs.lowest_com = (1 - st.height_tolerance) * obs.h_ref - body.first().reach;
  obs.restart();
  bool fell_back = false;
  const LoopEnd end = body.run(s0, st.sim, obs, &fell_back);
  TrialResult r = std::move(obs.r);
  if (end.unstable) {
    r.success = false;
    r.t_end = end.t;
    if (top(end.state) < (1 - st.height_tolerance) * obs.h_ref)
      r.fell_then_unstable = true;
    else
      r.unstable = true;
  }
  if (end.diverged) {
    r.success = false;  // a state that stops being finite has left every band
    r.t_end = end.t;
  }
  r.stopped_early = end.stopped;
  r.final_tilt_deg = tilt_deg(q0, end.state.q);
  r.hull_fallback = fell_back;
  return r;
}

PerturbationResult perturbation_sweep(const PlacedBody& body, const std::string& mesh_id,
                                      const PerturbationSettings& st) {
  const size_t n_phi = st.phi_max.size(), n = n_phi * static_cast<size_t>(st.trials);
  // Identical tilts (every trial at phi_max = 0, for one) are simulated once.
  std::vector<TrialTilt> tilts;
  std::vector<size_t> tilt_of(n);
  std::map<std::pair<double, double>, size_t> seen;
  for (size_t i = 0; i < n; ++i) {
    const double phi = st.phi_max[i / static_cast<size_t>(st.trials)];
    const TrialTilt t = trial_tilt(mesh_id, phi, static_cast<int>(i % static_cast<size_t>(st.trials)), st.seed);
    const auto [it, fresh] = seen.emplace(std::pair{t.phi_x + 0.0, t.phi_y + 0.0}, tilts.size());
    if (fresh) tilts.push_back(t);
    tilt_of[i] = it->second;
  }
  std::vector<char> tilt_success(tilts.size(), 0), tilt_guarded(tilts.size(), 0), tilt_unstable(tilts.size(), 0);
  parallel_for(tilts.size(), [&](size_t i) {
    const TrialResult r = run_trial(body, tilts[i].phi_x, tilts[i].phi_y, st);
    tilt_success[i] = r.success ? 1 : 0;
    tilt_guarded[i] = r.fell_then_unstable ? 1 : 0;
    tilt_unstable[i] = r.unstable ? 1 : 0;
  });
  std::vector<char> success(n, 0), guarded(n, 0), unstable(n, 0);
  for (size_t i = 0; i < n; ++i) {
    success[i] = tilt_success[tilt_of[i]];
    guarded[i] = tilt_guarded[tilt_of[i]];
    unstable[i] = tilt_unstable[tilt_of[i]];
  }
  const bool no_verdict = std::find(tilt_unstable.begin(), tilt_unstable.end(), 1) != tilt_unstable.end();
  if (no_verdict && body.fallback_dt(st.sim) > 0) {
    PerturbationSettings stable = st;
    stable.sim.dt = body.fallback_dt(st.sim);
    PerturbationResult again = perturbation_sweep(body, mesh_id, stable);
    again.stable_step_fallback = true;
    return again;
  }
  PerturbationResult out;
  out.phi_max = st.phi_max;
  out.trials = st.trials;
  out.seed = st.seed;
  out.dt = st.sim.dt;
  for (size_t p = 0; p < n_phi; ++p) {
    int ok = 0, fell = 0, no_verdict = 0;
    for (int t = 0; t < st.trials; ++t) {
      const size_t i = p * static_cast<size_t>(st.trials) + static_cast<size_t>(t);
      ok += success[i];
      fell += guarded[i];
      no_verdict += unstable[i];
    }
    const int judged = st.trials - no_verdict;
    out.success_rate.push_back(judged > 0 ? static_cast<double>(ok) / judged : std::nan(""));
    out.fell_then_unstable.push_back(fell);
    out.unstable_trials.push_back(no_verdict);
  }
  return out;
}

}  // namespace atlas
