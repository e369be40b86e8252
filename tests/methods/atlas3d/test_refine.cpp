// The refinement machinery: Adam on a quadratic, the config file (its defaults against
// docs/protocol.md, overrides, errors that name the file and the key), the method registry, the
// baseline, and Atlas3D's loop on a falling shape (it must stand better afterwards and keep vertex
// count, faces and UVs; the same bitwise on any thread count; lr_decay and smoothing doing what
// they say to the steps).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "engine/mesh/edge_graph.h"
#include "engine/mesh/mass_properties.h"
#include "engine/mesh/place_upright.h"
#include "engine/mesh/subdivide_midpoint.h"
#include "engine/parallel/task_pool.h"
#include "engine/sim/standing.h"
#include "methods/atlas3d/adam.h"
#include "methods/atlas3d/atlas3d_method.h"
#include "methods/atlas3d/l_stable.h"
#include "methods/atlas3d/l_stand.h"
#include "methods/atlas3d/pull_back.h"
#include "methods/atlas3d/refine_atlas3d.h"
#include "methods/atlas3d/refine_config.h"
#include "methods/atlas3d/stand_check.h"
#include "metrics/perturbation_success.h"
#include "metrics/placed_verdict.h"
#include "metrics/static_stability.h"
#include "metrics/surface_distance.h"
#include "tests/support/scratch_dir.h"
#include "tests/support/shapes.h"

