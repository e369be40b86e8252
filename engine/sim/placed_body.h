// The one body model of an upright mesh on a platform: its contact models (hull band and every
// vertex), its points, and its start pose for a tilt. The TRD run, every perturbation trial,
// replay, the stand check and the DSO protocol simulate through it, so a φ = (0, 0) trial is the
// TRD run, step for step.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/mesh/mass_properties.h"
#include "engine/mesh/mesh.h"
#include "engine/sim/build_sim_model.h"
#include "engine/sim/physics_profile.h"
#include "engine/sim/platform.h"
#include "engine/sim/sim_model.h"
#include "engine/sim/sim_state.h"
#include "engine/sim/simulate.h"
#include "engine/sim/step_loop.h"

namespace atlas {

/// A finished recorded run and the contact set it used.
struct BodyRun {
  SimModel<double> model;
  Trajectory trajectory;
  bool hull_fallback = false;  ///< the hull set was abandoned because the body sank deeper than its band
  double dt = 0;               ///< the step the run used, s
  bool stable_step_fallback = false;  ///< the asked-for step was flagged integration_unstable; `dt` is the stable one
};

/// The smallest stable step the fallback takes, s: a body that needs a shorter one (more than 20
/// times the authors' 1 ms run's steps; a perturbation sweep of 1300 trials would take minutes) is
/// left flagged; scaling it (--extent 1) is the remedy. The embedded suite's shortest is 5.4e-5 s
/// (the man's native DSO run); a cut-plane cap of many coplanar vertices needed 1.9e-5 s.
constexpr double kSmallestFallbackStep = 5e-5;

/// The default hull band for a mesh: 1 % of its bounding-box diagonal.
double default_hull_band(const Mesh& mesh);

/// An upright mesh (z up, lowest vertex on z = 0) with mass properties `mp` (of
/// mass_properties(upright, ...)), prepared once for any number of runs on `platform`.
class PlacedBody {
 public:
  /// `contacts`: kAuto takes the hull band where the platform allows it (planes), every vertex
  /// elsewhere. Throws MeshError for a body with no mass.
  PlacedBody(const Mesh& upright, const MassProperties& mp, const PhysicsProfile& profile, const Platform& platform,
             ContactSet contacts = ContactSet::kAuto);

  /// At rest, the upright body turned by A R_y(phi_y) R_x(phi_x) about its centre of mass (A:
  /// platform_alignment) and moved onto the platform, lowest point touching the contact shell
  /// (a thickness above the surface: no spring pressed).
  SimState<double> start(double phi_x, double phi_y) const;

  /// The top's height above the platform (signed distance) in state s.
  double top_height(const SimState<double>& s) const;

  /// How deep the upright body settles into the platform at rest: the static equilibrium depth δ
  /// at which the contact springs of the vertices it presses in carry its weight,
  /// ke Σ_i max(δ + thickness - z_i, 0) = m |g·n| (z_i: heights above the platform at start(0, 0),
  /// n: the platform's normal under the body). Contact sink, not falling.
  double settled_sink() const;

  /// How many vertices carry the settled upright body (those pressed in at settled_sink).
  int settled_contacts() const;

  /// The largest step at which the explicit penalty contact stays stable for the settled body,
  /// half of each bound: min(m / (k n), 1 / sqrt(ke n / m)) for n = settled_contacts(),
  /// k = max(kd, kf) and m the lighter of the mass and I_min / reach^2 (a contact turning the body),
  /// shortened so that it divides `sample_dt`, and never above `cap`.
  double stable_dt(double sample_dt, double cap) const;

  /// `settings` with a dt of 0 ("auto") replaced by stable_dt(settings.sample_dt, 1e-3).
  SimSettings resolved(SimSettings settings) const;

  /// The step the stable-step fallback runs again at after a run at settings.dt was flagged
  /// integration_unstable: stable_dt(settings.sample_dt, settings.dt), or 0 when there is none
  /// (the profile has the fallback off, the step is already stable by the bound, or the stable
  /// step is below kSmallestFallbackStep).
  double fallback_dt(const SimSettings& settings) const;

  /// Steps s0 with the observer on the first model; falls back to every vertex as
  /// step_loop_with_fallback does (*fell_back says whether it did).
  template <class Observer>
  LoopEnd run(const SimState<double>& s0, const SimSettings& settings, Observer& obs, bool* fell_back) const {
    return step_loop_with_fallback(
        first(), [this]() -> const SimModel<double>& { return all_; }, band_, s0, settings, obs, fell_back);
  }

  /// The whole trajectory from start(phi_x, phi_y). A run flagged integration_unstable runs again
  /// at fallback_dt(settings) when there is one (BodyRun::stable_step_fallback); otherwise throws
  /// IntegrationUnstable. Throws std::runtime_error if it diverges.
  BodyRun record(double phi_x, double phi_y, const SimSettings& settings) const;

  /// The model runs start on ("hull" or "all" in its `contacts`).
  const SimModel<double>& first() const { return use_hull_ ? hull_ : all_; }
  const Platform& platform() const { return platform_; }
  double band() const { return band_; }

 private:
  Platform platform_;
  bool stable_step_fallback_ = true;  // the profile's
  bool use_hull_ = true;
  double band_ = 0;
  SimModel<double> hull_;        // candidates near the hull (the plane's shortcut); empty when unused
  SimModel<double> all_;         // every vertex
  Eigen::Matrix3Xd top_points_;  // hull vertices relative to the COM: the top is always one of them
  Eigen::Matrix3Xd all_points_;  // every vertex relative to the COM

  double sink_ = 0;   // settled_sink(), computed once
  int contacts_ = 1;  // settled_contacts()

  // The static equilibrium of the upright body: (depth δ, vertices pressed in).
  std::pair<double, int> settling() const;
};

/// PlacedBody(mesh, mp, profile, platform, contacts).record(0, 0, settings): the TRD run.
BodyRun simulate_body(const Mesh& mesh, const MassProperties& mp, const PhysicsProfile& profile,
                      const Platform& platform, ContactSet contacts, const SimSettings& settings);

}  // namespace atlas
