// A file mapping mesh file names to prompts, for `ingest folder --prompts`: a JSON object
// {name: prompt} or a CSV with the columns name and prompt.
#pragma once

#include <map>
#include <string>

namespace atlas {

/// The names and prompts of `path`: a `.json` file holding one object of strings, or a `.csv` file
/// (RFC 4180 quoting) whose header row names the columns `name` and `prompt` (others ignored). A
/// name is a mesh file's name or its stem. Throws std::runtime_error naming the file, and the row
/// or key, for an unreadable file (FileError), a missing column, an empty or repeated name, or a non-string.
std::map<std::string, std::string> load_prompt_map(const std::string& path);

}  // namespace atlas
