#include "harness/ingest/prompt_exclusions.h"

#include <filesystem>
#include <istream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "engine/io/file_error.h"
#include "engine/io/read_json.h"
#include "engine/io/regular_file.h"

namespace atlas {
namespace {

/// Whether `path` ends in ".json", in any case.
bool is_json_file(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
  return ext == ".json";
}

/// The prompts of a JSON exclusion list.
std::vector<std::string> json_exclusions(const std::string& path, std::istream& in) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for a number past double (1e400)
    throw std::runtime_error(path + ": not valid JSON: " + e.what());
  }
  std::string where = path;
  if (doc.is_object() && doc.contains("prompts")) {
    doc = doc["prompts"];
    where += ": prompts";
  }
  if (!doc.is_array())
    throw std::runtime_error(path + ": expected an array of prompt strings or an object with a \"prompts\" array");
  std::vector<std::string> prompts;
  for (size_t i = 0; i < doc.size(); ++i) {
    const nlohmann::json& e = doc[i];
    if (e.is_string())
      prompts.push_back(e.get<std::string>());
    else if (e.is_object() && e.contains("prompt") && e["prompt"].is_string())
      prompts.push_back(e["prompt"].get<std::string>());
    else
      throw std::runtime_error(where + "[" + std::to_string(i) +
                               "] is neither a prompt string nor an object with a string \"prompt\"");
  }
  return prompts;
}

/// The prompts of a text exclusion list, one a line.
std::vector<std::string> text_exclusions(std::istream& in) {
  std::vector<std::string> prompts;
  std::string line;
  for (bool first = true; std::getline(in, line); first = false) {
    if (first && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a UTF-8 byte order mark
    const size_t begin = line.find_first_not_of(" \t\r\f\v");
    if (begin == std::string::npos || line[begin] == '#') continue;
    prompts.push_back(line.substr(begin, line.find_last_not_of(" \t\r\f\v") - begin + 1));
  }
  return prompts;
}

}  // namespace

std::vector<std::string> load_prompt_exclusions(const std::string& path) {
  std::istringstream in;
  try {
    in.str(read_regular_file(path, kLargestPromptFile, "exclusion list"));
  } catch (const FileError& e) {
    throw std::runtime_error(path + ": cannot read the exclusion list: " + e.problem());
  }
  return is_json_file(path) ? json_exclusions(path, in) : text_exclusions(in);
}

}  // namespace atlas
