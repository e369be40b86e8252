#include "python/json_arguments.h"

#include <stdexcept>

#include "engine/io/json_text.h"

namespace atlas::python {

Options::Options(const std::string& text) {
  values_ = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!values_.is_object()) throw std::invalid_argument("options: not a JSON object: " + text.substr(0, 80));
}

const nlohmann::json& Options::raw(const char* key) const {
  static const nlohmann::json null;
  const auto it = values_.find(key);
  return it == values_.end() ? null : *it;
}

nanobind::bytes json_bytes(const nlohmann::json& doc) {
  const std::string text = json_text(doc, -1);
  return nanobind::bytes(text.data(), text.size());
}

}  // namespace atlas::python
