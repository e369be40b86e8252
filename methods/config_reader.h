// Reading a method's JSON config: known keys with ranges, errors that name the file and the key
// path, unknown keys refused. A method declares its keys once, in a function template over the
// fields visitor (this reader, or ConfigWriter, which writes the values back: config_writer.h).
#pragma once

#include <algorithm>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/io/json_text.h"

namespace atlas {

/// Reads one JSON object against a table of known keys, naming the file and the key path on error.
class ConfigReader {
 public:
  /// Reads `j` (it must be an object), the file `source`, at key path `path` ("" at the top).
  ConfigReader(const nlohmann::json& j, std::string source, std::string path)
      : j_(j), source_(std::move(source)), path_(std::move(path)) {
    if (!j_.is_object()) fail(path_.empty() ? "the config must be a JSON object" : "must be a JSON object");
  }

  /// `key`, when present, into `out`: a number in [lo, hi].
  void number(const std::string& key, double& out, double lo, double hi) {
    known_.push_back(key);
    if (!j_.contains(key)) return;
    const auto& v = j_.at(key);
    if (!v.is_number()) fail_key(key, "must be a number");
    const double x = v.get<double>();
    if (!(x >= lo && x <= hi)) fail_key(key, "must be in [" + num(lo) + ", " + num(hi) + "], got " + num(x));
    out = x;
  }
  /// `key`, when present, into `out`: an integer in [lo, hi].
  void integer(const std::string& key, int& out, int lo, int hi) {
    known_.push_back(key);
    if (!j_.contains(key)) return;
    const auto& v = j_.at(key);
    if (!v.is_number_integer()) fail_key(key, "must be an integer");
    const long long x = v.get<long long>();
    if (x < lo || x > hi) fail_key(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    out = static_cast<int>(x);
  }
  /// `key`, when present, into `out`: true or false.
  void boolean(const std::string& key, bool& out) {
    known_.push_back(key);
    if (!j_.contains(key)) return;
    if (!j_.at(key).is_boolean()) fail_key(key, "must be true or false");
    out = j_.at(key).get<bool>();
  }
  /// `key`, when present, into `out`: a string.
  void text(const std::string& key, std::string& out) {
    known_.push_back(key);
    if (!j_.contains(key)) return;
    if (!j_.at(key).is_string()) fail_key(key, "must be a string");
    out = j_.at(key).get<std::string>();
  }
  /// Reads the sub-object `key` (absent: nothing) with `body`.
  void object(const std::string& key, const std::function<void(ConfigReader&)>& body) {
    known_.push_back(key);
    if (!j_.contains(key)) return;
    ConfigReader sub(j_.at(key), source_, dotted(key));
    body(sub);
    sub.finish();
  }
  /// `key`, when present, into `out`: one of `names`' strings, else the error `what`.
  template <class E>
  void choice(const std::string& key, E& out, const std::vector<std::pair<std::string, E>>& names,
              const std::string& what) {
    std::string name;
    for (const auto& [n, e] : names)
      if (e == out) name = n;
    text(key, name);
    for (const auto& [n, e] : names)
      if (n == name) {
        out = e;
        return;
      }
    fail_key(key, what);
  }
  /// `key`, when present, into `out`: an array whose every element `good` accepts; else the errors
  /// `not_array` (at key) and `bad_element` (at key[k]).
  void json_list(const std::string& key, std::vector<nlohmann::json>& out,
                 const std::function<bool(const nlohmann::json&)>& good, const std::string& not_array,
                 const std::string& bad_element) {
    known_.push_back(key);
    if (!j_.contains(key)) return;
    const nlohmann::json& list = j_.at(key);
    if (!list.is_array()) fail_key(key, not_array);
    out.clear();
    for (size_t k = 0; k < list.size(); ++k) {
      if (!good(list[k])) fail_key(key + "[" + std::to_string(k) + "]", bad_element);
      out.push_back(list[k]);
    }
  }
  /// A condition on the values read so far: `problem()` returns what is wrong with `key` ("": none).
  void check(const std::string& key, const std::function<std::string()>& problem) const {
    if (const std::string p = problem(); !p.empty()) fail_key(key, p);
  }
  /// Rejects every key no reader asked for.
  void finish() const {
    for (const auto& [key, value] : j_.items()) {
      (void)value;
      if (std::find(known_.begin(), known_.end(), key) == known_.end()) {
        std::string list;
        for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
        throw std::invalid_argument(source_ + ": unknown key '" + dotted(key) + "' (known here: " + list + ")");
      }
    }
  }
  /// Throws std::invalid_argument naming the file and `key`'s path with `what` is wrong.
  [[noreturn]] void fail_key(const std::string& key, const std::string& what) const {
    throw std::invalid_argument(source_ + ": '" + dotted(key) + "' " + what);
  }

 private:
  const nlohmann::json& j_;
  std::string source_, path_;
  std::vector<std::string> known_;

  std::string dotted(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::invalid_argument(source_ + ": " + (path_.empty() ? "" : "'" + path_ + "' ") + what);
  }
  static std::string num(double x) { return json_text(nlohmann::json(x), -1); }
};

}  // namespace atlas
