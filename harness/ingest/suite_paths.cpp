#include "harness/ingest/suite_paths.h"

#include <system_error>

namespace atlas {

namespace fs = std::filesystem;

std::string path_relative_to(const fs::path& mesh, const fs::path& base) {
  std::error_code ec;
  const fs::path target = fs::canonical(mesh, ec);
  if (ec) return fs::absolute(mesh).generic_string();
  const fs::path rel = fs::relative(target, fs::weakly_canonical(base, ec), ec);
  return ec || rel.empty() ? target.generic_string() : rel.generic_string();
}

}  // namespace atlas
