#include "metrics/standard_metrics.h"

#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "engine/sim/placed_body.h"
#include "engine/sim/tilt.h"
#include "metrics/mujoco_dso.h"
#include "metrics/static_stability.h"
#include "metrics/trd.h"

namespace atlas {
namespace {

nlohmann::json vec_json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

std::string trd_rule(const SimSettings& s) {
  char text[120];
  std::snprintf(text, sizeof text, "right-endpoint rule, samples t_k = %g k s, k = 1..%ld", s.sample_dt,
                std::lround(s.T / s.sample_dt));
  return text;
}

/// A step as parameters record it: 0 is "auto" (PlacedBody::stable_dt).
nlohmann::json step_json(double dt) { return dt == 0 ? nlohmann::json("auto") : nlohmann::json(dt); }

}  // namespace

nlohmann::json StaticMetric::parameters() const { return {{"support_tolerance_fraction_of_height", tolerance_}}; }

std::vector<std::string> StaticMetric::keys() const {
  return {"standable_static", "stability_margin_rad", "com_height", "support_polygon"};
}

nlohmann::json StaticMetric::evaluate(const MetricInput& in) const {
  const Eigen::MatrixX3d& V = in.upright.V;
  const StaticStability st = static_stability_in_band(V, in.mass.com, tolerance_);
  nlohmann::json poly = nlohmann::json::array();
  for (const Eigen::Vector2d& p : st.support_polygon) poly.push_back({p.x(), p.y()});
  return {{"standable_static", st.standable},
          {"stability_margin_rad", st.margin_rad},
          {"com_height", st.com_height},
          {"support_polygon", poly}};
}

nlohmann::json TrdMetric::parameters() const {
  return {{"dt", step_json(sim_.dt)}, {"T", sim_.T}, {"trd_rule", trd_rule(sim_)}, {"trd_sample_dt", sim_.sample_dt}};
}

std::vector<std::string> TrdMetric::keys() const {
  return {"platform",  "dt",  "contacts", "contacts_note",  "contact_candidates", "hull_fallback", "max_penetration",
          "start_com", "trd", "final_up", "final_tilt_deg", "final_com",          "settled_sink",  "settled_contacts",
          "warnings"};
}

nlohmann::json TrdMetric::evaluate(const MetricInput& in) const {
  // Static stability is the flat-ground view; the simulated metrics run on the chosen platform,
  // from the pose of a trial at φ = (0, 0) (the same body, the same start, the same steps).
  const PlacedBody body(in.upright, in.mass, in.profile, in.platform, in.contacts);
  const SimSettings sim = body.resolved(sim_);
  const BodyRun run = body.record(0, 0, sim);
  const Trajectory& tr = run.trajectory;
  nlohmann::json r = {{"platform", in.platform.name},
                      {"start_com", vec_json(tr.states.front().x_com)},  // where the platform run starts
                      {"contacts", run.model.contacts},
                      {"contact_candidates", run.model.contact_points.cols()},
                      {"hull_fallback", run.hull_fallback},
                      {"max_penetration", tr.max_depth},
                      {"trd", trd(tr)},
                      {"final_up", vec_json(tr.states.back().q * Eigen::Vector3d::UnitZ())},
                      {"final_tilt_deg", tilt_deg(tr.states.front().q, tr.states.back().q)},
                      {"final_com", vec_json(tr.states.back().x_com)},
                      {"dt", run.dt},
                      {kAuthorsDtUnstable, run.stable_step_fallback},
                      {"settled_sink", body.settled_sink()},
                      {"settled_contacts", body.settled_contacts()},
                      {"contacts_note", nullptr},
                      {"warnings", nlohmann::json::array()}};
  const double height = in.upright.V.col(2).maxCoeff() - in.upright.V.col(2).minCoeff();
  if (body.settled_sink() > kSinkWarningFraction * height) {
    // The constants were set for objects about 1 m tall: away from that, scaling is the remedy;
    // at that size the body simply rests on few vertices.
    const bool off_scale = height > 1.5 || height < 0.5;
    char text[480];
    std::snprintf(
        text, sizeof text,
        "contact sink: the contact springs carry this %.4g kg body %.3g m deep on %d vertices, %.2g %% of its "
        "%.3g m height (the authors' ke is absolute, set for about 1 m objects); success is judged against "
        "the settled top%s",
        in.mass.mass, body.settled_sink(), body.settled_contacts(), 100 * body.settled_sink() / height, height,
        off_scale ? ", but the body is off the constants' scale: --extent 1 scales it to their size"
                  : "; it rests on few vertices, so a tilt that moves its weight onto fewer sinks it deeper");
    r["warnings"].push_back(text);
  }
  if (!in.platform.hull_contacts_suffice())
    r["contacts_note"] =
        "contacts from every vertex: on a sphere concave parts can touch, so the hull shortcut is not used";
  return r;
}

nlohmann::json DsoMetric::parameters() const {
  nlohmann::json p = {{"T", settings_.T},
                      {"dt", settings_.dt},
                      {"threshold_deg", settings_.threshold_deg},
                      {"engine", settings_.engine == DsoEngine::kMujoco ? "mujoco" : "native"}};
  if (settings_.engine == DsoEngine::kMujoco) p["mujoco_version"] = mujoco_version();
  return p;
}

std::vector<std::string> DsoMetric::keys() const {
  return {"dso_engine",           "dso_error",           "dso_angle_deg",    "dso_tilt_deg",  "dso_unstable",
          "dso_native_angle_deg", "dso_native_unstable", "dso_native_error", "dso_native_dt", "dso_engines_agree"};
}

nlohmann::json DsoMetric::evaluate(const MetricInput& in) const {
  // The 10 s protocol can blow up where the 2 s run did not (explicit penalty contact on a light
  // body); that is recorded as the protocol's own failure, not the mesh's.
  const bool mujoco = settings_.engine == DsoEngine::kMujoco;
  nlohmann::json r = {{"dso_error", nullptr},
                      {"dso_angle_deg", nullptr},
                      {"dso_tilt_deg", nullptr},
                      {"dso_unstable", nullptr},
                      {"dso_engine", mujoco ? "mujoco" : "native"},
                      {"dso_native_angle_deg", nullptr},
                      {"dso_native_unstable", nullptr},
                      {"dso_native_error", nullptr},
                      {"dso_native_dt", nullptr},
                      {"dso_engines_agree", nullptr}};
  std::optional<DsoResult> native;
  try {
    native = dso_protocol(in.upright, in.profile, settings_);
    r["dso_native_angle_deg"] = native->angle_deg;
    r["dso_native_unstable"] = native->unstable;
    r["dso_native_dt"] = native->dt;
    r[kAuthorsDtUnstable] = native->stable_step_fallback;
  } catch (const std::runtime_error& e) {
    r["dso_native_error"] = std::string("native DSO protocol run: ") + e.what();
  }
  try {
    const DsoResult d = mujoco ? dso_protocol_mujoco(in.upright, settings_) : native.value();
    r["dso_angle_deg"] = d.angle_deg;
    r["dso_tilt_deg"] = d.tilt_deg;
    r["dso_unstable"] = d.unstable;
    if (mujoco && native) r["dso_engines_agree"] = native->unstable == d.unstable;
  } catch (const std::runtime_error& e) {
    r["dso_error"] = std::string("DSO protocol run: ") + e.what();
  } catch (const std::bad_optional_access&) {
    r["dso_error"] = r["dso_native_error"];
  }
  return r;
}

nlohmann::json PerturbationMetric::parameters() const {
  const PerturbationSettings& p = settings_;
  return {{"phi_max", p.phi_max},
          {"trials", p.trials},
          {"seed", p.seed},
          {"T", p.sim.T},
          {"dt", step_json(p.sim.dt)},
          {"height_tolerance", p.height_tolerance},
          {"rotation", "R_y(phi_y) R_x(phi_x), phi uniform in (-phi_max, phi_max)"},
          {"success_rule", success_rule_name(p.rule)},
          {"end_window", p.end_window},
          {"reference_height",
           "top height of the settled body: the tilted start's (tilted-*) or the upright one's "
           "(upright-end), less the static contact sink"},
          {"early_exit", p.early_exit}};
}

std::vector<std::string> PerturbationMetric::keys() const { return {"perturbation"}; }

nlohmann::json PerturbationMetric::evaluate(const MetricInput& in) const {
  const PlacedBody body(in.upright, in.mass, in.profile, in.platform, in.contacts);
  PerturbationSettings st = settings_;
  st.sim = body.resolved(st.sim);
  const PerturbationResult pr = perturbation_sweep(body, in.id, st);
  return {{"perturbation",
           {{"phi_max", pr.phi_max},
            {"success_rate", pr.success_rate},
            {"trials", pr.trials},
            {"seed", pr.seed},
            {"success_rule", success_rule_name(st.rule)},
            {"dt", pr.dt},
            {kAuthorsDtUnstable, pr.stable_step_fallback},
            {"fell_then_unstable", pr.fell_then_unstable},
            {"unstable_trials", pr.unstable_trials}}},
          {kAuthorsDtUnstable, pr.stable_step_fallback}};
}

}  // namespace atlas
