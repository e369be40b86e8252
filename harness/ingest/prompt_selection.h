// `prompts select`: the Atlas3D paper's prompt recipe, a seeded random draw from a prompt library
// (threestudio's load/prompt_library.json) minus a hand-made exclusion list, as a prompt set.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace atlas {

/// What to draw from where.
struct PromptSelectionRequest {
  std::string library_path;  ///< a JSON object whose `key` holds an array of prompt strings
  std::string key;           ///< e.g. "dreamfusion" (415 prompts)
  int64_t count = 0;         ///< how many to draw (the paper: 150)
  uint64_t seed = 0;
  std::string exclude_path;  ///< optional exclusion list (see load_prompt_exclusions)
  std::string set_name;      ///< the prompt set's "name"
};

/// The drawn prompt set and what the draw had to say.
struct PromptSelection {
  nlohmann::ordered_json set;         ///< the prompt set document (format in the .cpp's header comment)
  std::vector<std::string> warnings;  ///< excluded prompts that were not drawn
  size_t drawn = 0;                   ///< = count
  size_t excluded = 0;                ///< drawn prompts removed by the exclusion list
};

/// `count` distinct indices of 0..library_size-1, ascending: the first `count` steps of a
/// Fisher-Yates shuffle of the indices in which step i swaps index i with index
/// i + r_i mod (library_size - i), r_i the i-th output (from 0) of the reference SplitMix64
/// generator seeded with `seed`, i.e. splitmix64(seed + i * 0x9e3779b97f4a7c15). The same on every
/// platform. Throws std::invalid_argument when count is 0 or more than library_size.
std::vector<size_t> draw_prompt_indices(size_t library_size, size_t count, uint64_t seed);

/// The prompt strings under `key` of the JSON library at `path`. Throws std::invalid_argument
/// naming the file and the keys present when `key` is missing, std::runtime_error naming the file
/// (and the entry) when the file cannot be read or the value is not an array of strings.
std::vector<std::string> load_prompt_library(const std::string& path, const std::string& key);

/// Draws `request.count` prompts of the library, removes the excluded ones (by normalised text)
/// and builds the prompt set, prompts in library order. Throws as draw_prompt_indices,
/// load_prompt_library and load_prompt_exclusions do.
PromptSelection select_prompts(const PromptSelectionRequest& request);

/// Runs select_prompts and writes the set to `out_path` (atomically, 2-space JSON with a final
/// newline): the same arguments give the same bytes.
PromptSelection write_prompt_selection(const PromptSelectionRequest& request, const std::string& out_path);

}  // namespace atlas
