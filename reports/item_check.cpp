#include "reports/item_check.h"

#include <cmath>
#include <memory>
#include <stdexcept>

#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

#include "engine/io/json_text.h"
#include "engine/io/text_excerpt.h"
#include "reports/store_schemas.h"

namespace atlas {
namespace {

/// The item schema, parsed once; record.schema.json is the one document it refers to.
const valijson::Schema& item_schema() {
  static const std::unique_ptr<valijson::Schema> schema = [] {
    static const nlohmann::json item = nlohmann::json::parse(kItemSchemaText);
    static const nlohmann::json record = nlohmann::json::parse(kRecordSchemaText);
    auto s = std::make_unique<valijson::Schema>();
    valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
    const valijson::adapters::NlohmannJsonAdapter adapter(item);
    parser.populateSchema<valijson::adapters::NlohmannJsonAdapter>(
        adapter, *s,
        [](const std::string& uri) -> const nlohmann::json* {
          if (uri.size() >= 18 && uri.compare(uri.size() - 18, 18, "record.schema.json") == 0) return &record;
          throw std::logic_error("item.schema.json refers to '" + uri + "', which the binary does not carry");
        },
        [](const nlohmann::json*) {});
    return s;
  }();
  return *schema;
}

/// The path of the first number in `j` that is not finite ("trd", "perturbation.success_rate[2]").
std::string non_finite_at(const nlohmann::json& j, const std::string& at) {
  if (j.is_number_float() && !std::isfinite(j.get<double>())) return at.empty() ? "(the record)" : at;
  if (j.is_object())
    for (const auto& [k, v] : j.items())
      if (std::string p = non_finite_at(v, at.empty() ? k : at + "." + k); !p.empty()) return p;
  if (j.is_array())
    for (size_t i = 0; i < j.size(); ++i)
      if (std::string p = non_finite_at(j[i], at + "[" + std::to_string(i) + "]"); !p.empty()) return p;
  return "";
}

/// The field a valijson error is about, from its context ("<root>", "[trd]", "[perturbation]", "[1]").
std::string field_of(const std::vector<std::string>& context) {
  std::string out;
  for (const std::string& c : context) {
    if (c == "<root>" || c.size() < 2 || c.front() != '[') continue;
    const std::string inner = c.substr(1, c.size() - 2);
    const bool index = !inner.empty() && inner.find_first_not_of("0123456789") == std::string::npos;
    out += index ? "[" + inner + "]" : (out.empty() ? "" : ".") + inner;
  }
  return out.empty() ? "(the record)" : out;
}

/// The JSON pointer of a valijson error's context ("/perturbation/success_rate/1").
std::string pointer_of(const std::vector<std::string>& context) {
  std::string out;
  for (const std::string& c : context) {
    if (c == "<root>" || c.size() < 2 || c.front() != '[') continue;
    std::string inner = c.substr(1, c.size() - 2);
    std::string escaped;
    for (char ch : inner) escaped += ch == '~' ? "~0" : ch == '/' ? "~1" : std::string(1, ch);
    out += "/" + escaped;
  }
  return out;
}

/// Where the item's configuration hashes differ from those of run.json's parts (as `run` computes
/// them: the suite file's hash, and json_sha256 of the metric parameters, physics and method config).
std::string configuration_problem(const nlohmann::json& item, const nlohmann::json& run) {
  const nlohmann::json& mine = item["config_sha256"];
  const auto part = [&](const char* key) { return run.contains(key) ? run[key] : nlohmann::json(); };
  const nlohmann::json suite = part("suite");
  if (!suite.is_object() || suite.value("sha256", nlohmann::json()) != mine["suite"])
    return "config_sha256.suite: the item was computed for another suite file than run.json names "
           "(another run wrote this store since)";
  if (json_sha256(part("metric_parameters")) != mine["metric_parameters"])
    return "config_sha256.metric_parameters: the item was computed under other metric parameters than run.json's "
           "(another run wrote this store since, or run.json was edited)";
  if (json_sha256(part("physics")) != mine["physics"])
    return "config_sha256.physics: the item was computed under other physics than run.json's (another run wrote "
           "this store since, or run.json was edited)";
  const nlohmann::json methods = part("methods");
  const std::string method = item["method"];
  if (!methods.is_object() || !methods.contains(method) || json_sha256(methods[method]) != mine["method"])
    return "config_sha256.method: the item's " + method + " config is not the one run.json records";
  return "";
}

}  // namespace

std::string item_problem(const nlohmann::json& item, const nlohmann::json& run) {
  if (std::string at = non_finite_at(item, ""); !at.empty()) return at + ": not a finite number";
  valijson::Validator validator;
  valijson::ValidationResults results;
  const valijson::adapters::NlohmannJsonAdapter target(item);
  if (!validator.validate(item_schema(), target, &results)) {
    // The deepest error says the most: "trd: value is less than minimum 0" beats "allOf failed".
    valijson::ValidationResults::Error e, deepest;
    while (results.popError(e))
      if (e.context.size() > deepest.context.size()) deepest = e;
    const std::string field = field_of(deepest.context);
    const nlohmann::json::json_pointer at(pointer_of(deepest.context));
    const std::string value = item.contains(at) ? " (" + quoted_excerpt(json_text(item.at(at), -1), 40) + ")" : "";
    return field + value + ": " + deepest.description;
  }
  return configuration_problem(item, run);
}

}  // namespace atlas
