#include "harness/run/replay_trial.h"

#include <algorithm>

#include "engine/sim/build_sim_model.h"
#include "harness/run/evaluate_mesh.h"

namespace atlas {

ReplaySettings replay_settings(const ReplayRequest& r) {
  ReplaySettings s;
  s.phi_x = r.phi_x;
  s.phi_y = r.phi_y;
  s.profile = physics_profile(r.profile);
  s.platform = parse_platform(r.platform);
  s.trial.sim.T = r.T;
  check_run_shape(s.trial.sim);
  s.trial.rule = parse_success_rule(r.success_rule);
  s.trial.end_window = std::min(s.trial.end_window, s.trial.sim.T);
  s.trial.early_exit = false;
  s.trial.record_samples = true;
  return s;
}

Replay replay_trial(const Mesh& upright, const ReplaySettings& s) {
  const PlacedBody body(upright, mass_properties(upright, s.profile.mass, s.profile.density), s.profile, s.platform);
  Replay out;
  out.trial = run_trial(body, s.phi_x, s.phi_y, s.trial);
  out.platform = s.platform.name;
  out.rule = success_rule_name(s.trial.rule);
  out.contacts = out.trial.hull_fallback ? "all (hull band exceeded)" : body.first().contacts;
  return out;
}

nlohmann::json to_json(const Replay& r, const ReplaySettings& s) {
  nlohmann::json t = nlohmann::json::array(), top = nlohmann::json::array(), tilt = nlohmann::json::array();
  for (const TrialResult::Sample& k : r.trial.samples) {
    t.push_back(k.t);
    top.push_back(k.height);
    tilt.push_back(k.tilt_deg);
  }
  return {{"phi_x", s.phi_x},
          {"phi_y", s.phi_y},
          {"t", t},
          {"top_m", top},
          {"tilt_deg", tilt},
          {"initial_top_m", r.trial.initial_height},
          {"reference_top_m", r.trial.reference_height},
          {"worst_deviation", r.trial.worst_deviation},
          {"final_tilt_deg", r.trial.final_tilt_deg},
          {"success", r.trial.success},
          {"platform", r.platform},
          {"success_rule", r.rule},
          {"contacts", r.contacts}};
}

}  // namespace atlas
