#include "methods/atlas3d/atlas3d_method.h"

#include <chrono>
#include <cstdio>
#include <tuple>

#include "mesh/subdivide_midpoint.h"
#include "metrics/surface_distance.h"
#include "sim/step_loop.h"
#include "methods/atlas3d/refine_atlas3d.h"
#include "methods/atlas3d/refine_config.h"
#include "methods/atlas3d/stand_check.h"

namespace atlas {

nlohmann::json Atlas3dMethod::resolved_config(const MethodConfig& config) const {
  return to_json(refine_config_from_json(config.values, config.source));
}

Mesh Atlas3dMethod::refine(const Mesh& upright, const MethodConfig& config, RefineLog* log) const {
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  const RefineConfig base = refine_config_from_json(config.values, config.source);
  if (log != nullptr) {
    log->method = name();
    log->config = resolved_config(config);
  }
  const PhysicsProfile profile = physics_profile(base.profile);
  // A coarse input is refined as its midpoint subdivision: the same surface with room to move locally.
  const int levels = base.subdivide_below > 0 ? subdivision_levels_for(upright, base.subdivide_below) : 0;
  Mesh input = levels > 0 ? subdivide_midpoint(upright, levels) : upright;
  bool dividing = levels > 0;
  if (log != nullptr && levels > 0)
    log->changes["subdivided"] = {
        {"levels", levels},
        {"vertices_before", upright.V.rows()},
        {"vertices_after", input.V.rows()},
        {"faces_after", input.F.rows()},
        {"note", "midpoint subdivision before the loop (subdivide_below " + std::to_string(base.subdivide_below) +
                     "): vertex count and faces changed; the input's vertices keep their indices, new ones are "
                     "appended, UVs and colours interpolated"}};
  Mesh best;
  StandCheck best_check;
  bool have_best = false;
  const int attempts = static_cast<int>(base.restarts.size()) + 1;
  for (int k = 0; k < attempts; ++k) {
    const RefineConfig c = k == 0 ? base : restart_config(base, static_cast<size_t>(k - 1), config.source);
    const double offset = elapsed();
    RefineLog attempt;
    if (log != nullptr && log->on_iteration)
      attempt.on_iteration = [&](const IterationRecord& r) {
        IterationRecord shown = r;
        shown.attempt = static_cast<int>(k);
        shown.seconds += offset;
        log->on_iteration(shown);
      };
    Mesh out;
    try {
      out = refine_atlas3d(input, c, *guidance_, &attempt);
    } catch (const IntegrationUnstable& e) {
      if (k == 0 && dividing && attempt.iterations.empty()) {
        // The subdivision itself cannot be stepped (a flat bottom's new contacts on a light body):
        // the loop runs on the input as it came.
        dividing = false;
        input = upright;
        if (log != nullptr) {
          for (const auto& [stage, t] : attempt.timings) log->timings[stage] += t;
          log->changes["subdivided"]["dropped"] = std::string("the subdivided input is not simulable: ") + e.what();
        }
        k = -1;
        continue;
      }
      // An iterate the simulation cannot step (often many flat contacts on a light body): the
      // attempt fails with that reason and the next one runs; with none left, the row's error.
      if (k == attempts - 1 && !have_best) throw;
      if (log != nullptr) {
        for (const auto& [stage, t] : attempt.timings) log->timings[stage] += t;
        log->attempts.push_back({{"attempt", k}, {"stop_reason", std::string("failed: ") + e.what()},
                                 {"iterations", attempt.iterations.size()}, {"seconds", elapsed() - offset}});
      }
      continue;
    }
    // An input that already stands is returned by the loop's own test, without a check.
    const bool skipped = attempt.iterations.empty();
    StandCheck check = skipped ? StandCheck{0, 1, 0, true} : check_standing(out, profile, base.check);
    if (!skipped && check.passed && base.check.chamfer_at_most > 0) {
      // The benchmark's own fidelity measure (20000 samples a side): the loop's budget samples
      // fewer, and a result can pass it and still cost more than the target.
      const SurfaceDistance d = surface_distance(upright, out);
      check.chamfer = d.chamfer / d.diagonal;
      check.passed = check.chamfer <= base.check.chamfer_at_most;
    }
    if (log != nullptr) {
      for (IterationRecord r : attempt.iterations) {
        r.attempt = static_cast<int>(k);
        r.seconds += offset;
        log->iterations.push_back(r);
      }
      for (const auto& [stage, s] : attempt.timings) log->timings[stage] += s;
      nlohmann::json a = {{"attempt", k}, {"stop_reason", attempt.stop_reason},
                          {"iterations", attempt.iterations.size()}, {"seconds", attempt.seconds}};
      if (!skipped) a["check"] = {{"trd", check.trd}, {"success", check.success}, {"chamfer", check.chamfer}, {"passed", check.passed}};
      if (k > 0) a["config"] = base.restarts[static_cast<size_t>(k - 1)];
      log->attempts.push_back(a);
    }
    const bool better = !have_best || std::make_tuple(check.passed, check.success, -check.trd) >
                                      std::make_tuple(best_check.passed, best_check.success, -best_check.trd);
    if (better) {
      best = std::move(out);
      best_check = check;
      have_best = true;
      if (log != nullptr) {
        log->returned_attempt = static_cast<int>(k);
        log->stop_reason = attempt.stop_reason;
      }
    }
    if (check.passed) break;
  }
  // Nothing moved (the input already stood, or no attempt did better): the input as it was, not
  // its subdivision.
  if (dividing && best.V == input.V) {
    best = upright;
    if (log != nullptr) log->changes["subdivided"]["returned"] = "the input unchanged (no vertex moved)";
  }
  if (log != nullptr) {
    log->seconds = elapsed();
    if (log->attempts.size() > 1) {
      char why[160];
      std::snprintf(why, sizeof why, " (attempt %d of %zu; check: TRD %.4f, success %.2f at %g rad)", log->returned_attempt,
                    log->attempts.size(), best_check.trd, best_check.success, base.check.phi_max);
      log->stop_reason += why;
    }
  }
  return best;
}

}  // namespace atlas
