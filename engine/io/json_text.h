// The one place a JSON document becomes text. Strings that reach JSON come from files, file names,
// prompts and judges' output, and may hold bytes that are not UTF-8; nlohmann's dump() throws on
// those, which once ended whole runs. Here every invalid byte becomes U+FFFD instead.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace atlas {

/// `doc` as JSON text: `indent` spaces per level (-1: one line), ASCII kept as is, and each byte
/// that is not part of valid UTF-8 replaced by U+FFFD. Never throws for invalid text.
template <class Json>
std::string json_text(const Json& doc, int indent = 2) {
  return doc.dump(indent, ' ', /*ensure_ascii=*/false, Json::error_handler_t::replace);
}

/// `doc` as one line of ASCII JSON (every other character a \u escape), invalid bytes replaced by
/// U+FFFD first: text safe inside an HTML page's script.
template <class Json>
std::string json_ascii_text(const Json& doc) {
  return doc.dump(-1, ' ', /*ensure_ascii=*/true, Json::error_handler_t::replace);
}

/// The SHA-256 of `doc` as one line of json_text: the hash of a configuration, as the results
/// store records it (run writes it into each item, report recomputes it from run.json).
std::string json_sha256(const nlohmann::json& doc);

}  // namespace atlas
