// Writing result files so that no reader ever sees half of one.
#pragma once

#include <string>

namespace atlas {

/// Writes `contents` to a temporary file beside `path`, then renames it over `path`; creates the
/// parent directories. Throws std::runtime_error naming the file on any failure.
void write_file_atomic(const std::string& path, const std::string& contents);

}  // namespace atlas
