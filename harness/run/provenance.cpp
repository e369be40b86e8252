#include "run/provenance.h"

#include "run/version.h"

namespace atlas {

nlohmann::json provenance(const std::string& command) {
  return {{"tool", "atlas-bench"}, {"version", kVersion}, {"git_commit", kGitCommit}, {"command", command}};
}

std::string version_line() { return std::string("atlas-bench ") + kVersion + " (" + kGitCommit + ")"; }

}  // namespace atlas
