// The one stepping loop: every simulation of the harness (the TRD run, each perturbation trial,
// the DSO protocol, L_stand's recorded forward run) steps through step_loop, and the hull-band
// fallback lives here too. What a caller keeps is up to its observer.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/sim/contact_forces.h"
#include "engine/sim/no_verdict.h"
#include "engine/sim/sim_model.h"
#include "engine/sim/sim_state.h"
#include "engine/sim/simulate.h"
#include "engine/sim/step.h"

namespace atlas {

/// The run's length in steps: `stride` steps per sample, `samples` samples.
struct LoopShape {
  long stride = 0;
  long samples = 0;
};

/// The shape of a run of `settings`. Throws std::invalid_argument when dt does not divide
/// sample_dt or sample_dt does not divide T.
LoopShape loop_shape(const SimSettings& settings);

/// How a stepping run ended, whatever its observer kept.
struct LoopEnd {
  SimState<double> state;  ///< the last state reached
  long steps = 0;
  long samples = 0;        ///< samples reached (the last one may be non-finite when `diverged`)
  double t = 0;            ///< simulated time reached, s
  double max_depth = 0;    ///< deepest penetration seen, m
  int max_active = 0;      ///< most candidates touching in one step
  bool diverged = false;   ///< the state stopped being finite; the run stopped at that sample
  bool unstable = false;   ///< integration_unstable: the run stopped at the sample where the guard tripped
  double energy_gain = 0;  ///< the largest mechanical energy gained over the start, J (kinetic + gravity's)
  double rise = 0;         ///< the centre of mass's largest rise against gravity over its start, m
  bool stopped = false;    ///< the observer stopped the run before T
};

/// The guard every run passes through. Started from rest on the platform, a body can only lose
/// mechanical energy (damping and friction dissipate; the springs store what they take), so
///   - its centre of mass never rises above its start: a rise of more than 1 % of the body's height
///     (kRiseGuardFraction) means the contact launched it;
///   - its kinetic energy plus the work done against gravity never exceeds the start's, and no fall
///     can release more than m g c0 (c0: the centre of mass's height above the platform at the
///     start): a run that gained more than that has energy no force supplied.
/// Either flags the run integration_unstable: the explicit penalty contact is unstable for the body
/// (roughly kd n dt / m > 2). Smaller energy errors, such as an explicit impact near that limit,
/// are left alone: they do not change what the body does.
constexpr double kRiseGuardFraction = 0.01;

/// The body's kinetic energy in state s (translation and rotation), J.
double kinetic_energy(const SimModel<double>& m, const SimState<double>& s);

/// E_kin + (work done against gravity) of state s relative to s0, in J.
double energy_gain(const SimModel<double>& m, const SimState<double>& s0, const SimState<double>& s);

/// The message of an integration_unstable run of a body of `mass` kg and `height` m at step dt:
/// what happened, the likely cause (a body too light for the step) with the body's stable step
/// when `stable_dt` > 0, and the fixes (--dt auto, --extent).
std::string integration_unstable_message(double mass, double height, double dt, const LoopEnd& end,
                                         double stable_dt = 0);

/// An observer that keeps nothing; observers derive from it and hide what they need.
struct StepObserver {
  static constexpr bool kRecordTouches = false;  ///< ask contact_forces for the touching columns
  /// The run starts over (the hull set was abandoned): forget what was kept.
  void restart() {}
  /// After step k (0-based): the wrench applied and the state it led to.
  void on_step(long /*k*/, const ContactWrench<double>& /*wrench*/, const SimState<double>& /*after*/,
               const ContactScratch& /*scratch*/) {}
  /// At sample k (1-based, time t) with a finite state; false stops the run.
  bool on_sample(long /*k*/, double /*t*/, const SimState<double>& /*s*/) { return true; }
};

/// Steps `s0` on model `m` for settings.T seconds (forces from the start-of-step state, docs/protocol.md §2.5),
/// calling the observer after every step and at every sample.
template <class Observer>
LoopEnd step_loop(const SimModel<double>& m, const SimState<double>& s0, const SimSettings& settings, Observer& obs) {
  const LoopShape shape = loop_shape(settings);
  LoopEnd end;
  end.state = s0;
  SimState<double>& s = end.state;
  ContactScratch scratch;
  scratch.record_touches = Observer::kRecordTouches;
  for (long k = 1; k <= shape.samples; ++k) {
    for (long j = 0; j < shape.stride; ++j) {
      const ContactWrench<double> c = contact_forces(m, s, &scratch);
      end.max_depth = std::max(end.max_depth, c.max_depth);
      end.max_active = std::max(end.max_active, c.active);
      s = integrate(m, s, c, settings.dt);
      obs.on_step(end.steps, c, s, scratch);
      ++end.steps;
    }
    end.samples = k;
    end.t = static_cast<double>(k) * settings.sample_dt;
    if (!s.x_com.allFinite() || !s.q.coeffs().allFinite() || !s.v.allFinite() || !s.w.allFinite()) {
      end.diverged = true;
      return end;
    }
    end.energy_gain = std::max(end.energy_gain, energy_gain(m, s0, s));
    end.rise = std::max(end.rise, -m.gravity.dot(s.x_com - s0.x_com) / m.gravity.norm());
    if (end.rise > kRiseGuardFraction * m.height ||
        end.energy_gain > m.mass * m.gravity.norm() * std::max(m.platform.signed_distance(s0.x_com), 0.0)) {
      end.unstable = true;
      return end;
    }
    if (!obs.on_sample(k, end.t, s)) {
      end.stopped = k < shape.samples;
      return end;
    }
  }
  return end;
}

/// step_loop on `first`; when `first` uses the hull-band candidates and the body sank as deep as
/// `band` (so a vertex left out might have touched), the run is repeated from `s0` on the model
/// `all_vertices()` returns, after obs.restart(). `*fell_back` says whether that happened. The
/// result is then always that of the all-vertex set.
template <class Observer, class AllVertices>
LoopEnd step_loop_with_fallback(const SimModel<double>& first, AllVertices&& all_vertices, double band,
                                const SimState<double>& s0, const SimSettings& settings, Observer& obs,
                                bool* fell_back) {
  *fell_back = false;
  LoopEnd end = step_loop(first, s0, settings, obs);
  if (first.contacts == "hull" && end.max_depth >= band) {
    obs.restart();
    *fell_back = true;
    const SimModel<double>& all = all_vertices();
    end = step_loop(all, s0, settings, obs);
  }
  return end;
}

}  // namespace atlas
