// Writing result files so that no reader ever sees half of one, and a power cut leaves either the
// old file or the new one.
#pragma once

#include <string>

namespace atlas {

/// A fresh temporary name beside `path`: "<path>.tmp.<host>.<pid>.<counter>", unique across
/// threads, processes and the hosts of a shared file system.
std::string temporary_name_for(const std::string& path);

/// Writes `contents` to a temporary file beside `path`, flushes it to the disk, renames it over
/// `path` and flushes the directory; creates the parent directories. First removes the
/// temporaries of `path` that processes of this host left when they were killed before their
/// rename. Throws std::runtime_error naming the file on any failure, leaving no temporary behind.
void write_file_atomic(const std::string& path, const std::string& contents);

/// Creates the folders above `path` (none when it has no parent). Throws std::runtime_error naming
/// `path` when one cannot be made.
void make_parent_folders(const std::string& path);

/// The rename write_file_atomic calls (std::rename's signature).
using RenameFunction = int (*)(const char* from, const char* to);

/// A seam for tests: makes write_file_atomic rename with `f` (null: std::rename again); returns
/// the previous function.
RenameFunction set_rename_function(RenameFunction f);

}  // namespace atlas
