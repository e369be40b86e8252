// Appending whole lines to a log file (judgments, judge errors) so that a crash never leaves a
// partial line that a reader would take for a record.
#pragma once

#include <string>
#include <vector>

namespace atlas {

/// Appends `lines` (each without its newline) to `path` in one write under an exclusive lock,
/// then flushes the file to the disk; creates the file and its folder. When the file does not end
/// in a newline (a writer was cut off mid-line), a newline goes first, so the cut line stays alone
/// and the new ones stay whole. Throws std::runtime_error naming the file on failure.
void append_lines(const std::string& path, const std::vector<std::string>& lines);

/// The complete lines of `path` (those ending in a newline), without their newlines; a last line
/// without one is counted in `*cut` (when given) and left out. A missing file has no lines.
std::vector<std::string> read_complete_lines(const std::string& path, int* cut = nullptr);

}  // namespace atlas
