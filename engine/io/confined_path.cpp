#include "engine/io/confined_path.h"

#include <filesystem>
#include <system_error>

#include "engine/io/file_error.h"
#include "engine/io/regular_file.h"
#include "engine/io/text_excerpt.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

/// `path` with every symbolic link of its existing part resolved, and the rest appended as written.
fs::path resolved(const fs::path& path) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec);
  if (ec) return path.lexically_normal();
  return fs::weakly_canonical(absolute, ec).lexically_normal();
}

}  // namespace

bool lies_within(const std::string& path, const std::string& folder) {
  const fs::path p = resolved(path), f = resolved(folder);
  auto pi = p.begin();
  for (auto fi = f.begin(); fi != f.end(); ++fi, ++pi) {
    if (fi->empty()) continue;  // the trailing "" of a folder written with its slash
    if (pi == p.end() || *pi != *fi) return false;
  }
  return true;
}

std::string folder_of(const std::string& file) {
  const fs::path parent = fs::path(file).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

std::string resolve_reference(const std::string& owner, const std::string& reference, const std::string& role,
                              IfMissing missing) {
  const std::string named = role + " " + quoted_excerpt(reference, 80);
  if (reference.empty()) throw FileError(owner, named + " is empty");
  if (reference.find('\0') != std::string::npos) throw FileError(owner, named + " holds a NUL byte");
  const fs::path ref(reference);
  const std::string folder = folder_of(owner);
  const fs::path target = ref.is_absolute() ? ref : fs::path(folder) / ref;
  if (!lies_within(target.string(), folder))
    throw FileError(owner, named + " points outside the mesh's folder (" + folder +
                               "); a mesh may refer only to files in its own folder or below it");
  std::error_code ec;
  if (missing == IfMissing::kAllow && fs::symlink_status(target, ec).type() == fs::file_type::not_found) return "";
  try {
    (void)open_regular_file(target.string());
  } catch (const FileError& e) {
    throw FileError(owner, named + ": " + e.problem());
  }
  return target.lexically_normal().string();
}

}  // namespace atlas
