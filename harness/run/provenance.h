// The header every result file of the harness starts with: which tool, version and commit wrote it.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace atlas {

/// {"tool": "atlas-bench", "version", "git_commit", "command"}: the provenance of a result file
/// written by `command` (evaluate, refine, run, ...).
nlohmann::json provenance(const std::string& command);

/// "atlas-bench <version> (<commit>)", as --version prints it.
std::string version_line();

}  // namespace atlas
