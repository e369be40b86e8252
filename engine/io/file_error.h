// The error of a file that cannot be used: it always names the file and what is wrong with it.
#pragma once

#include <stdexcept>
#include <string>

namespace atlas {

/// A file that cannot be read or used; what() reads "<file>: <problem>".
class FileError : public std::runtime_error {
 public:
  FileError(const std::string& file, const std::string& problem)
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
