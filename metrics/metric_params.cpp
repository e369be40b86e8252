#include "metrics/metric_params.h"

#include <cmath>

#include "engine/io/json_text.h"

namespace atlas {

MetricParams::MetricParams(const nlohmann::json& params, std::string where)
    : params_(params), where_(std::move(where)) {
  if (!params_.is_object()) throw std::invalid_argument(where_ + ": expected a JSON object of parameters");
}

const nlohmann::json* MetricParams::find(const std::string& key) {
  asked_.insert(key);
  const auto it = params_.find(key);
  return it == params_.end() ? nullptr : &*it;
}

void MetricParams::bad(const std::string& key, const std::string& what) const {
  throw std::invalid_argument(where_ + "." + key + ": " + what);
}

double MetricParams::number(const std::string& key, double fallback) {
  const nlohmann::json* v = find(key);
  if (v == nullptr) return fallback;
  if (!v->is_number() || !std::isfinite(v->get<double>()))
    bad(key, "expected a finite number, got " + json_text(*v, -1));
  return v->get<double>();
}

long MetricParams::whole(const std::string& key, long fallback) {
  const nlohmann::json* v = find(key);
  if (v == nullptr) return fallback;
  if (!v->is_number_integer() || v->get<long>() < 0)
    bad(key, "expected a non-negative whole number, got " + json_text(*v, -1));
  return v->get<long>();
}

bool MetricParams::flag(const std::string& key, bool fallback) {
  const nlohmann::json* v = find(key);
  if (v == nullptr) return fallback;
  if (!v->is_boolean()) bad(key, "expected true or false, got " + json_text(*v, -1));
  return v->get<bool>();
}

double MetricParams::step(const std::string& key, double fallback) {
  const nlohmann::json* v = find(key);
  if (v == nullptr) return fallback;
  if (v->is_string() && v->get<std::string>() == "auto") return 0;
  if (!v->is_number() || !(v->get<double>() > 0))
    bad(key, "expected a positive number of seconds or \"auto\", got " + json_text(*v, -1));
  return v->get<double>();
}

std::string MetricParams::text(const std::string& key, const std::string& fallback) {
  const nlohmann::json* v = find(key);
  if (v == nullptr) return fallback;
  if (!v->is_string()) bad(key, "expected a string, got " + json_text(*v, -1));
  return v->get<std::string>();
}

std::vector<double> MetricParams::numbers(const std::string& key, const std::vector<double>& fallback) {
  const nlohmann::json* v = find(key);
  if (v == nullptr) return fallback;
  if (!v->is_array() || v->empty()) bad(key, "expected a non-empty array of numbers, got " + json_text(*v, -1));
  std::vector<double> out;
  for (const auto& x : *v) {
    if (!x.is_number()) bad(key, "expected numbers only, got " + json_text(x, -1));
    out.push_back(x.get<double>());
  }
  return out;
}

void MetricParams::reject_unknown() const {
  for (const auto& [key, value] : params_.items())
    if (!asked_.count(key)) bad(key, "unknown parameter");
}

}  // namespace atlas
