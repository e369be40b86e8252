#include "harness/run/provenance.h"

#include "harness/run/version.h"
#include "metrics/mujoco_dso.h"

namespace atlas {

nlohmann::json provenance(const std::string& command) {
  return {{"tool", "atlas-bench"},
          {"version", kVersion},
          {"git_commit", kGitCommit},
          {"command", command},
          {"mujoco_version", mujoco_version()}};
}

std::string version_line() { return std::string("atlas-bench ") + kVersion + " (" + kGitCommit + ")"; }

}  // namespace atlas
