// Prompt sets (prompts/*.json, or the output of `atlas-bench prompts select`): named lists of
// prompts with stable ids, and the rule by which a prompt written elsewhere is matched to one.
#pragma once

#include <string>
#include <vector>

namespace atlas {

/// One prompt of a set: its stable id and its text as the set writes it.
struct SetPrompt {
  std::string id;
  std::string prompt;
};

/// A prompt set as loaded from its file.
struct PromptSet {
  std::string name;                ///< the file's "name", else the file's stem
  std::string path;                ///< the file it came from, for messages
  std::vector<SetPrompt> prompts;  ///< in file order
};

/// `text` with ASCII whitespace trimmed and each run of it collapsed to one space.
std::string collapsed_whitespace(const std::string& text);

/// The text prompts are compared by: ASCII whitespace trimmed and each run of it collapsed to one
/// space, ASCII letters lowercased (other bytes, UTF-8 included, compare as they are).
std::string normalized_prompt(const std::string& text);

/// Reads a prompt set file: an object with a "prompts" array of objects, each with string "id" and
/// "prompt" (other fields ignored). Throws std::runtime_error naming the file and the offending
/// entry for an unreadable file, a missing or non-string field, a repeated id, or two prompts with
/// the same normalised text (which would make matching ambiguous).
PromptSet load_prompt_set(const std::string& path);

/// The prompt of `set` whose normalised text equals that of `text`, or nullptr.
const SetPrompt* find_set_prompt(const PromptSet& set, const std::string& text);

}  // namespace atlas