namespace atlas {
namespace {

TEST(Adam, ConvergesOnAnIllConditionedQuadratic) {
  // f(X) = sum_ik a_ik (X_ik - c_ik)^2 with curvatures spread over four decades.
  Eigen::MatrixX3d a(4, 3), c(4, 3);
  a << 1, 10, 100, 1000, 0.1, 1, 3, 30, 300, 0.5, 5, 50;
  c << 1, -2, 3, 0.5, 0, -1, 2, 2, -3, 0.1, 0.2, 0.3;
  Eigen::MatrixX3d X = Eigen::MatrixX3d::Zero(4, 3);
  AdamSettings s;
  s.lr = 0.01;
  Adam adam(4, s);
  for (int t = 0; t < 4000; ++t) adam.step(X, 2 * a.cwiseProduct(X - c));
  EXPECT_EQ(adam.steps(), 4000);
  EXPECT_LT((X - c).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(Adam, FirstStepMovesEachCoordinateByLr) {
  // Bias correction makes the first step lr * g / |g| (eps ~ 0), whatever the gradient's scale.
  Eigen::MatrixX3d X = Eigen::MatrixX3d::Zero(1, 3), G(1, 3);
  G << 1e-8, -3.0, 1e6;
  AdamSettings s;
  s.lr = 0.01;
  Adam adam(1, s);
  adam.step(X, G);
  EXPECT_NEAR(X(0, 0), -0.01, 1e-8);  // eps 1e-15 against |g| 1e-8
  EXPECT_NEAR(X(0, 1), 0.01, 1e-12);
  EXPECT_NEAR(X(0, 2), -0.01, 1e-12);
}

TEST(Adam, EpsDampsOnlyCoordinatesWithSmallGradients) {
  // eps 1e4: a coordinate pushed with |g| = 1e2 (the centre-of-mass path) moves
  // by lr * 1e2 / (1e2 + 1e4) on the first step, one pushed with 1e6 (a contact) by almost lr.
  Eigen::MatrixX3d X = Eigen::MatrixX3d::Zero(1, 3), G(1, 3);
  G << 1e2, 1e6, 0.0;
  AdamSettings s;
  s.lr = 0.01;
  s.eps = 1e4;
  Adam adam(1, s);
  adam.step(X, G);
  EXPECT_NEAR(X(0, 0), -0.01 * 1e2 / (1e2 + 1e4), 1e-15);
  EXPECT_NEAR(X(0, 1), -0.01 * 1e6 / (1e6 + 1e4), 1e-15);
  EXPECT_EQ(X(0, 2), 0.0);
  // The same relative to the largest gradient, at any scale of the loss.
  Eigen::MatrixX3d Y = Eigen::MatrixX3d::Zero(1, 3);
  s.eps = 1e-15;
  s.eps_relative = 1e-2;
  Adam relative(1, s);
  relative.step(Y, 1e-3 * G);
  EXPECT_NEAR(Y(0, 0), X(0, 0), 1e-15);
  EXPECT_NEAR(Y(0, 1), X(0, 1), 1e-15);
  EXPECT_EQ(refine_config_from_json(nlohmann::json::object(), "none").eps_relative, 5e-3);
}

std::string write_temp(const std::string& name, const std::string& text) {
  static const test::ScratchDir dir("refine-config");
  const std::string path = dir.file(name);
  std::ofstream(path) << text;
  return path;
}

TEST(RefineConfig, DefaultsAreDocumented) {
  // Every default against docs/protocol.md (§5.6 chamfer pairs, §5.7 weights, §5.8 optimiser and
  // schedule, §5.9 stop rule, budget, check and restarts; docs/methods.md's "All keys with their
  // defaults" block says the same). Not all are the paper's: normal and b_lap are the paper's / 5,
  // laplacian and chamfer, eps_relative, lr_fraction, reuse_gradient, backtracking, the budget, the
  // check and the restart are ours (the origin of each is in those tables).
  const nlohmann::json documented = nlohmann::json::parse(R"({
    "iterations": 1000, "chamfer_pairs_every": 10, "subdivide_below": 300, "dt_fallback": true,
    "weights": {"stand": 1e5, "stable": 1e5, "normal": 2e3, "b_lap": 2e6, "laplacian": 2e5, "chamfer": 6e5, "guidance": 1, "margin": 0},
    "margin": {"target_rad": 0.1, "band": 0.005, "move_corners": true},
    "adam": {"beta1": 0.9, "beta2": 0.99, "eps": 1e-15, "lr_fraction": 1e-3, "eps_relative": 5e-3, "lr_decay": 1, "smoothing": 0},
    "stand": {"every": 10, "T_min": 0.5, "T_max": 2.0, "T_step": 0.1, "T_adapt_below": 1e-3, "reuse_gradient": true,
              "backtrack": 0, "backtrack_lr": 0.5, "dt": 1e-3, "profile": "atlas3d"},
    "stable": {"azimuths": 20, "tilts": 10, "max_tilt": 0.1},
    "b_lap": {"form": "abs_z", "bottom_fraction": 0.02},
    "stop": {"skip_if_standing": true, "stand_below": 1e-4, "checks": 1,
             "chamfer_budget_every": 20, "chamfer_budget_samples": 4000, "chamfer_budget": 0.009,
             "budget_backoffs": 0, "budget_backoff_lr": 0.5, "budget_backoff_fidelity": 4},
    "check": {"trd_below": 0.02, "phi_max": 0.02, "trials": 20, "success_at_least": 0.95, "chamfer_at_most": 0.01},
    "pull_back": {"steps": 0, "margin_at_least": 0.05, "success_at_least": 1},
    "flatten": {"steps": 25, "max_height_fraction": 0.05},
    "restarts": [{"iterations": 2000, "stand": {"backtrack": 10}, "weights": {"stable": 5e5, "margin": 1e5}, "pull_back": {"steps": 4}},
                 {"iterations": 4000, "stop": {"budget_backoffs": 8, "budget_backoff_lr": 0.7, "budget_backoff_fidelity": 2}, "weights": {"stable": 5e5, "margin": 1e5},
                  "pull_back": {"steps": 4}}]})");
  const RefineConfig c = refine_config_from_json(nlohmann::json::object(), "none");
  EXPECT_EQ(to_json(RefineConfig{}), to_json(c));  // the struct's defaults are the file's
  // Key by key, both ways: a default that changes, or a new setting nobody documented, fails here.
  const nlohmann::json have = to_json(c).flatten(), want = documented.flatten();
  for (const auto& [key, value] : want.items()) {
    ASSERT_TRUE(have.contains(key)) << key << " is documented but not in the config";
    EXPECT_EQ(have[key], value) << key;
  }
  for (const auto& [key, value] : have.items())
    EXPECT_TRUE(want.contains(key)) << key << " = " << value << " has no documented default";
  // Spot checks on the struct itself (to_json could write the wrong field).
  EXPECT_EQ(c.weights.normal, 2e3);
  EXPECT_EQ(c.weights.b_lap, 2e6);
  EXPECT_EQ(c.eps_relative, 5e-3);
  EXPECT_EQ(c.smoothing, 0);
  EXPECT_EQ(c.lr_decay, 1);
  EXPECT_TRUE(c.stand_reuse_gradient);
  EXPECT_TRUE(c.b_lap.form == BLapForm::abs_z);
  EXPECT_EQ(c.check.tilt_key, "atlas3d-restart-check");  // not a config key: it only keys the check's tilts
  // The default restarts, as the loop will run them (§5.9): over the base, without restarts of their own.
  ASSERT_EQ(c.restarts.size(), 2u);
  const RefineConfig r2 = restart_config(c, 1);
  EXPECT_EQ(r2.budget_backoffs, 8);
  EXPECT_EQ(r2.iterations, 4000);
  EXPECT_EQ(r2.budget_backoff_lr, 0.7);
  EXPECT_EQ(r2.budget_backoff_fidelity, 2);
  EXPECT_EQ(r2.stand_backtrack, 0);
  EXPECT_EQ(r2.weights.stable, 5e5);
  EXPECT_EQ(r2.weights.margin, 1e5);
  EXPECT_EQ(r2.margin.target_rad, 0.1);
  EXPECT_EQ(r2.pull_back.steps, 4);
  EXPECT_EQ(c.pull_back.steps, 0);  // the first attempt's result is returned as it ends
  EXPECT_EQ(c.subdivide_below, 300);
  EXPECT_EQ(c.check.chamfer_at_most, 0.01);
  const RefineConfig r = restart_config(c, 0);
  EXPECT_EQ(r.iterations, 2000);
  EXPECT_EQ(r.stand_backtrack, 10);
  EXPECT_EQ(r.stand_backtrack_lr, 0.5);
  EXPECT_EQ(r.weights.stable, 5e5);
  EXPECT_EQ(r.weights.margin, 1e5);
  EXPECT_EQ(c.weights.margin, 0);   // the first attempt is the loop without L_margin
  EXPECT_EQ(r.weights.stand, 1e5);  // the rest is the base's
  EXPECT_TRUE(r.restarts.empty());
}

TEST(RefineConfig, OverridesFromAFileAndRoundTrips) {
  const MethodConfig m =
      load_method_config(write_temp("atlas_refine_override.json",
                                    R"({"iterations": 42, "weights": {"b_lap": 1e6}, "adam": {"lr_fraction": 1e-3},
          "stand": {"T_max": 1.5, "profile": "exact"}, "b_lap": {"form": "norm"},
          "stop": {"skip_if_standing": false, "chamfer_budget": 0.005}})"));
  const RefineConfig c = refine_config_from_json(m.values, m.source);
  EXPECT_EQ(c.iterations, 42);
  EXPECT_EQ(c.weights.b_lap, 1e6);
  EXPECT_EQ(c.weights.normal, 2e3);  // untouched keys keep their defaults
  EXPECT_EQ(c.lr_fraction, 1e-3);
  EXPECT_EQ(c.T_max, 1.5);
  EXPECT_EQ(c.profile, "exact");
  EXPECT_TRUE(c.b_lap.form == BLapForm::norm);
  EXPECT_FALSE(c.skip_if_standing);
  EXPECT_EQ(c.chamfer_budget, 0.005);
  EXPECT_EQ(c.smoothing, 0);
  EXPECT_EQ(c.lr_decay, 1);
  EXPECT_EQ(to_json(refine_config_from_json(to_json(c), "round trip")), to_json(c));
}

TEST(RefineConfig, UnknownKeysAndBadValuesNameTheFileAndKey) {
  const std::string path = write_temp("atlas_refine_bad.json", R"({"weights": {"normall": 1}})");
  const MethodConfig m = load_method_config(path);
  try {
    refine_config_from_json(m.values, m.source);
    FAIL() << "unknown key accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("weights.normall"), std::string::npos) << e.what();
  }
  EXPECT_THROW(refine_config_from_json(nlohmann::json::parse(R"({"iterations": "many"})"), "f"), std::invalid_argument);
  EXPECT_THROW(refine_config_from_json(nlohmann::json::parse(R"({"stand": {"T_min": 3}})"), "f"),
               std::invalid_argument);
  EXPECT_THROW(refine_config_from_json(nlohmann::json::parse(R"({"stand": {"profile": "x"}})"), "f"),
               std::invalid_argument);
  EXPECT_THROW(load_method_config(write_temp("atlas_refine_broken.json", "{nope")), std::invalid_argument);
  EXPECT_THROW(load_method_config("/nonexistent/config.json"), std::invalid_argument);
}

TEST(RefineConfig, RestartsAreConfigsOverTheBase) {
  const RefineConfig c = refine_config_from_json(nlohmann::json::parse(R"({"iterations": 50, "weights": {"normal": 7},
                                "restarts": [{"weights": {"stable": 3e5}}, {"iterations": 9, "stand": {"backtrack": 4}}],
                                "check": {"trials": 5}})"),
                                                 "f");
  ASSERT_EQ(c.restarts.size(), 2u);
  EXPECT_EQ(c.check.trials, 5);
  const RefineConfig r0 = restart_config(c, 0), r1 = restart_config(c, 1);
  EXPECT_EQ(r0.weights.stable, 3e5);
  EXPECT_EQ(r0.weights.normal, 7);  // the base's, not the default
  EXPECT_EQ(r0.iterations, 50);
  EXPECT_EQ(r1.iterations, 9);
  EXPECT_EQ(r1.stand_backtrack, 4);
  EXPECT_EQ(r1.weights.stable, c.weights.stable);
  EXPECT_TRUE(r0.restarts.empty());
  EXPECT_EQ(to_json(refine_config_from_json(to_json(c), "round trip")), to_json(c));
  // "restarts": [] turns them off.
  EXPECT_TRUE(refine_config_from_json(nlohmann::json::parse(R"({"restarts": []})"), "f").restarts.empty());
  // A bad key inside a restart names the file and the restart.
  try {
    refine_config_from_json(nlohmann::json::parse(R"({"restarts": [{}, {"stand": {"backtrak": 1}}]})"), "cfg.json");
    FAIL() << "bad restart accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cfg.json restarts[1]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("stand.backtrak"), std::string::npos) << e.what();
  }
  EXPECT_THROW(refine_config_from_json(nlohmann::json::parse(R"({"restarts": {"iterations": 3}})"), "f"),
               std::invalid_argument);
  EXPECT_THROW(refine_config_from_json(nlohmann::json::parse(R"({"restarts": [{"restarts": []}]})"), "f"),
               std::invalid_argument);
}

/// A 0.2 x 0.2 x 0.4 box sheared so its top overhangs by 0.208: the centre of mass sits 0.104 off the
/// base's centre, beyond its 0.1 half-width. It falls. Placed upright, with UVs.
Mesh overhanging_box() {
  Mesh m = test::box(0.2, 0.2, 0.4, Eigen::Vector3d(0, 0, 0.2), 3);
  m.V.col(0) += 0.52 * m.V.col(2);
  m.UV = m.V.leftCols(2);
  place_upright(m, atlas3d_mass_properties(m.V, m.F, 1000).com);
  return m;
}

/// Perturbation success of the upright mesh `m` over 20 trials at `phi_max`.
double success_at(const Mesh& m, double phi_max) {
  const PhysicsProfile p = physics_profile("atlas3d");
  const PlacedBody body(m, atlas3d_mass_properties(m.V, m.F, p.density), p, ground_plane());
  PerturbationSettings st;
  st.phi_max = {phi_max};
  st.trials = 20;
  return perturbation_sweep(body, "box", st).success_rate[0];
}

double stand_loss(const Mesh& m, double T) {
  Mesh placed = m;
  placed.V.col(2).array() -= placed.V.col(2).minCoeff();
  StandSettings s;
  s.T = T;
  return L_stand(placed, s).value;
}

TEST(Atlas3d, StandsAFallingBoxBetterAndKeepsTopologyAndUVs) {
  const Mesh m = overhanging_box();
  const double stable0 = L_stable(m.V, m.F).value, stand0 = stand_loss(m, 2.0);
  const double success0 = success_at(m, 0.02);
  ASSERT_GT(stable0, 0);
  ASSERT_GT(stand0, 0.1);
  ASSERT_EQ(success0, 0.0);
  RefineConfig c;
  c.iterations = 1000;
  c.chamfer_budget = 0;  // the budget has its own test; here the loop runs its course
  RefineLog log;
  Guidance none;
  const Mesh out = refine_atlas3d(m, c, none, &log);
  const double stable1 = L_stable(out.V, out.F).value, stand1 = stand_loss(out, 2.0), success1 = success_at(out, 0.02);
  std::printf(
      "[ refine   ] overhanging box: L_stable %.3e -> %.3e, L_stand(2 s) %.3e -> %.3e, success at 0.02 %.2f -> %.2f, "
      "%zu iterations (%s)\n",
      stable0, stable1, stand0, stand1, success0, success1, log.iterations.size(), log.stop_reason.c_str());
  // Within the default 1000 iterations it stands up from the perturbed starts (before: none).
  // L_stable, whose gradient is small next to L_stand's and so damped by eps_relative, is not
  // bound to fall: here it rises a little.
  EXPECT_GE(success1, 0.95);
  EXPECT_LT(stand1, 0.1 * stand0);
  EXPECT_EQ(out.V.rows(), m.V.rows());
  EXPECT_EQ(out.F, m.F);
  EXPECT_EQ(out.UV, m.UV);
  ASSERT_FALSE(log.iterations.empty());
  EXPECT_TRUE(log.iterations[0].stand_evaluated);
  EXPECT_FALSE(log.iterations[1].stand_evaluated);
  EXPECT_EQ(log.iterations[0].T, 0.5);
}

TEST(Atlas3d, AStandingBoxIsReturnedUnchanged) {
  const Mesh m = test::box(0.3, 0.3, 0.3, Eigen::Vector3d(0, 0, 0.15), 2);
  RefineLog log;
  const Mesh out = Atlas3dMethod().refine(m, MethodConfig{}, &log);
  EXPECT_EQ(out.V, m.V);
  EXPECT_TRUE(log.iterations.empty());
  EXPECT_NE(log.stop_reason.find("already stands"), std::string::npos) << log.stop_reason;
  EXPECT_EQ(log.config["weights"]["stable"], 1e5);
  EXPECT_EQ(log.attempts.size(), 1u);  // no restart for what already stands
}

TEST(Atlas3d, AnL_standTheAuthorsStepCannotRunFallsBackToTheStableStep) {
  // A standing 0.14 m cube (2.7 kg) is integration_unstable at 1 ms: L_stand's first run (the
  // already-stands test) fails there, runs again at the cube's stable step, and the cube is
  // returned as it is; the log keeps both steps. Without the fallback the refinement fails.
  const Mesh m = test::box(0.14, 0.14, 0.14, Eigen::Vector3d(0, 0, 0.07), 2);
  RefineLog log;
  const Mesh out = Atlas3dMethod().refine(m, MethodConfig{}, &log);
  EXPECT_EQ(out.V, m.V);
  EXPECT_NE(log.stop_reason.find("already stands"), std::string::npos) << log.stop_reason;
  ASSERT_TRUE(log.changes.contains("stable_step_fallback")) << log.changes.dump();
  const nlohmann::json& fb = log.changes["stable_step_fallback"];
  EXPECT_EQ(fb["authors_dt"].get<double>(), 1e-3);
  EXPECT_LT(fb["dt"].get<double>(), 1e-3);
  EXPECT_NEAR(std::fmod(0.1 / fb["dt"].get<double>() + 1e-9, 1.0), 0.0, 1e-6);  // whole in every T
  EXPECT_NE(fb["reason"].get<std::string>().find("integration_unstable"), std::string::npos);
  EXPECT_EQ(log.attempts.size(), 1u);
  RefineLog off;
  EXPECT_THROW(Atlas3dMethod().refine(m, MethodConfig{{{"dt_fallback", false}}, "test"}, &off), IntegrationUnstable);
}

TEST(Atlas3d, TheEarlyExitIsTheReportsDefinitionOfStanding) {
  // Skipped exactly when the mesh stands as placed (engine/sim/standing.h), the test the report
  // counts fallers with: a standing box, one leaning past its edge, a thin slab leaning a little.
  const PhysicsProfile p = physics_profile("atlas3d");
  auto leaning = [](Mesh m, double deg) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(deg * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix();
    m.V = (m.V * R.transpose()).eval();
    m.V.col(2).array() -= m.V.col(2).minCoeff();
    return m;
  };
  const std::vector<std::pair<const char*, Mesh>> shapes = {
      {"box", test::box(0.3, 0.3, 0.3, Eigen::Vector3d(0, 0, 0.15), 2)},
      {"falling", leaning(test::box(0.2, 0.2, 0.8, Eigen::Vector3d(0, 0, 0.4), 2), 20)},
      {"slab", leaning(test::box(0.6, 0.1, 0.6, Eigen::Vector3d(0, 0, 0.3), 2), 4)}};
  const MethodConfig none{nlohmann::json{{"iterations", 0}, {"restarts", nlohmann::json::array()}}, "test"};
  for (const auto& [name, m] : shapes) {
    Mesh placed = m;
    place_upright(placed, mass_properties(placed, p.mass, p.density).com);
    const MassProperties mp = mass_properties(placed, p.mass, p.density);
    const bool standable = static_stability_in_band(placed.V, mp.com, 0.005).standable;
    const double trd_value = check_standing(placed, p, StandCheckSettings{}).trd;
    RefineLog log;
    Atlas3dMethod().refine(m, none, &log);
    const bool skipped = log.stop_reason.find("already stands") != std::string::npos;
    EXPECT_EQ(skipped, stands_as_placed(trd_value, standable))
        << name << ": TRD " << trd_value << ", standable " << standable << ": " << log.stop_reason;
  }
}

TEST(Atlas3d, TwoRunsGiveBitwiseTheSameMesh) {
  // The loop evaluates its terms in two halves on the task pool; the sums are taken in a fixed
  // order, so two runs on two threads and a serial run (one thread: the halves one after the
  // other) give bitwise the same mesh and the same log (docs/methods.md, "each iteration's terms").
  const Mesh m = overhanging_box();
  RefineConfig c;
  c.iterations = 80;
  c.chamfer_budget = 0.5;
  Guidance none;
  RefineLog a, b, serial_log;
  set_worker_threads(2);
  const Mesh first = refine_atlas3d(m, c, none, &a), second = refine_atlas3d(m, c, none, &b);
  set_worker_threads(1);
  const Mesh serial = refine_atlas3d(m, c, none, &serial_log);
  set_worker_threads(0);
  EXPECT_GT((first.V - m.V).cwiseAbs().maxCoeff(), 0);
  EXPECT_EQ(first.V, second.V);
  EXPECT_EQ(first.V, serial.V);
  EXPECT_EQ(a.stop_reason, serial_log.stop_reason);
  ASSERT_EQ(a.iterations.size(), b.iterations.size());
  ASSERT_EQ(a.iterations.size(), serial_log.iterations.size());
  for (size_t k = 0; k < a.iterations.size(); ++k) {
    EXPECT_EQ(a.iterations[k].total, b.iterations[k].total) << k;
    EXPECT_EQ(a.iterations[k].total, serial_log.iterations[k].total) << k;
    ASSERT_EQ(a.iterations[k].terms.size(), serial_log.iterations[k].terms.size()) << k;
    for (size_t t = 0; t < a.iterations[k].terms.size(); ++t)
      EXPECT_EQ(a.iterations[k].terms[t].raw, serial_log.iterations[k].terms[t].raw)
          << k << " " << a.iterations[k].terms[t].name;
  }
}

TEST(Atlas3d, BacktrackingReturnsToTheBestIterateAtT) {
  const Mesh m = overhanging_box();
  RefineConfig c;
  c.iterations = 400;
  c.chamfer_budget = 0;
  c.lr_fraction = 1e-2;  // ten times the default step: L_stand overshoots
  c.stand_backtrack = 2;
  RefineLog log;
  Guidance none;
  refine_atlas3d(m, c, none, &log);
  auto raw = [](const IterationRecord& r, const std::string& name) {
    for (const TermValue& t : r.terms)
      if (t.name == name) return t.raw;
    return -1.0;
  };
  int backtracks = 0;
  for (size_t k = 1; k + 1 < log.iterations.size(); ++k) {
    const IterationRecord& r = log.iterations[k];
    if (!r.backtracked) continue;
    ++backtracks;
    // The best iterate at this T: the lowest L_stand of the earlier, accepted checks at the same T.
    size_t b = k;
    for (size_t j = 0; j < k; ++j) {
      const IterationRecord& q = log.iterations[j];
      if (q.stand_evaluated && !q.backtracked && q.T == r.T &&
          (b == k || raw(q, "stand") < raw(log.iterations[b], "stand")))
        b = j;
    }
    ASSERT_LT(b, k);
    EXPECT_GT(raw(r, "stand"), c.stand_backtrack * raw(log.iterations[b], "stand"));
    // The next iteration starts from that iterate's vertices: its other losses are bitwise the same.
    EXPECT_EQ(raw(log.iterations[k + 1], "stable"), raw(log.iterations[b], "stable")) << "iteration " << k;
    EXPECT_EQ(raw(log.iterations[k + 1], "normal"), raw(log.iterations[b], "normal")) << "iteration " << k;
    EXPECT_EQ(log.iterations[k + 1].lr, c.stand_backtrack_lr * log.iterations[k - 1].lr) << "iteration " << k;
  }
  std::printf("[ refine   ] overhanging box, lr 1e-2: %d backtracks in %zu iterations (%s)\n", backtracks,
              log.iterations.size(), log.stop_reason.c_str());
  EXPECT_GE(backtracks, 1);
}

TEST(Atlas3d, AResultThatFailsTheCheckIsRefinedAgain) {
  const Mesh m = overhanging_box();
  MethodConfig mc;
  mc.values = nlohmann::json::parse(R"({"iterations": 5, "stop": {"chamfer_budget": 0},
                                        "restarts": [{"iterations": 1000}],
                                        "check": {"trials": 10, "trd_below": 0.1, "chamfer_at_most": 0}})");
  // (The box settles onto its base with TRD about 0.025 whatever the attempt: the check here is on success.)
  RefineLog log;
  const Mesh out = Atlas3dMethod().refine(m, mc, &log);
  ASSERT_EQ(log.attempts.size(), 2u) << log.attempts.dump();
  EXPECT_FALSE(log.attempts[0]["check"]["passed"].get<bool>());  // 5 iterations do not make it stand
  EXPECT_TRUE(log.attempts[1]["check"]["passed"].get<bool>()) << log.attempts.dump();
  // Neither Chamfer distance was measured (chamfer_at_most 0; the first does not stand): null, not 0.
  EXPECT_TRUE(log.attempts[0]["check"]["chamfer"].is_null()) << log.attempts.dump();
  EXPECT_TRUE(log.attempts[1]["check"]["chamfer"].is_null()) << log.attempts.dump();
  EXPECT_EQ(log.returned_attempt, 1);
  EXPECT_EQ(log.iterations.front().attempt, 0);
  EXPECT_EQ(log.iterations.back().attempt, 1);
  EXPECT_EQ(log.iterations.size(), 5 + log.attempts[1]["iterations"].get<size_t>());
  EXPECT_GE(success_at(out, 0.02), 0.95);  // under other tilts than the check's
  EXPECT_EQ(out.F, m.F);
  EXPECT_EQ(out.UV, m.UV);
}

/// The static margin of `m` as evaluate measures it (support band 0.5 % of the height).
double static_margin(const Mesh& m) {
  const double height = m.V.col(2).maxCoeff() - m.V.col(2).minCoeff();
  return static_stability(m.V, signed_volume_centroid(m.V, m.F), 0.005 * height).margin_rad;
}

TEST(Atlas3d, TheMarginTermGivesTheMarginItAsksFor) {
  // Without L_margin the loop leaves the overhanging box's centre of mass outside the base as
  // evaluate's support band sees it; asked for 0.25 rad, it ends with at least that margin, and
  // the stop rule waits for it.
  const Mesh m = overhanging_box();
  ASSERT_LT(static_margin(m), 0);
  RefineConfig c;
  c.chamfer_budget = 0;
  c.restarts.clear();
  Guidance none;
  RefineLog plain_log, margin_log;
  const Mesh plain = refine_atlas3d(m, c, none, &plain_log);
  c.weights.margin = 1e5;
  c.margin.target_rad = 0.25;
  const Mesh widened = refine_atlas3d(m, c, none, &margin_log);
  std::printf("[ refine   ] overhanging box: static margin %.3f rad -> %.3f without L_margin (%s), %.3f with it (%s)\n",
              static_margin(m), static_margin(plain), plain_log.stop_reason.c_str(), static_margin(widened),
              margin_log.stop_reason.c_str());
  EXPECT_LT(static_margin(plain), c.margin.target_rad);
  EXPECT_GE(static_margin(widened), c.margin.target_rad);
  EXPECT_NE(margin_log.stop_reason.find("and L_margin = 0"), std::string::npos) << margin_log.stop_reason;
  EXPECT_EQ(plain_log.stop_reason.find("L_margin"), std::string::npos) << plain_log.stop_reason;
  EXPECT_EQ(widened.F, m.F);
  EXPECT_EQ(widened.UV, m.UV);
}

TEST(Atlas3d, APassingResultIsPulledBackTowardItsInput) {
  // Asked for a 0.25 rad margin, the loop leaves the box more room than the check needs; the
  // pull-back returns the blend closest to the input that still passes the check and keeps a
  // 0.05 rad margin, and it stands under other tilts than the check's.
  const Mesh m = overhanging_box();
  MethodConfig mc;
  const char* config = R"({"stop": {"chamfer_budget": 0}, "restarts": [], "weights": {"margin": 1e5},
                           "margin": {"target_rad": 0.25}, "check": {"trials": 10, "trd_below": 0.1, "chamfer_at_most": 0},
                           "pull_back": {"steps": %d, "margin_at_least": 0.05}})";
  char text[400];
  std::snprintf(text, sizeof text, config, 0);
  mc.values = nlohmann::json::parse(text);
  RefineLog plain_log, pulled_log;
  const Mesh plain = Atlas3dMethod().refine(m, mc, &plain_log);
  std::snprintf(text, sizeof text, config, 4);
  mc.values = nlohmann::json::parse(text);
  const Mesh pulled = Atlas3dMethod().refine(m, mc, &pulled_log);
  ASSERT_TRUE(pulled_log.attempts[0]["check"]["passed"].get<bool>()) << pulled_log.attempts.dump();
  EXPECT_FALSE(plain_log.attempts[0].contains("pull_back"));
  const nlohmann::json& pb = pulled_log.attempts[0]["pull_back"];
  const double alpha = pb["alpha"].get<double>();
  const double d_plain = surface_distance(m, plain).chamfer, d_pulled = surface_distance(m, pulled).chamfer;
  std::printf(
      "[ refine   ] overhanging box: pulled back to alpha %.4f; margin %.3f -> %.3f rad, Chamfer %.3g -> %.3g (%s)\n",
      alpha, static_margin(plain), static_margin(pulled), d_plain, d_pulled, pulled_log.stop_reason.c_str());
  EXPECT_LT(alpha, 1);
  EXPECT_EQ(pb["blends"].get<int>(), 4);
  // The returned blend's check: every one of its trials succeeded (pull_back.success_at_least 1).
  EXPECT_EQ(pulled_log.attempts[0]["check"]["success"].get<double>(), 1.0) << pulled_log.attempts.dump();
  EXPECT_EQ(pulled.V, blend(m, plain, alpha).V);  // the line from the input to the same result
  EXPECT_GE(static_margin(pulled), 0.05);
  EXPECT_LT(static_margin(pulled), static_margin(plain));
  EXPECT_LT(d_pulled, d_plain);
  EXPECT_GE(success_at(pulled, 0.02), 0.95);
  EXPECT_NE(pulled_log.stop_reason.find("pulled back to alpha"), std::string::npos) << pulled_log.stop_reason;
  EXPECT_EQ(pulled.F, m.F);
  EXPECT_EQ(pulled.UV, m.UV);
}

