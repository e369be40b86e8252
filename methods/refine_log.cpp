#include "methods/refine_log.h"

namespace atlas {

nlohmann::json to_json(const RefineLog& log) {
  nlohmann::json its = nlohmann::json::array();
  for (const IterationRecord& r : log.iterations) {
    nlohmann::json terms = nlohmann::json::object();
    for (const TermValue& t : r.terms) terms[t.name] = {{"raw", t.raw}, {"weighted", t.weighted}};
    nlohmann::json rec = {{"iteration", r.iteration},
                          {"total", r.total},
                          {"terms", terms},
                          {"stand_evaluated", r.stand_evaluated},
                          {"backtracked", r.backtracked},
                          {"lr", r.lr},
                          {"seconds", r.seconds},
                          {"attempt", r.attempt}};
    rec["T"] = r.stand_evaluated ? nlohmann::json(r.T) : nlohmann::json(nullptr);
    its.push_back(rec);
  }
  return {{"method", log.method},           {"config", log.config},
          {"stop_reason", log.stop_reason}, {"seconds", log.seconds},
          {"timings", log.timings},         {"iteration_count", log.iterations.size()},
          {"attempts", log.attempts},       {"returned_attempt", log.returned_attempt},
          {"changes", log.changes},         {"iterations", its}};
}

}  // namespace atlas
