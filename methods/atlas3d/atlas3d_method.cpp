#include "methods/atlas3d/atlas3d_method.h"

#include <chrono>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <tuple>

#include "engine/io/number_text.h"
#include "engine/mesh/flatten_below.h"
#include "engine/mesh/mass_properties.h"
#include "engine/mesh/place_upright.h"
#include "engine/mesh/subdivide_midpoint.h"
#include "engine/sim/placed_body.h"
#include "engine/sim/step_loop.h"
#include "methods/atlas3d/pull_back.h"
#include "methods/atlas3d/refine_atlas3d.h"
#include "methods/atlas3d/refine_config.h"
#include "methods/atlas3d/stand_check.h"
#include "metrics/placed_verdict.h"
#include "metrics/static_stability.h"
#include "metrics/surface_distance.h"

namespace atlas {
namespace {

/// The check's Chamfer part: the benchmark's own fidelity measure of `m` against `upright` (20000
/// samples a side; the loop's budget samples fewer, and a result can pass it and still cost more),
/// written into `check`, which fails above `at_most`.
void bound_chamfer(const Mesh& upright, const Mesh& m, double at_most, StandCheck& check) {
  const SurfaceDistance d = surface_distance(upright, m);
  check.chamfer = d.chamfer / d.diagonal;
  check.passed = check.chamfer <= at_most;
}

/// The pull-back's check of a blend `b` of a refinement of `upright`: the check, with a
/// perturbation success of at least room.success_at_least, a static margin of at least
/// room.margin_at_least (evaluate's support band) and the check's Chamfer bound. A blend the
/// simulation cannot step, or one with no mass, fails.
StandCheck check_blend(const Mesh& upright, const Mesh& b, const PhysicsProfile& profile,
                       const StandCheckSettings& check, const PullBackSettings& room) {
  StandCheck out;
  try {
    out = check_standing(b, profile, check);
  } catch (const std::runtime_error&) {  // IntegrationUnstable, MeshError
    return StandCheck{};
  }
  if (!out.passed || out.success < room.success_at_least) {
    out.passed = false;
    return out;
  }
  const Eigen::Vector3d com = mass_properties(b, profile.mass, profile.density).com;
  if (static_stability_in_band(b.V, com, 0.005).margin_rad < room.margin_at_least) {
    out.passed = false;
    return out;
  }
  if (check.chamfer_at_most > 0) bound_chamfer(upright, b, check.chamfer_at_most, out);
  return out;
}

/// L_stand's step after a run at c.dt was flagged integration_unstable: the stable step of `input`
/// placed upright (PlacedBody::fallback_dt, whole in the 0.02 s samples and so in every T), or 0.
double stand_fallback_dt(const Mesh& input, const PhysicsProfile& profile, const RefineConfig& c) {
  Mesh m = input;
  place_upright(m, mass_properties(m, profile.mass, profile.density).com);
  SimSettings at;
  at.dt = c.dt;
  try {
    return PlacedBody(m, mass_properties(m, profile.mass, profile.density), profile, ground_plane()).fallback_dt(at);
  } catch (const std::runtime_error&) {  // no mass, or off the constants' scale: no step helps
    return 0;
  }
}

/// A flattened base that passes: the mesh, the plane's height above the lowest vertex, how many
/// vertices it raised, and the check.
struct FlatBase {
  Mesh mesh;
  double h = 0;
  int raised = 0;
  StandCheck check;
  int tried = 0;  ///< heights tried
};

/// The flattened base (FlattenSettings): the smallest h of the search whose flattening of
/// `upright` stands as placed (metrics/placed_verdict) and passes check_blend with the pull-back's
/// room; check.passed is false when none does. A flattening over the Chamfer bound ends the
/// search (a higher plane only moves more).
FlatBase flatten_base(const Mesh& upright, const PhysicsProfile& profile, const RefineConfig& c) {
  FlatBase out;
  const double zmin = upright.V.col(2).minCoeff(), height = upright.V.col(2).maxCoeff() - zmin;
  for (int k = 1; k <= c.flatten.steps; ++k) {
    const double h = double(k) / c.flatten.steps * c.flatten.max_height_fraction * height;
    int raised = 0;
    Mesh flat = flatten_below(upright, zmin + h, &raised);
    ++out.tried;
    if (!placed_verdict(flat, profile, c.margin.band).stands) continue;
    const StandCheck check = check_blend(upright, flat, profile, c.check, c.pull_back);
    if (check.passed) {
      out = {std::move(flat), h, raised, check, out.tried};
      return out;
    }
    if (c.check.chamfer_at_most > 0 && check.chamfer > c.check.chamfer_at_most) break;
  }
  return out;
}

}  // namespace

nlohmann::json Atlas3dMethod::resolved_config(const MethodConfig& config) const {
  return to_json(refine_config_from_json(config.values, config.source));
}

Mesh Atlas3dMethod::refine_impl(const Mesh& upright, const MethodConfig& config, RefineLog& log) const {
  const auto start = std::chrono::steady_clock::now();  // attempts' iterations carry times since here
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  const RefineConfig base = refine_config_from_json(config.values, config.source);
  PhysicsProfile profile = physics_profile(base.profile);
  profile.stable_step_fallback = base.dt_fallback;
  // L_stand's step: the config's, until an attempt's L_stand is flagged integration_unstable at it.
  double stand_dt = base.dt;
  std::exception_ptr last_failure;  // the last attempt that could not be stepped, thrown when none ran
  // A coarse input is refined as it came and then, when no attempt passes, as its midpoint
  // subdivision: the same surface with room to move locally.
  const int levels = base.subdivide_below > 0 ? subdivision_levels_for(upright, base.subdivide_below) : 0;
  const Mesh subdivided = levels > 0 ? subdivide_midpoint(upright, levels) : Mesh();
  Mesh best;
  StandCheck best_check;
  bool have_best = false, best_subdivided = false;
  const int attempts = static_cast<int>(base.restarts.size()) + 1;
  const int total = levels > 0 ? 2 * attempts : attempts;
  for (int a = 0; a < total; ++a) {
    const bool on_subdivision = a >= attempts;
    const int k = a % attempts;  // the restart this attempt runs
    const Mesh& input = on_subdivision ? subdivided : upright;
    if (on_subdivision && k == 0)
      log.changes["subdivided"] = {
          {"levels", levels},
          {"vertices_before", upright.V.rows()},
          {"vertices_after", subdivided.V.rows()},
          {"faces_after", subdivided.F.rows()},
          {"note",
           "no attempt on the input as given passed, so they ran again on its midpoint subdivision "
           "(subdivide_below " +
               std::to_string(base.subdivide_below) +
               "); a result from there has more vertices and other faces: the input's vertices keep their "
               "indices, new ones are appended, UVs and colours interpolated"}};
    RefineConfig c = k == 0 ? base : restart_config(base, static_cast<size_t>(k - 1), config.source);
    if (c.dt == base.dt) c.dt = stand_dt;
    const double offset = elapsed();
    RefineLog attempt;
    if (log.on_iteration)
      attempt.on_iteration = [&](const IterationRecord& r) {
        IterationRecord shown = r;
        shown.attempt = a;
        shown.seconds += offset;
        log.on_iteration(shown);
      };
    Mesh out;
    try {
      out = refine_atlas3d(input, c, *guidance_, &attempt);
    } catch (const IntegrationUnstable& e) {
      const double stable = stand_dt == base.dt && base.dt_fallback ? stand_fallback_dt(input, profile, c) : 0;
      if (stable > 0) {
        // The stable-step fallback: this attempt, and every later one, at the input's stable step.
        for (const auto& [stage, t] : attempt.timings) log.timings[stage] += t;
        log.changes["stable_step_fallback"] = {{"authors_dt", base.dt},
                                               {"dt", stable},
                                               {"attempt", a},
                                               {"reason", e.what()}};
        stand_dt = stable;
        --a;
        continue;
      }
      // An iterate the simulation cannot step (often many flat contacts on a light body): the
      // attempt fails with that reason and the next one runs; with none left, the row's error.
      if (a == total - 1 && !have_best) throw;
      last_failure = std::current_exception();
      for (const auto& [stage, t] : attempt.timings) log.timings[stage] += t;
      log.attempts.push_back({{"attempt", a},
                              {"input", on_subdivision ? "subdivided" : "as given"},
                              {"stop_reason", std::string("failed: ") + e.what()},
                              {"iterations", attempt.iterations.size()},
                              {"seconds", elapsed() - offset}});
      // The subdivision itself cannot be stepped (a flat bottom's new contacts on a light body):
      // its other attempts would fail the same way.
      if (on_subdivision && k == 0 && attempt.iterations.empty()) {
        log.changes["subdivided"]["dropped"] = std::string("not simulable: ") + e.what();
        break;
      }
      continue;
    }
    // An input that already stands is returned by the loop's own test, without a check.
    const bool skipped = attempt.iterations.empty();
    StandCheck check = skipped ? StandCheck{0, 1, 0, true} : check_standing(out, profile, base.check);
    // The Chamfer part is measured only for a result that stands; the log says null otherwise.
    const bool chamfer_measured = !skipped && check.passed && base.check.chamfer_at_most > 0;
    if (chamfer_measured) bound_chamfer(upright, out, base.check.chamfer_at_most, check);
    // A result that passes is pulled back toward its input as far as it still passes.
    PullBack pb;
    if (!skipped && check.passed && c.pull_back.steps > 0) {
      pb = pull_back(input, &out, check, c.pull_back,
                     [&](const Mesh& b) { return check_blend(upright, b, profile, base.check, c.pull_back); });
      check = pb.check;
    }
    for (IterationRecord r : attempt.iterations) {
      r.attempt = a;
      r.seconds += offset;
      log.iterations.push_back(r);
    }
    for (const auto& [stage, t] : attempt.timings) log.timings[stage] += t;
    nlohmann::json entry = {{"attempt", a},
                            {"input", on_subdivision ? "subdivided" : "as given"},
                            {"stop_reason", attempt.stop_reason},
                            {"iterations", attempt.iterations.size()},
                            {"seconds", attempt.seconds}};
    if (!skipped)
      entry["check"] = {{"trd", check.trd},
                        {"success", check.success},
                        {"chamfer", chamfer_measured ? nlohmann::json(check.chamfer) : nlohmann::json(nullptr)},
                        {"passed", check.passed}};
    if (pb.blends > 0)
      entry["pull_back"] = {
          {"alpha", pb.alpha},
          {"blends", pb.blends},
          {"folded", pb.folded},
          {"margin_at_least", c.pull_back.margin_at_least},
          {"success_at_least", c.pull_back.success_at_least},
          {"note", pb.alpha < 1 ? "the result was moved back toward the attempt's input: input + alpha (result - input)"
                                : "no blend closer to the input passed; the result is returned as it ended"}};
    if (k > 0) entry["config"] = base.restarts[static_cast<size_t>(k - 1)];
    log.attempts.push_back(entry);
    // A result that did not move (returned unchanged) never wins over the input as given.
    const bool unmoved = on_subdivision && out.V == subdivided.V;
    const bool better =
        !have_best || (!unmoved && std::make_tuple(check.passed, check.success, -check.trd) >
                                       std::make_tuple(best_check.passed, best_check.success, -best_check.trd));
    if (better) {
      best = unmoved ? upright : std::move(out);
      best_check = check;
      have_best = true;
      best_subdivided = on_subdivision && !unmoved;
      log.returned_attempt = a;
      log.stop_reason = attempt.stop_reason;
      if (pb.alpha < 1) {
        char why[120];
        std::snprintf(why, sizeof why, "; pulled back to alpha %.4g of the way from its input", pb.alpha);
        log.stop_reason += why;
      }
    }
    if (check.passed) break;
  }
  // No attempt passed: the flattened base, the last resort (a result that passed is never replaced).
  if ((!have_best || !best_check.passed) && base.flatten.steps > 0) {
    const double offset = elapsed();
    const FlatBase flat = flatten_base(upright, profile, base);
    const int a = static_cast<int>(log.attempts.size());
    nlohmann::json entry = {{"attempt", a},
                            {"input", "flattened base"},
                            {"iterations", 0},
                            {"heights_tried", flat.tried},
                            {"seconds", elapsed() - offset}};
    if (flat.check.passed) {
      const double zmin = upright.V.col(2).minCoeff(), height = upright.V.col(2).maxCoeff() - zmin;
      const std::string what = "the base flattened at h = " + fixed_text(flat.h, 4) + " m (" +
                               fixed_text(100 * flat.h / height, 2) + " % of the height; " +
                               std::to_string(flat.raised) + " vertices raised onto the plane)";
      entry["stop_reason"] = "stands: " + what;
      entry["check"] = {{"trd", flat.check.trd},
                        {"success", flat.check.success},
                        {"chamfer", flat.check.chamfer},
                        {"passed", true}};
      log.changes["flattened_base"] = {{"h", flat.h},
                                       {"h_fraction_of_height", flat.h / height},
                                       {"vertices_raised", flat.raised},
                                       {"note", "no attempt passed the check, so the vertices below z_min + h were "
                                                "raised onto that plane (the smallest h of the search that passes)"}};
      best = flat.mesh;
      best_check = flat.check;
      have_best = true;
      best_subdivided = false;
      log.returned_attempt = a;
      log.stop_reason = "stands: " + what;
    } else {
      entry["stop_reason"] = "no flattening up to " + fixed_text(100 * base.flatten.max_height_fraction, 1) +
                             " % of the height passes the check";
    }
    log.attempts.push_back(entry);
  }
  if (!have_best) std::rethrow_exception(last_failure);  // every attempt failed to step (the loop broke early)
  if (log.changes.contains("subdivided"))
    log.changes["subdivided"]["returned"] =
        best_subdivided ? "the subdivision's result" : "a result on the input as given";
  if (log.attempts.size() > 1) {
    char why[160];
    std::snprintf(why, sizeof why, " (attempt %d of %zu; check: TRD %.4f, success %.2f at %g rad)",
                  log.returned_attempt, log.attempts.size(), best_check.trd, best_check.success, base.check.phi_max);
    log.stop_reason += why;
  }
  return best;
}

}  // namespace atlas