TEST(Atlas3d, AMeshThatOnlySettlesIsRefinedNotSkipped) {
  // A wide low box tilted 0.02 rad rests on one edge: not standable as placed (its support is a
  // segment), yet it only settles back flat, so L_stand(2 s) ~ 2 (0.02)^2 < 1e-3. The skip test
  // must not call it standing.
  Mesh m = test::rotated(test::box(0.6, 0.6, 0.3, Eigen::Vector3d::Zero(), 2),
                         Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitX()).toRotationMatrix());
  place_upright(m, atlas3d_mass_properties(m.V, m.F, 1000).com);
  ASSERT_LT(stand_loss(m, 2.0), 1e-3);
  RefineConfig c;
  c.iterations = 20;
  RefineLog log;
  Guidance none;
  refine_atlas3d(m, c, none, &log);
  EXPECT_EQ(log.stop_reason.find("already stands"), std::string::npos) << log.stop_reason;
  EXPECT_FALSE(log.iterations.empty());
}

/// Records what the loop hands to the guidance seam and returns a pull of every vertex along +x.
class RecordingGuidance : public Guidance {
 public:
  std::vector<int> iterations;
  std::string name() const override { return "recording"; }
  LossValue guidance(const Mesh& current, int iteration) override {
    iterations.push_back(iteration);
    LossValue l;
    l.value = 1;
    l.gradient = Eigen::MatrixX3d::Zero(current.V.rows(), 3);
    l.gradient.col(0).setConstant(-1.0);
    return l;
  }
};

