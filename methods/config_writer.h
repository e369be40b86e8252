// Writing a method's config back as JSON: the other visitor of a method's fields (ConfigReader
// reads them). A method declares each key once, in a function template over both, so that the
// file it reads and the resolved config it logs can never name different keys.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace atlas {

/// Writes every field it visits into a JSON object, in the reader's layout.
class ConfigWriter {
 public:
  /// The object written so far.
  const nlohmann::json& json() const { return j_; }

  /// `key`: the number `value` (the range is the reader's).
  void number(const std::string& key, const double& value, double, double) { j_[key] = value; }
  /// `key`: the integer `value`.
  void integer(const std::string& key, const int& value, int, int) { j_[key] = value; }
  /// `key`: true or false.
  void boolean(const std::string& key, const bool& value) { j_[key] = value; }
  /// `key`: a string.
  void text(const std::string& key, const std::string& value) { j_[key] = value; }
  /// `key`: the sub-object `body` writes.
  void object(const std::string& key, const std::function<void(ConfigWriter&)>& body) {
    ConfigWriter sub;
    sub.j_ = nlohmann::json::object();
    body(sub);
    j_[key] = sub.j_;
  }
  /// `key`: the name of `value` among `names`.
  template <class E>
  void choice(const std::string& key, const E& value, const std::vector<std::pair<std::string, E>>& names,
              const std::string&) {
    for (const auto& [n, e] : names)
      if (e == value) j_[key] = n;
  }
  /// `key`: the array `values`.
  void json_list(const std::string& key, const std::vector<nlohmann::json>& values,
                 const std::function<bool(const nlohmann::json&)>&, const std::string&, const std::string&) {
    j_[key] = values;
  }
  /// A reader's condition: nothing to write.
  void check(const std::string&, const std::function<std::string()>&) const {}

 private:
  nlohmann::json j_ = nlohmann::json::object();
};

}  // namespace atlas
