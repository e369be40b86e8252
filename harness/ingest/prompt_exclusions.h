// A user's list of prompts to leave out of a drawn prompt set (the Atlas3D authors removed 43 of
// their 150 by hand).
#pragma once

#include <string>
#include <vector>

namespace atlas {

/// Reads the prompts listed in `path`. A ".json" file (any case) holds an array of prompt strings or
/// a prompt set object whose "prompts" are objects with a string "prompt" (or plain strings); any
/// other file is text, one prompt per line, with blank lines and lines starting with '#' ignored.
/// Throws std::runtime_error naming the file (and the entry) when it cannot be read or used.
std::vector<std::string> load_prompt_exclusions(const std::string& path);

}  // namespace atlas
