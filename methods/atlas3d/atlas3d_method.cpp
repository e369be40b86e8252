#include "methods/atlas3d/atlas3d_method.h"

#include <chrono>
#include <cstdio>
#include <tuple>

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
  Mesh best;
  StandCheck best_check;
  for (size_t k = 0; k <= base.restarts.size(); ++k) {
    const RefineConfig c = k == 0 ? base : restart_config(base, k - 1, config.source);
    const double offset = elapsed();
    RefineLog attempt;
    if (log != nullptr && log->on_iteration)
      attempt.on_iteration = [&](const IterationRecord& r) {
        IterationRecord shown = r;
        shown.attempt = static_cast<int>(k);
        shown.seconds += offset;
        log->on_iteration(shown);
      };
    Mesh out = refine_atlas3d(upright, c, *guidance_, &attempt);
    // An input that already stands is returned by the loop's own test, without a check.
    const bool skipped = attempt.iterations.empty();
    const StandCheck check = skipped ? StandCheck{0, 1, true} : check_standing(out, profile, base.check);
    if (log != nullptr) {
      for (IterationRecord r : attempt.iterations) {
        r.attempt = static_cast<int>(k);
        r.seconds += offset;
        log->iterations.push_back(r);
      }
      for (const auto& [stage, s] : attempt.timings) log->timings[stage] += s;
      nlohmann::json a = {{"attempt", k}, {"stop_reason", attempt.stop_reason},
                          {"iterations", attempt.iterations.size()}, {"seconds", attempt.seconds}};
      if (!skipped) a["check"] = {{"trd", check.trd}, {"success", check.success}, {"passed", check.passed}};
      if (k > 0) a["config"] = base.restarts[k - 1];
      log->attempts.push_back(a);
    }
    const bool better = k == 0 || std::make_tuple(check.passed, check.success, -check.trd) >
                                      std::make_tuple(best_check.passed, best_check.success, -best_check.trd);
    if (better) {
      best = std::move(out);
      best_check = check;
      if (log != nullptr) {
        log->returned_attempt = static_cast<int>(k);
        log->stop_reason = attempt.stop_reason;
      }
    }
    if (check.passed) break;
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
