// What a refinement method reports while it runs and afterwards: the losses of every iteration,
// the values it used, where its time went.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace atlas {

/// One term of the objective on one iteration: its raw value and weight times value.
struct TermValue {
  std::string name;
  double raw = 0;
  double weighted = 0;
};

/// One iteration of a refinement loop.
struct IterationRecord {
  int iteration = 0;
  double total = 0;              ///< sum of the weighted terms
  std::vector<TermValue> terms;  ///< in the loop's order; L_stand only on the iterations it ran
  bool stand_evaluated = false;  ///< L_stand was simulated (and applied) on this iteration
  double T = 0;                  ///< simulated time of this iteration's L_stand, s (0 when not evaluated)
  bool backtracked = false;      ///< this L_stand overshot: the loop went back to the best iterate at T
  double lr = 0;                 ///< Adam's step size on this iteration, in mesh units
  double seconds = 0;            ///< wall time since the refinement started, s
  int attempt = 0;               ///< 0 for the first run of the loop, k for its k-th restart
};

/// The whole record of one refinement. The method fills it; `on_iteration`, when set, is called
/// after each iteration (the CLI prints progress from it).
struct RefineLog {
  std::string method;
  nlohmann::json config = nlohmann::json::object();  ///< every value the method used
  std::vector<IterationRecord> iterations;
  std::string stop_reason;
  std::map<std::string, double> timings;  ///< seconds per stage (each loss, the optimiser)
  double seconds = 0;                     ///< wall time of the whole refinement
  /// One entry per run of the loop when a method restarts it: {attempt, stop_reason, iterations,
  /// seconds, check: {trd, success, passed}}, and which attempt was returned (`returned_attempt`).
  nlohmann::json attempts = nlohmann::json::array();
  int returned_attempt = 0;
  nlohmann::json changes =
      nlohmann::json::object();  ///< what the method changed, in its own terms (cut-plane: the cut)
  std::function<void(const IterationRecord&)> on_iteration;
};

/// The log as JSON: method, config, stop_reason, seconds, timings and an "iterations" array with
/// {iteration, total, terms: {name: {raw, weighted}}, stand_evaluated, backtracked, lr, T, seconds,
/// attempt} each, the attempts and the returned attempt.
nlohmann::json to_json(const RefineLog& log);

}  // namespace atlas
