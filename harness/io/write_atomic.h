// Writing result files so that no reader ever sees half of one.
#pragma once

#include <string>

namespace atlas {

/// A fresh temporary name beside `path`: "<path>.tmp.<host>.<pid>.<counter>", unique across
/// threads, processes and the hosts of a shared file system.
std::string temporary_name_for(const std::string& path);

/// Writes `contents` to a temporary file beside `path`, then renames it over `path`; creates the
/// parent directories. Throws std::runtime_error naming the file on any failure.
void write_file_atomic(const std::string& path, const std::string& contents);

}  // namespace atlas
