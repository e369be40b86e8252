// Reading a metric's parameters from JSON: each key known, each value of the right kind.
#pragma once

#include <set>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace atlas {

/// A metric's parameter object, read key by key; keys it never asked for are errors.
class MetricParams {
 public:
  /// `params` must be a JSON object; `where` names it in errors ("suite.json: metric_params.trd").
  MetricParams(const nlohmann::json& params, std::string where);

  /// The number at `key`, or `fallback` when absent.
  double number(const std::string& key, double fallback);
  /// The non-negative whole number at `key`, or `fallback`.
  long whole(const std::string& key, long fallback);
  /// The boolean at `key`, or `fallback`.
  bool flag(const std::string& key, bool fallback);
  /// A time step at `key`: a positive number, or "auto" (returned as 0); `fallback` when absent.
  double step(const std::string& key, double fallback);
  /// The string at `key`, or `fallback`.
  std::string text(const std::string& key, const std::string& fallback);
  /// The array of numbers at `key`, or `fallback`.
  std::vector<double> numbers(const std::string& key, const std::vector<double>& fallback);
  /// Throws std::invalid_argument for any key not asked for.
  void reject_unknown() const;

 private:
  const nlohmann::json* find(const std::string& key);
  [[noreturn]] void bad(const std::string& key, const std::string& what) const;

  nlohmann::json params_;
  std::string where_;
  std::set<std::string> asked_;
};

}  // namespace atlas
