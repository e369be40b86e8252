// The error every mesh stage throws: it always names the file and what is wrong with it.
#pragma once

#include <stdexcept>
#include <string>

namespace atlas {

/// A mesh that cannot be used; what() reads "<file>: <problem>".
class MeshError : public std::runtime_error {
 public:
  MeshError(const std::string& file, const std::string& problem)
      : std::runtime_error(file + ": " + problem), file_(file), problem_(problem) {}
  /// The offending file.
  const std::string& file() const { return file_; }
  /// What is wrong with it, without the file name.
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  std::string problem_;
};

}  // namespace atlas
