#include "harness/ingest/prompt_set.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "engine/io/read_json.h"

namespace atlas {
namespace {

bool is_ascii_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

}  // namespace

std::string collapsed_whitespace(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  bool pending_space = false;
  for (const char c : text) {
    if (is_ascii_space(c)) {
      pending_space = !out.empty();
      continue;
    }
    if (pending_space) out += ' ';
    pending_space = false;
    out += c;
  }
  return out;
}

std::string normalized_prompt(const std::string& text) {
  std::string out = collapsed_whitespace(text);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

PromptSet load_prompt_set(const std::string& path) {
  const nlohmann::json doc = read_json_file(path, "prompt set", kLargestPromptFile);
  if (!doc.is_object() || !doc.contains("prompts") || !doc["prompts"].is_array())
    throw std::runtime_error(path + ": expected a prompt set, an object with a \"prompts\" array");
  PromptSet set;
  set.path = path;
  set.name = doc.contains("name") && doc["name"].is_string() ? doc["name"].get<std::string>()
                                                             : std::filesystem::path(path).stem().string();
  std::map<std::string, std::string> id_of_text;
  std::map<std::string, size_t> index_of_id;
  for (size_t i = 0; i < doc["prompts"].size(); ++i) {
    const nlohmann::json& e = doc["prompts"][i];
    const std::string where = path + ": prompts[" + std::to_string(i) + "]";
    if (!e.is_object()) throw std::runtime_error(where + " is not an object");
    for (const char* field : {"id", "prompt"})
      if (!e.contains(field) || !e[field].is_string() || e[field].get<std::string>().empty())
        throw std::runtime_error(where + " has no non-empty string field \"" + field + "\"");
    const SetPrompt p{e["id"].get<std::string>(), e["prompt"].get<std::string>()};
    if (const auto [it, fresh] = index_of_id.emplace(p.id, i); !fresh)
      throw std::runtime_error(where + ": id '" + p.id + "' repeats prompts[" + std::to_string(it->second) + "]");
    if (const auto [it, fresh] = id_of_text.emplace(normalized_prompt(p.prompt), p.id); !fresh)
      throw std::runtime_error(where + " (id '" + p.id + "'): the same prompt as id '" + it->second +
                               "' once whitespace and case are ignored");
    set.prompts.push_back(p);
  }
  return set;
}

const SetPrompt* find_set_prompt(const PromptSet& set, const std::string& text) {
  const std::string key = normalized_prompt(text);
  for (const SetPrompt& p : set.prompts)
    if (normalized_prompt(p.prompt) == key) return &p;
  return nullptr;
}

}  // namespace atlas