TEST(Atlas3d, GuidanceIsCalledEveryIterationWithItsWeight) {
  const Mesh m = overhanging_box();
  RefineConfig c;
  c.iterations = 5;
  c.weights = RefineWeights{0, 0, 0, 0, 0, 0, 2.0};  // guidance alone
  RecordingGuidance g;
  RefineLog log;
  const Mesh out = refine_atlas3d(m, c, g, &log);
  EXPECT_EQ(g.iterations, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(log.iterations[0].terms.back().name, "stand");
  bool found = false;
  for (const TermValue& t : log.iterations[0].terms)
    if (t.name == "guidance") found = t.weighted == 2.0;
  EXPECT_TRUE(found);
  EXPECT_GT((out.V - m.V).col(0).minCoeff(), 0);  // every vertex moved along +x
}

TEST(Atlas3d, TheFidelityBudgetBoundsTheReturnedMesh) {
  const Mesh m = overhanging_box();
  const double diagonal = (m.V.colwise().maxCoeff() - m.V.colwise().minCoeff()).norm();
  RefineConfig c;
  c.chamfer_budget = 0.002;
  RefineLog log;
  Guidance none;
  const Mesh out = refine_atlas3d(m, c, none, &log);
  EXPECT_EQ(log.stop_reason.rfind("fidelity budget", 0), 0u) << log.stop_reason;
  SurfaceDistanceSettings sds;
  sds.samples = c.chamfer_budget_samples;  // the loop's own measure: the same samples
  const double d = surface_distance(m, out, sds).chamfer;
  EXPECT_GT(d, 0);
  EXPECT_LE(d, 0.002 * diagonal);
  EXPECT_EQ(out.F, m.F);
}

/// A guidance whose gradient is fixed, recording the vertices the loop hands it on every iteration
/// (the iterate before that iteration's step).
class PushGuidance : public Guidance {
 public:
  explicit PushGuidance(Eigen::MatrixX3d gradient) : gradient_(std::move(gradient)) {}
  std::vector<Eigen::MatrixX3d> seen;
  std::string name() const override { return "push"; }
  LossValue guidance(const Mesh& current, int /*iteration*/) override {
    seen.push_back(current.V);
    LossValue l;
    l.gradient = gradient_;
    return l;
  }

 private:
  Eigen::MatrixX3d gradient_;
};

/// ||K D|| / ||D||, K = degree - adjacency of F's edge graph: 0 for a translation, sqrt(d (d + 1))
/// for a displacement of one vertex of degree d.
double roughness(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& D) {
  Eigen::MatrixX3d KD = Eigen::MatrixX3d::Zero(D.rows(), 3);
  for (const auto& [i, j] : directed_edges(F)) KD.row(i) += D.row(i) - D.row(j);
  return KD.norm() / D.norm();
}

/// Guidance alone (every other weight 0), no budget, no skip: the loop's steps are Adam's on the
/// push and nothing else.
RefineConfig push_only(int iterations) {
  RefineConfig c;
  c.iterations = iterations;
  c.weights = RefineWeights{0, 0, 0, 0, 0, 0, 1.0};
  c.chamfer_budget = 0;
  c.skip_if_standing = false;
  return c;
}

TEST(Atlas3d, ADecayingStepSizeShrinksEveryStepGeometrically) {
  // A constant push of every vertex along +x: Adam's bias-corrected moments are then g and g^2, so
  // each step moves every vertex by lr_k / (1 + eps_relative) (eps_relative of the largest
  // sqrt(v_hat) = 1 is added to it), and lr_k = lr_fraction diagonal lr_decay^(k / (iterations - 1)).
  const Mesh m = overhanging_box();
  const double diagonal = (m.V.colwise().maxCoeff() - m.V.colwise().minCoeff()).norm();
  const int n = 30;
  RefineConfig c = push_only(n);
  c.lr_decay = 0.1;
  // Strong enough that the fidelity terms hold the mesh far outside the budget even at 16 times
  // their weights (their pull grows with the distance moved).
  Eigen::MatrixX3d push = Eigen::MatrixX3d::Zero(m.V.rows(), 3);
  push.col(0).setConstant(-1e4);
  PushGuidance g(push);
  RefineLog log;
  refine_atlas3d(m, c, g, &log);
  ASSERT_EQ(log.iterations.size(), size_t(n));
  ASSERT_EQ(g.seen.size(), size_t(n));
  const double lr0 = c.lr_fraction * diagonal;
  EXPECT_NEAR(log.iterations.front().lr, lr0, 1e-15 * lr0);
  EXPECT_NEAR(log.iterations.back().lr, 0.1 * lr0, 1e-14 * lr0);  // lr_decay times the first, at the last
  for (int k = 0; k < n; ++k) {
    const double lr = lr0 * std::pow(0.1, double(k) / (n - 1));
    EXPECT_NEAR(log.iterations[k].lr, lr, 1e-14 * lr0) << k;
    if (k + 1 == n) break;
    const Eigen::MatrixX3d step = g.seen[k + 1] - g.seen[k];
    EXPECT_NEAR(step.col(0).minCoeff(), lr / (1 + c.eps_relative), 1e-12 * lr0) << "step " << k;
    EXPECT_NEAR(step.col(0).maxCoeff(), lr / (1 + c.eps_relative), 1e-12 * lr0) << "step " << k;
    EXPECT_EQ(step.rightCols(2).cwiseAbs().maxCoeff(), 0.0) << "step " << k;
  }
  // The last step is a tenth of the first (constant lr: all the same).
  const double first = (g.seen[1] - g.seen[0])(0, 0), last = (g.seen[n - 1] - g.seen[n - 2])(0, 0);
  EXPECT_NEAR(last / first, std::pow(0.1, double(n - 2) / (n - 1)), 1e-10);
}

TEST(Atlas3d, SmoothStepsTurnAOneVertexPushIntoASmoothUpdate) {
  // A push on one vertex: plain Adam moves that vertex alone (the others have no gradient); smooth
  // steps (Adam on (I + 4 K) V, one second moment for all coordinates) move a patch around it, less
  // and less with the graph distance, in the push's direction only, and the displacement is far
  // less rough (by about a fifth per ring at smoothing 4); the far side of the box barely moves. A push on every vertex
  // (a translation, in K's null space) passes unsmoothed.
  const Mesh m = test::box(0.4, 0.4, 0.4, Eigen::Vector3d(0, 0, 0.2), 8);
  Eigen::Index top = 0;  // the centre of the top face, degree 6
  (m.V.rowwise() - Eigen::RowVector3d(0, 0, 0.4)).rowwise().norm().minCoeff(&top);
  ASSERT_LT((m.V.row(top) - Eigen::RowVector3d(0, 0, 0.4)).norm(), 1e-12);
  const double diagonal = (m.V.colwise().maxCoeff() - m.V.colwise().minCoeff()).norm();
  // Graph distance from `top` (breadth first over the edge graph), up to 4.
  std::vector<int> ring(static_cast<size_t>(m.V.rows()), -1);
  ring[static_cast<size_t>(top)] = 0;
  const std::vector<std::pair<int, int>> edges = directed_edges(m.F);
  for (int d = 0; d < 4; ++d)
    for (const auto& [i, j] : edges)
      if (ring[static_cast<size_t>(i)] == d && ring[static_cast<size_t>(j)] < 0) ring[static_cast<size_t>(j)] = d + 1;
  auto first_step = [&](double smoothing, const Eigen::MatrixX3d& push) {
    RefineConfig c = push_only(2);
    c.smoothing = smoothing;
    PushGuidance g(push);
    refine_atlas3d(m, c, g, nullptr);
    EXPECT_EQ(g.seen.size(), 2u);
    return Eigen::MatrixX3d(g.seen[1] - g.seen[0]);
  };
  Eigen::MatrixX3d spike = Eigen::MatrixX3d::Zero(m.V.rows(), 3);
  spike(top, 0) = -1.0;
  const double lr = RefineConfig{}.lr_fraction * diagonal, full = lr / (1 + RefineConfig{}.eps_relative);
  const Eigen::MatrixX3d plain = first_step(0, spike), smooth = first_step(4, spike);
  // Plain: one vertex, by lr / (1 + eps_relative).
  EXPECT_NEAR(plain(top, 0), full, 1e-12 * lr);
  EXPECT_EQ((plain.array() != 0).count(), 1);
  // Smooth: the neighbourhood moves along +x, falling off ring by ring; y and z stay (up to the
  // rounding of V = (I + 4 K)^-1 U).
  double ring_mean[5] = {0, 0, 0, 0, 0};
  int ring_count[5] = {0, 0, 0, 0, 0};
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    const int d = ring[static_cast<size_t>(i)];
    if (d < 0) continue;
    ring_mean[d] += smooth(i, 0);
    ++ring_count[d];
    EXPECT_GT(smooth(i, 0), 0) << "vertex " << i << " ring " << d;
  }
  for (int d = 0; d < 5; ++d) ring_mean[d] /= ring_count[d];
  // The bottom face, opposite the push: a patch, not the whole box (per-coordinate Adam moved it by
  // half the pushed vertex's step).
  double far = 0;
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    if (m.V(i, 2) < 1e-12) far = std::max(far, std::abs(smooth(i, 0)));
  std::printf(
      "[ smooth   ] one-vertex push, smoothing 4: x moves by ring %.4g %.4g %.4g %.4g %.4g (plain %.4g, one vertex), "
      "far side %.3g; roughness %.3g (plain %.3g)\n",
      ring_mean[0], ring_mean[1], ring_mean[2], ring_mean[3], ring_mean[4], plain(top, 0), far, roughness(m.F, smooth),
      roughness(m.F, plain));
  EXPECT_EQ(ring_count[1], 6);
  for (int d = 0; d < 4; ++d) EXPECT_GT(ring_mean[d], ring_mean[d + 1]) << "ring " << d;
  EXPECT_LT(smooth(top, 0), plain(top, 0) * (1 + 1e-9));
  EXPECT_LT(far, 0.1 * smooth(top, 0)) << "the far side moved " << far;  // 7.5 % measured
  EXPECT_LT(ring_mean[4], 0.5 * ring_mean[0]);
  EXPECT_LT(smooth.rightCols(2).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_NEAR(roughness(m.F, plain), std::sqrt(6.0 * 7.0), 1e-12);  // one vertex of degree 6
  EXPECT_LT(roughness(m.F, smooth), 0.2 * roughness(m.F, plain));
  // A translation passes unchanged: (I + 4 K) 1 = 1.
  Eigen::MatrixX3d all = Eigen::MatrixX3d::Zero(m.V.rows(), 3);
  all.col(0).setConstant(-1.0);
  const Eigen::MatrixX3d moved = first_step(4, all);
  EXPECT_NEAR((moved.col(0).array() - full).abs().maxCoeff(), 0.0, 1e-9 * lr);
}

TEST(Atlas3d, SmoothStepsAndADecayingStepSizeOnTheLoopsOwnLosses) {
  // 40 steps on the loop's losses: plain; smoothing 4; smoothing 4 with lr_decay 0.1. The iterate
  // before the last step is compared (recorded through a guidance with zero gradient, which changes
  // nothing), since the loop may hand back the input when L_stand(T_max) got worse.
  const Mesh m = overhanging_box();
  struct Run {
    Eigen::MatrixX3d moved;
    RefineLog log;
    Mesh out;
  };
  auto run = [&](double smoothing, double lr_decay) {
    RefineConfig c;
    c.iterations = 40;
    c.chamfer_budget = 0;
    c.smoothing = smoothing;
    c.lr_decay = lr_decay;
    c.weights.guidance = 1;
    PushGuidance recorder(Eigen::MatrixX3d::Zero(m.V.rows(), 3));
    Run r;
    r.out = refine_atlas3d(m, c, recorder, &r.log);
    EXPECT_EQ(r.log.iterations.size(), 40u);
    r.moved = recorder.seen.back() - m.V;
    return r;
  };
  const Run plain = run(0, 1), smooth = run(4, 1), decayed = run(4, 0.1);
  const double rp = roughness(m.F, plain.moved), rs = roughness(m.F, smooth.moved);
  std::printf(
      "[ smooth   ] overhanging box, 39 steps: roughness of the update %.3g (smoothing 4) against %.3g (plain); "
      "moved %.3g (lr_decay 0.1) against %.3g\n",
      rs, rp, decayed.moved.norm(), smooth.moved.norm());
  ASSERT_GT(plain.moved.norm(), 0);
  EXPECT_LT(rs, 0.25 * rp);
  // lr: constant, or geometric from lr_fraction x diagonal down to a tenth of it at the last iteration.
  const double lr0 = RefineConfig{}.lr_fraction * (m.V.colwise().maxCoeff() - m.V.colwise().minCoeff()).norm();
  for (size_t k = 0; k < 40; ++k) {
    EXPECT_NEAR(smooth.log.iterations[k].lr, lr0, 1e-15 * lr0) << k;
    EXPECT_NEAR(decayed.log.iterations[k].lr, lr0 * std::pow(0.1, double(k) / 39), 1e-14 * lr0) << k;
  }
  EXPECT_LT(decayed.moved.norm(), 0.8 * smooth.moved.norm());
  for (const Run* r : {&plain, &smooth, &decayed}) {
    EXPECT_TRUE(r->out.V.allFinite());
    EXPECT_EQ(r->out.F, m.F);
    EXPECT_EQ(r->out.UV, m.UV);
  }
}

}  // namespace
}  // namespace atlas

