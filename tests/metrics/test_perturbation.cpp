// Success under perturbation: box success curves against the quasi-static prediction, identical
// results for any thread count, and early exit never changing a verdict.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>

#include "metrics/perturbation_success.h"
#include "parallel/task_pool.h"
#include "metrics/static_stability.h"
#include "sim/sim_fixture.h"

namespace atlas {
namespace {

PlacedBody body_of(const Mesh& upright, const std::string& profile = "atlas3d") {
  const PhysicsProfile p = physics_profile(profile);
  return PlacedBody(upright, mass_properties(upright, p.mass, p.density), p, ground_plane());
}

// Quasi-static prediction: the tilted box returns to its base iff its centre of mass projects
// inside the ground projection of its base (then gravity's torque about any pivot turns it back).
bool predicted_to_stand(double w, double h, const TrialTilt& t) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(t.phi_y, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(t.phi_x, Eigen::Vector3d::UnitX())).toRotationMatrix();
  Eigen::MatrixX3d base(4, 3);
  base << -w / 2, -w / 2, -h / 2, w / 2, -w / 2, -h / 2, w / 2, w / 2, -h / 2, -w / 2, w / 2, -h / 2;
  const Eigen::MatrixX3d rotated = base * R.transpose();
  Eigen::MatrixX3d flat = rotated;
  flat.col(2).setZero();  // every base corner counts as support for the footprint test
  return static_stability(flat, Eigen::Vector3d(0, 0, h / 2), 1.0).standable;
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
    for (size_t p = 0; p < st.phi_max.size(); ++p) {
      int predicted = 0;
      for (int t = 0; t < st.trials; ++t) predicted += predicted_to_stand(w, h, trial_tilt(id, st.phi_max[p], t, st.seed));
      const double expect = static_cast<double>(predicted) / st.trials;
      // +-0.05 inclusive (5 of 100 trials). Tilts just past the margin topple slowly from near the
      // unstable balance and can still be within 3 % of their height at T = 2 s, so the simulated
      // rate sits at or above the prediction near the margin.
      EXPECT_NEAR(r.success_rate[p], expect, 0.05 + 1e-9) << "w " << w << " phi_max " << st.phi_max[p];
      std::printf("box w=%.2f h=%.1f phi_max=%.2f simulated %.2f predicted %.2f\n", w, h, st.phi_max[p],
                  r.success_rate[p], expect);
    }
    EXPECT_DOUBLE_EQ(r.success_rate.front(), 1.0);  // phi_max = 0: upright, stands
  }
}

TEST(Perturbation, ResultsAreIdenticalForAnyThreadCount) {
  const Mesh box = test::placed(test::box(0.09, 0.09, 1.0));
  const PlacedBody body = body_of(box);
  PerturbationSettings st;
  st.trials = 20;
  set_worker_threads(1);
  const PerturbationResult one = perturbation_sweep(body, "b", st);
  set_worker_threads(2);
  const PerturbationResult two = perturbation_sweep(body, "b", st);
  set_worker_threads(0);
  EXPECT_EQ(one.success_rate, two.success_rate);
  // Any trial can be replayed alone: the same draw gives the same outcome.
  const TrialTilt t = trial_tilt("b", 0.1, 7, 0);
  EXPECT_EQ(run_trial(body, t.phi_x, t.phi_y, st).worst_deviation, run_trial(body, t.phi_x, t.phi_y, st).worst_deviation);
  EXPECT_NE(trial_tilt("b", 0.1, 7, 0).phi_x, trial_tilt("b", 0.1, 8, 0).phi_x);
  EXPECT_NE(trial_tilt("b", 0.1, 7, 0).phi_x, trial_tilt("c", 0.1, 7, 0).phi_x);
}

TEST(Perturbation, EarlyExitNeverChangesAVerdict) {
  const std::vector<Mesh> shapes = {test::placed(test::box(0.09, 0.09, 1.0)), test::placed(test::box(0.3, 0.2, 0.5)),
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
