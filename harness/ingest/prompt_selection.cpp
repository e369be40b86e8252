// The prompt set document:
//   {"name", "version": "1",
//    "recipe": {"library" (file name only), "key", "library_size", "count", "seed", "drawn", "excluded", "method"},
//    "prompts": [{"id": "<key>-<library index, at least 3 digits>", "prompt", "library_index"}]}
#include "harness/ingest/prompt_selection.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <set>
#include <stdexcept>

#include "engine/io/json_text.h"
#include "engine/io/read_json.h"
#include "engine/io/write_atomic.h"
#include "engine/random/counter_rng.h"
#include "harness/ingest/prompt_exclusions.h"
#include "harness/ingest/prompt_set.h"

namespace atlas {
namespace {

/// SplitMix64's increment: splitmix64(seed + i * kGamma) is the i-th output of the generator.
constexpr uint64_t kGamma = 0x9e3779b97f4a7c15ULL;

constexpr const char* kMethod = "partial Fisher-Yates over splitmix64(seed, step), library order";

/// "<key>-<index>", the index zero-padded to at least 3 digits.
std::string library_prompt_id(const std::string& key, size_t index) {
  char digits[32];
  std::snprintf(digits, sizeof digits, "%03zu", index);
  return key + "-" + digits;
}

}  // namespace

std::vector<size_t> draw_prompt_indices(size_t library_size, size_t count, uint64_t seed) {
  if (count == 0) throw std::invalid_argument("count must be at least 1");
  if (count > library_size)
    throw std::invalid_argument("count " + std::to_string(count) + " is more than the library's " +
                                std::to_string(library_size) + " prompts");
  std::vector<size_t> order(library_size);
  std::iota(order.begin(), order.end(), size_t{0});
  for (size_t step = 0; step < count; ++step) {
    const uint64_t r = splitmix64(seed + static_cast<uint64_t>(step) * kGamma);
    const size_t j = step + static_cast<size_t>(r % static_cast<uint64_t>(library_size - step));
    std::swap(order[step], order[j]);
  }
  order.resize(count);
  std::sort(order.begin(), order.end());
  return order;
}

std::vector<std::string> load_prompt_library(const std::string& path, const std::string& key) {
  const nlohmann::json doc = read_json_file(path, "prompt library", kLargestPromptFile);
  if (!doc.is_object()) throw std::runtime_error(path + ": expected an object of prompt lists (key -> array)");
  if (!doc.contains(key)) {
    std::string keys;
    for (const auto& [k, v] : doc.items()) keys += (keys.empty() ? "" : ", ") + k;
    throw std::invalid_argument(path + ": no key '" + key + "'; keys present: " + (keys.empty() ? "(none)" : keys));
  }
  const nlohmann::json& list = doc[key];
  if (!list.is_array()) throw std::runtime_error(path + ": \"" + key + "\" is not an array of prompt strings");
  std::vector<std::string> prompts;
  for (size_t i = 0; i < list.size(); ++i) {
    if (!list[i].is_string())
      throw std::runtime_error(path + ": " + key + "[" + std::to_string(i) + "] is not a string");
    prompts.push_back(list[i].get<std::string>());
  }
  return prompts;
}

PromptSelection select_prompts(const PromptSelectionRequest& request) {
  if (request.count < 1) throw std::invalid_argument("count must be at least 1, not " + std::to_string(request.count));
  const std::vector<std::string> library = load_prompt_library(request.library_path, request.key);
  if (static_cast<uint64_t>(request.count) > library.size())
    throw std::invalid_argument(request.library_path + ": count " + std::to_string(request.count) +
                                " is more than the " + std::to_string(library.size()) + " prompts under '" +
                                request.key + "'");
  const std::vector<size_t> drawn =
      draw_prompt_indices(library.size(), static_cast<size_t>(request.count), request.seed);

  std::vector<std::string> exclusions;
  if (!request.exclude_path.empty()) exclusions = load_prompt_exclusions(request.exclude_path);
  std::set<std::string> excluded_texts, drawn_texts, library_texts;
  for (const std::string& e : exclusions) excluded_texts.insert(normalized_prompt(e));
  for (const std::string& p : library) library_texts.insert(normalized_prompt(p));

  PromptSelection out;
  out.drawn = drawn.size();
  nlohmann::ordered_json prompts = nlohmann::ordered_json::array();
  for (const size_t i : drawn) {
    const std::string text = normalized_prompt(library[i]);
    drawn_texts.insert(text);
    if (excluded_texts.count(text) != 0) {
      ++out.excluded;
      continue;
    }
    prompts.push_back({{"id", library_prompt_id(request.key, i)}, {"prompt", library[i]}, {"library_index", i}});
  }

  std::string not_drawn;
  size_t not_drawn_count = 0;
  for (const std::string& e : exclusions) {
    const std::string text = normalized_prompt(e);
    if (drawn_texts.count(text) != 0) continue;
    ++not_drawn_count;
    not_drawn += "\n  \"" + e + "\"" + (library_texts.count(text) != 0 ? "" : " (not in the library at all)");
  }
  if (not_drawn_count > 0)
    out.warnings.push_back(request.exclude_path + ": " + std::to_string(not_drawn_count) +
                           " excluded prompt(s) were not drawn with seed " + std::to_string(request.seed) + ":" +
                           not_drawn);
  if (prompts.empty()) out.warnings.push_back("every drawn prompt is excluded; the set is empty");

  out.set["name"] = request.set_name;
  out.set["version"] = "1";
  out.set["recipe"] = {{"library", std::filesystem::path(request.library_path).filename().string()},
                       {"key", request.key},
                       {"library_size", library.size()},
                       {"count", request.count},
                       {"seed", request.seed},
                       {"drawn", out.drawn},
                       {"excluded", out.excluded},
                       {"method", kMethod}};
  out.set["prompts"] = prompts;
  return out;
}

PromptSelection write_prompt_selection(const PromptSelectionRequest& request, const std::string& out_path) {
  PromptSelection selection = select_prompts(request);
  write_file_atomic(out_path, json_text(selection.set) + "\n");
  return selection;
}

}  // namespace atlas