namespace atlas {
namespace {

TEST(Atlas3d, BudgetBackoffsGoBackWithAShorterStepAndMoreFidelity) {
  // A push on every vertex along +x against the fidelity terms: the budget (a tight 0.002 of the
  // diagonal, measured every 10 iterations) is crossed again and again. With 2 backoffs the loop
  // goes back twice, each time to the last iterate within the budget (its losses bitwise the same
  // on the next iteration), with lr halved and the laplacian and chamfer weights times 4; the third
  // crossing stops it and the reason counts the backoffs.
  const Mesh m = overhanging_box();
  RefineConfig c = push_only(400);
  c.weights.laplacian = 2e5;
  c.weights.chamfer = 6e5;
  c.chamfer_budget = 0.002;
  c.chamfer_budget_every = 10;
  c.budget_backoffs = 2;
  // Strong enough that the fidelity terms hold the mesh far outside the budget even at 16 times
  // their weights (their pull grows with the distance moved).
  Eigen::MatrixX3d push = Eigen::MatrixX3d::Zero(m.V.rows(), 3);
  push.col(0).setConstant(-1e4);
  PushGuidance g(push);
  RefineLog log;
  refine_atlas3d(m, c, g, &log);
  std::vector<size_t> backs;
  for (size_t k = 0; k < log.iterations.size(); ++k)
    if (log.iterations[k].backtracked) backs.push_back(k);
  ASSERT_EQ(backs.size(), 2u) << log.stop_reason << " after " << log.iterations.size() << " iterations";
  EXPECT_NE(log.stop_reason.find("fidelity budget"), std::string::npos) << log.stop_reason;
  EXPECT_NE(log.stop_reason.find("after 2 backoff(s)"), std::string::npos) << log.stop_reason;
  const double lr0 = log.iterations.front().lr;
  auto weight_of = [](const IterationRecord& r, const std::string& name) {
    for (const auto& t : r.terms)
      if (t.name == name && t.raw != 0) return t.weighted / t.raw;
    return 0.0;
  };
  for (size_t b = 0; b < backs.size(); ++b) {
    const size_t k = backs[b];
    EXPECT_EQ(k % 10, 0u) << "a backoff comes on a budget iteration";
    const IterationRecord& next = log.iterations[k + 1];
    EXPECT_NEAR(next.lr, lr0 * std::pow(0.5, double(b + 1)), 1e-15 * lr0);
    // The weights, read one step later (at the input itself both terms are 0).
    const IterationRecord& later = log.iterations[k + 2];
    EXPECT_NEAR(weight_of(later, "chamfer"), 6e5 * std::pow(4.0, double(b + 1)), 1e-6);
    EXPECT_NEAR(weight_of(later, "laplacian"), 2e5 * std::pow(4.0, double(b + 1)), 1e-6);
    // Back to the iterate measured 10 iterations earlier: the next iteration's terms are its.
    EXPECT_EQ(g.seen[k + 1], g.seen[k - 10]) << "backoff at " << k;
  }
}

TEST(Atlas3d, CoarseInputsAreRefinedAgainAsTheirSubdivision) {
  // The overhanging box of 3 x 3 quads a side (56 vertices): 60 iterations on it as given do not
  // make it stand, so the attempt runs again on its midpoint subdivision (twice split, to 866 >= 300).
  // The log says so; a result from there keeps the input's vertices first and carries UVs for every
  // vertex. An input that stands is handed back as it came, never subdivided.
  const Mesh m = overhanging_box();
  ASSERT_LT(m.V.rows(), 300);
  MethodConfig mc;
  mc.values = nlohmann::json::parse(R"({"iterations": 60, "restarts": [], "check": {"trials": 4}, "flatten": {"steps": 0}})");
  RefineLog log;
  const Mesh out = Atlas3dMethod().refine(m, mc, &log);
  ASSERT_EQ(log.attempts.size(), 2u) << log.attempts.dump();
  EXPECT_EQ(log.attempts[0]["input"], "as given");
  EXPECT_FALSE(log.attempts[0]["check"]["passed"].get<bool>());
  EXPECT_EQ(log.attempts[1]["input"], "subdivided");
  ASSERT_TRUE(log.changes.contains("subdivided")) << log.changes.dump();
  const nlohmann::json& sub = log.changes["subdivided"];
  EXPECT_EQ(sub["vertices_before"], m.V.rows());
  EXPECT_GE(sub["vertices_after"].get<long>(), 300);
  EXPECT_EQ(sub["levels"].get<int>(), subdivision_levels_for(m, 300));
  const Eigen::Index n = out.V.rows();
  if (sub["returned"] == "the subdivision's result") {
    EXPECT_EQ(log.returned_attempt, 1);
    EXPECT_EQ(n, sub["vertices_after"].get<long>());
    EXPECT_EQ(out.F.rows(), m.F.rows() << (2 * sub["levels"].get<int>()));
  } else {
    EXPECT_EQ(sub["returned"], "a result on the input as given");
    EXPECT_EQ(n, m.V.rows());
    EXPECT_EQ(out.F, m.F);
  }
  EXPECT_EQ(out.UV.rows(), n);
  const Mesh cube = [] {
    Mesh b = test::box(0.3, 0.3, 0.3, Eigen::Vector3d(0, 0, 0.15));
    place_upright(b, atlas3d_mass_properties(b.V, b.F, 1000).com);
    return b;
  }();
  RefineLog standing;
  const Mesh same = Atlas3dMethod().refine(cube, mc, &standing);
  EXPECT_EQ(same.V, cube.V);
  EXPECT_EQ(same.F, cube.F);
  EXPECT_FALSE(standing.changes.contains("subdivided"));
}

TEST(Atlas3d, TheCheckMeasuresFidelityAsTheReportDoes) {
  // With chamfer_at_most far below what any move costs, an attempt that stands still fails the
  // check on its Chamfer distance, measured as refine_cost measures it.
  const Mesh m = overhanging_box();
  MethodConfig mc;
  mc.values = nlohmann::json::parse(R"({"subdivide_below": 0, "iterations": 1000, "stop": {"chamfer_budget": 0},
                                        "restarts": [], "check": {"trials": 10, "trd_below": 0.1, "chamfer_at_most": 1e-7},
                                        "flatten": {"steps": 0}})");
  RefineLog log;
  const Mesh out = Atlas3dMethod().refine(m, mc, &log);
  ASSERT_EQ(log.attempts.size(), 1u);
  const nlohmann::json& check = log.attempts[0]["check"];
  const SurfaceDistance d = surface_distance(m, out);
  EXPECT_NEAR(check["chamfer"].get<double>(), d.chamfer / d.diagonal, 1e-12);
  EXPECT_GT(check["chamfer"].get<double>(), 1e-7);
  EXPECT_FALSE(check["passed"].get<bool>());
}

TEST(Atlas3d, AnEggOnItsTipStandsOnAFlattenedBase) {
  // Issue 35 §3's egg: semi-axes 0.25, 0.25, 0.5 m on its tip, turned 5 degrees about x about the
  // tip. Twenty iterations of the loop cannot right it, so the last resort raises the vertices
  // below a plane a few centimetres up onto it: the egg stands on the disc, with every vertex, face
  // and UV where it was except the bottom cap's, at a Chamfer distance far inside the check's 1 %.
  Mesh egg = test::sphere(1.0, 4);
  egg.V.col(0) *= 0.25;
  egg.V.col(1) *= 0.25;
  egg.V.col(2) *= 0.5;
  egg.V.col(2).array() += 0.5;  // the tip on the origin
  egg = test::rotated(egg, Eigen::AngleAxisd(5.0 * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix());
  const PhysicsProfile profile = physics_profile("atlas3d");
  ASSERT_FALSE(placed_verdict(egg, profile, 0.005).stands);
  MethodConfig mc;
  mc.values = nlohmann::json::parse(R"({"iterations": 20, "restarts": [], "subdivide_below": 0})");
  RefineLog log;
  const Mesh out = Atlas3dMethod().refine(egg, mc, &log);
  ASSERT_TRUE(log.changes.contains("flattened_base")) << log.stop_reason << "\n" << log.attempts.dump();
  const double h = log.changes["flattened_base"]["h_fraction_of_height"].get<double>();
  EXPECT_GT(h, 0);
  EXPECT_LE(h, 0.05);
  EXPECT_EQ(log.attempts.back()["input"], "flattened base");
  EXPECT_EQ(log.stop_reason.rfind("stands: the base flattened", 0), 0u) << log.stop_reason;
  EXPECT_EQ(out.V.rows(), egg.V.rows());
  EXPECT_EQ(out.F, egg.F);
  // It stands as the benchmark judges it, on 100 trials of its own, at a small Chamfer distance.
  const PlacedVerdict v = placed_verdict(out, profile, 0.005);
  EXPECT_TRUE(v.stands) << "TRD " << v.trd << ", margin " << v.margin_rad;
  StandCheckSettings hundred;
  hundred.trials = 100;
  hundred.tilt_key = "egg";
  EXPECT_GE(check_standing(out, profile, hundred).success, 0.95);
  const SurfaceDistance d = surface_distance(egg, out);
  EXPECT_LT(d.chamfer / d.diagonal, 0.002);
  // Apart from the placement's translation (that of the top vertex), only the vertices below the
  // plane moved, and only upwards.
  Eigen::Index top = 0;
  egg.V.col(2).maxCoeff(&top);
  const Eigen::RowVector3d shift = out.V.row(top) - egg.V.row(top);
  int moved = 0;
  for (Eigen::Index i = 0; i < out.V.rows(); ++i) {
    const Eigen::RowVector3d d = out.V.row(i) - egg.V.row(i) - shift;
    if (d.norm() < 1e-9) continue;
    ++moved;
    EXPECT_LT(std::abs(d.x()) + std::abs(d.y()), 1e-9) << i;
    EXPECT_GT(d.z(), 0) << i;
  }
  EXPECT_EQ(moved, log.changes["flattened_base"]["vertices_raised"].get<int>());
  // Without the last resort the same config leaves it falling.
  mc.values["flatten"] = {{"steps", 0}};
  RefineLog without;
  EXPECT_FALSE(placed_verdict(Atlas3dMethod().refine(egg, mc, &without), profile, 0.005).stands);
}

}  // namespace
}  // namespace atlas
