#include "methods/atlas3d/refine_config.h"

#include <algorithm>
#include <functional>
#include <map>
#include <stdexcept>
#include <vector>

#include "engine/sim/physics_profile.h"
#include "methods/config_reader.h"
#include "methods/config_writer.h"

namespace atlas {
namespace {

constexpr double kBig = 1e300;

/// Every key of a refinement config, once: `f` is a ConfigReader (the file into `c`, checked) or a
/// ConfigWriter (`c` back into the file's layout).
template <class Fields>
void refine_fields(Fields& f, RefineConfig& c) {
  f.integer("iterations", c.iterations, 0, 1000000);
  f.integer("chamfer_pairs_every", c.chamfer_pairs_every, 1, 1000000);
  f.integer("subdivide_below", c.subdivide_below, 0, 100000000);
  f.boolean("dt_fallback", c.dt_fallback);
  f.object("weights", [&](auto& r) {
    r.number("normal", c.weights.normal, 0, kBig);
    r.number("stand", c.weights.stand, 0, kBig);
    r.number("stable", c.weights.stable, 0, kBig);
    r.number("b_lap", c.weights.b_lap, 0, kBig);
    r.number("laplacian", c.weights.laplacian, 0, kBig);
    r.number("chamfer", c.weights.chamfer, 0, kBig);
    r.number("guidance", c.weights.guidance, 0, kBig);
    r.number("margin", c.weights.margin, 0, kBig);
  });
  f.object("adam", [&](auto& r) {
    r.number("lr_fraction", c.lr_fraction, 0, 1);
    r.number("beta1", c.beta1, 0, 0.999999);
    r.number("beta2", c.beta2, 0, 0.999999);
    r.number("eps", c.eps, 0, 1);
    r.number("eps_relative", c.eps_relative, 0, 1);
    r.number("smoothing", c.smoothing, 0, 1e6);
    r.number("lr_decay", c.lr_decay, 1e-6, 1e6);
  });
  f.object("stand", [&](auto& r) {
    r.integer("every", c.stand_every, 1, 1000000);
    r.boolean("reuse_gradient", c.stand_reuse_gradient);
    r.number("backtrack", c.stand_backtrack, 0, kBig);
    r.number("backtrack_lr", c.stand_backtrack_lr, 1e-6, 1);
    r.number("T_min", c.T_min, 1e-3, 100);
    r.number("T_max", c.T_max, 1e-3, 100);
    r.number("T_step", c.T_step, 0, 100);
    r.number("T_adapt_below", c.T_adapt_below, 0, kBig);
    r.number("dt", c.dt, 1e-6, 1);
    r.text("profile", c.profile);
    r.check("profile", [&]() -> std::string {
      try {
        physics_profile(c.profile);
        return "";
      } catch (const std::invalid_argument& e) {
        return std::string("is not a profile: ") + e.what();
      }
    });
    r.check("T_max", [&]() -> std::string { return c.T_max < c.T_min ? "must be at least T_min" : ""; });
  });
  f.object("stop", [&](auto& r) {
    r.number("stand_below", c.stop_stand_below, 0, kBig);
    r.integer("checks", c.stop_checks, 1, 1000000);
    r.boolean("skip_if_standing", c.skip_if_standing);
    r.number("chamfer_budget", c.chamfer_budget, 0, kBig);
    r.integer("chamfer_budget_every", c.chamfer_budget_every, 1, 1000000);
    r.integer("chamfer_budget_samples", c.chamfer_budget_samples, 0, 100000000);
    r.integer("budget_backoffs", c.budget_backoffs, 0, 1000);
    r.number("budget_backoff_lr", c.budget_backoff_lr, 1e-6, 1);
    r.number("budget_backoff_fidelity", c.budget_backoff_fidelity, 1, 1e6);
  });
  f.object("stable", [&](auto& r) {
    r.integer("azimuths", c.stable.azimuths, 1, 100000);
    r.integer("tilts", c.stable.tilts, 1, 100000);
    r.number("max_tilt", c.stable.max_tilt, 0, 1.5);
  });
  f.object("margin", [&](auto& r) {
    r.number("target_rad", c.margin.target_rad, 0, 1.5);
    r.number("band", c.margin.band, 0, 1);
    r.boolean("move_corners", c.margin.move_corners);
  });
  f.object("pull_back", [&](auto& r) {
    r.integer("steps", c.pull_back.steps, 0, 30);
    r.number("margin_at_least", c.pull_back.margin_at_least, -1.5, 1.5);
    r.number("success_at_least", c.pull_back.success_at_least, 0, 1);
  });
  f.object("b_lap", [&](auto& r) {
    r.choice("form", c.b_lap.form, {{"abs_z", BLapForm::abs_z}, {"norm", BLapForm::norm}},
             "must be \"abs_z\" (the authors' code) or \"norm\" (the paper)");
    r.number("bottom_fraction", c.b_lap.bottom_fraction, 0, 1);
  });
  f.json_list(
      "restarts", c.restarts,
      [](const nlohmann::json& r) {
        return r.is_object() && !r.contains("restarts") && !r.contains("check") && !r.contains("flatten");
      },
      "must be an array of partial configs", "must be a partial config without \"restarts\", \"check\" or \"flatten\"");
  f.object("flatten", [&](auto& r) {
    r.integer("steps", c.flatten.steps, 0, 10000);
    r.number("max_height_fraction", c.flatten.max_height_fraction, 1e-6, 0.5);
  });
  f.object("check", [&](auto& r) {
    r.number("trd_below", c.check.trd_below, 0, kBig);
    r.number("phi_max", c.check.phi_max, 0, 1.5);
    r.integer("trials", c.check.trials, 1, 1000000);
    r.number("success_at_least", c.check.success_at_least, 0, 1);
    r.number("chamfer_at_most", c.check.chamfer_at_most, 0, kBig);
  });
}

}  // namespace

RefineConfig refine_config_from_json(const nlohmann::json& j, const std::string& source) {
  RefineConfig c;
  ConfigReader top(j, source, "");
  refine_fields(top, c);
  top.finish();
  // Each restart must read as a config over this one: its errors name the file and the restart.
  for (size_t k = 0; k < c.restarts.size(); ++k) restart_config(c, k, source);
  return c;
}

RefineConfig restart_config(const RefineConfig& base, size_t k, const std::string& source) {
  nlohmann::json merged = to_json(base);
  merged.merge_patch(base.restarts.at(k));
  merged["restarts"] = nlohmann::json::array();
  return refine_config_from_json(merged, source + " restarts[" + std::to_string(k) + "]");
}

nlohmann::json to_json(const RefineConfig& c) {
  RefineConfig fields = c;
  ConfigWriter w;
  refine_fields(w, fields);
  return w.json();
}

}  // namespace atlas
