// Success under perturbation: box success curves against the quasi-static prediction, identical
// sweeps for any thread count (and equal to the trials replayed alone), and early exit never
// changing a verdict.
#include <algorithm>
#include <cstdio>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "engine/parallel/task_pool.h"
#include "metrics/perturbation_success.h"
#include "metrics/static_stability.h"
#include "tests/support/sim_fixture.h"

namespace atlas {
namespace {

PlacedBody body_of(const Mesh& upright, const std::string& profile = "atlas3d") {
  const PhysicsProfile p = physics_profile(profile);
  return PlacedBody(upright, mass_properties(upright, p.mass, p.density), p, ground_plane());
}

// Quasi-static prediction: the tilted box returns to its base iff its centre of mass projects
// inside the ground projection of its base (then gravity's torque about any pivot turns it back).
// Returns the static margin of that projection (static_stability's margin_rad: the toppling angle
// left, negative by the angle past the balance when the centre of mass projects outside).
double predicted_margin(double w, double h, const TrialTilt& t) {
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(t.phi_y, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(t.phi_x, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  Eigen::MatrixX3d base(4, 3);
  base << -w / 2, -w / 2, -h / 2, w / 2, -w / 2, -h / 2, w / 2, w / 2, -h / 2, -w / 2, w / 2, -h / 2;
  const Eigen::MatrixX3d rotated = base * R.transpose();
  Eigen::MatrixX3d flat = rotated;
  flat.col(2).setZero();  // every base corner counts as support for the footprint test
  return static_stability(flat, Eigen::Vector3d(0, 0, h / 2), 1.0).margin_rad;
}

TEST(Perturbation, BoxCurvesMatchQuasiStaticPrediction) {
  // The tilt margin is the subject, so trials stop when the top leaves the band (tilted-all): a
  // 3.6 kg, 1 m box lying on the ground is past the authors' constants' stable step at 1 ms, and
  // the end rules, which follow a fallen body longer, would rightly flag that run.
  PerturbationSettings st;
  st.rule = SuccessRule::kTiltedAll;
  for (const double w : {0.06, 0.09, 0.12}) {
    const double h = 1.0;
    const Mesh box = test::placed(test::box(w, w, h));
    const PlacedBody body = body_of(box);
    const std::string id = "box-" + std::to_string(w);
    const PerturbationResult r = perturbation_sweep(body, id, st);
    // The model, tightened from a +-0.05 allowance around the quasi-static rate (which the sweep
    // met with a gap of exactly 0.05, at w 0.06 phi_max 0.07 and w 0.09 phi_max 0.12): a trial whose
    // centre of mass projects inside the tilted base stands; one past the balance by more than kBand
    // falls; one past it by less may do either. A two-axis tilt starts on a corner and rocks onto an
    // edge: a fraction of a percent of that landing's energy is enough to carry a body a few mrad
    // past the balance back over it, and some are left toppling so slowly that their top is still
    // within 3 % at T = 2 s (they fall by 2.5 s). kBand is measured, not derived: with this seed the
    // trials that stand although past the balance are at most 0.0042 rad past it (w 0.09), all start
    // on a corner (the second corner 0.012 rad or more above the first), while single-axis tilts
    // follow the prediction to about 1e-4 rad. Each trial is checked, and each rate lies between
    // the inside count (no slack below) and the inside and in-band counts.
    constexpr double kBand = 0.005;  // rad
    const size_t n = st.phi_max.size() * static_cast<size_t>(st.trials);
    std::vector<double> margin(n);
    std::vector<char> stood(n);
    parallel_for(n, [&](size_t i) {
      const TrialTilt tilt = trial_tilt(id, st.phi_max[i / st.trials], static_cast<int>(i % st.trials), st.seed);
      margin[i] = predicted_margin(w, h, tilt);
      stood[i] = run_trial(body, tilt.phi_x, tilt.phi_y, st).success;
    });
    for (size_t p = 0; p < st.phi_max.size(); ++p) {
      int inside = 0, in_band = 0;
      for (size_t i = p * st.trials; i < (p + 1) * st.trials; ++i) {
        inside += margin[i] >= 0;
        in_band += margin[i] < 0 && margin[i] > -kBand;
        if (margin[i] >= 0 || margin[i] <= -kBand)
          EXPECT_EQ(bool(stood[i]), margin[i] >= 0)
              << "w " << w << " phi_max " << st.phi_max[p] << " trial " << i % st.trials << " margin " << margin[i];
      }
      const double low = static_cast<double>(inside) / st.trials,
                   high = static_cast<double>(inside + in_band) / st.trials;
      EXPECT_GE(r.success_rate[p], low - 1e-12) << "w " << w << " phi_max " << st.phi_max[p];
      EXPECT_LE(r.success_rate[p], high + 1e-12) << "w " << w << " phi_max " << st.phi_max[p];
      std::printf("box w=%.2f h=%.1f phi_max=%.2f simulated %.2f predicted %.2f to %.2f\n", w, h, st.phi_max[p],
                  r.success_rate[p], low, high);
    }
    EXPECT_DOUBLE_EQ(r.success_rate.front(), 1.0);  // phi_max = 0: upright, stands
  }
}

TEST(Perturbation, ResultsAreIdenticalForAnyThreadCount) {
  // The sweep spreads its trials over the task pool; each trial is a function of its draw alone
  // (run_trial has no thread setting), so the sweep must be bitwise the same on 1 and 2 threads,
  // and the same as the trials replayed one by one.
  const Mesh box = test::placed(test::box(0.09, 0.09, 1.0));
  const PlacedBody body = body_of(box);
  PerturbationSettings st;
  st.trials = 20;
  set_worker_threads(1);
  const PerturbationResult one = perturbation_sweep(body, "b", st);
  set_worker_threads(2);
  const PerturbationResult two = perturbation_sweep(body, "b", st);
  set_worker_threads(0);
  EXPECT_EQ(one.phi_max, two.phi_max);
  EXPECT_EQ(one.success_rate, two.success_rate);
  EXPECT_EQ(one.fell_then_unstable, two.fell_then_unstable);
  EXPECT_EQ(one.unstable_trials, two.unstable_trials);
  // Not a trivial sweep: some phi_max has trials that stand and trials that fall.
  EXPECT_TRUE(std::any_of(one.success_rate.begin(), one.success_rate.end(), [](double r) { return r > 0 && r < 1; }));
  // Any trial can be replayed alone from its draw: the rates are the replayed trials' (no trial of
  // this box is unstable, so every trial is judged).
  for (size_t p = 0; p < st.phi_max.size(); ++p) {
    int stood = 0;
    for (int t = 0; t < st.trials; ++t) {
      const TrialTilt tilt = trial_tilt("b", st.phi_max[p], t, st.seed);
      stood += run_trial(body, tilt.phi_x, tilt.phi_y, st).success;
    }
    EXPECT_EQ(one.unstable_trials[p], 0);
    EXPECT_EQ(one.success_rate[p], static_cast<double>(stood) / st.trials) << "phi_max " << st.phi_max[p];
  }
  EXPECT_NE(trial_tilt("b", 0.1, 7, 0).phi_x, trial_tilt("b", 0.1, 8, 0).phi_x);
  EXPECT_NE(trial_tilt("b", 0.1, 7, 0).phi_x, trial_tilt("c", 0.1, 7, 0).phi_x);
}

TEST(Perturbation, EarlyExitNeverChangesAVerdict) {
  const std::vector<Mesh> shapes = {
      test::placed(test::box(0.09, 0.09, 1.0)), test::placed(test::box(0.3, 0.2, 0.5)),
      test::placed(test::cone(0.3, 0.8, 48)),
      test::placed(test::rotated(test::cone(0.3, 0.8, 48),
                                 Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix()))};
  PerturbationSettings fast, full;
  full.early_exit = false;
  int stopped = 0, compared = 0;
  for (size_t s = 0; s < shapes.size(); ++s) {
    const PlacedBody body = body_of(shapes[s]);
    for (const double phi : {0.0, 0.04, 0.08, 0.12}) {
      for (int t = 0; t < 12; ++t) {
        const TrialTilt tilt = trial_tilt("shape" + std::to_string(s), phi, t, 0);
        const TrialResult a = run_trial(body, tilt.phi_x, tilt.phi_y, fast);
        const TrialResult b = run_trial(body, tilt.phi_x, tilt.phi_y, full);
        EXPECT_EQ(a.success, b.success) << "shape " << s << " phi " << phi << " trial " << t;
        stopped += a.stopped_early;
        ++compared;
      }
    }
  }
  EXPECT_GT(stopped, compared / 2);  // the shortcut is actually taken
}

}  // namespace
}  // namespace atlas
