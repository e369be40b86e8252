// Structured values across the Python boundary as JSON text: a call's keyword arguments in
// (json.dumps of them), records and logs out (json.loads of them), written by the harness's own
// writer so that they are the result files' values exactly.
#pragma once

#include <nanobind/nanobind.h>
#include <string>

#include <nlohmann/json.hpp>

namespace atlas::python {

/// The keyword arguments of a call, as the package's Python side passes them.
class Options {
 public:
  /// Parses `text`, a JSON object. Throws std::invalid_argument when it is not one.
  explicit Options(const std::string& text);

  /// The value of `key` as a T, or `fallback` when absent or null. Throws std::invalid_argument
  /// naming the key for a value of another type.
  template <class T>
  T get(const char* key, T fallback) const {
    const auto it = values_.find(key);
    if (it == values_.end() || it->is_null()) return fallback;
    try {
      return it->get<T>();
    } catch (const nlohmann::json::exception&) {
      throw std::invalid_argument(std::string(key) + ": unexpected value " + it->dump());
    }
  }

  /// The raw JSON of `key` (null when absent).
  const nlohmann::json& raw(const char* key) const;

  /// The whole object.
  const nlohmann::json& raw_object() const { return values_; }

 private:
  nlohmann::json values_;
};

/// `doc` as UTF-8 JSON bytes (json_text: invalid bytes as U+FFFD), for json.loads.
nanobind::bytes json_bytes(const nlohmann::json& doc);

}  // namespace atlas::python
