// The hook for any external judge (a script calling a vision-language model, a lab's own tool): a
// shell command that reads one bundle's JSON on stdin and writes one verdict per criterion on stdout.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace atlas {

/// Why a judge gave no usable answer: malformed output, a timeout, a non-zero exit.
struct JudgeFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Runs `command` through /bin/sh in its own process group with `input` on its stdin, and returns
/// its verdicts: criterion id -> "left" | "right" | "tie", from stdout lines (or one JSON array) of
/// {"criterion": ID, "winner": W}. Every criterion of `criteria` must get exactly one verdict and
/// no other may appear. Kills the whole group after `timeout_seconds`. Throws JudgeFailure saying
/// what went wrong (with the start of the judge's stderr).
std::map<std::string, std::string> ask_external_judge(const std::string& command, const std::string& input,
                                                      const std::vector<std::string>& criteria, double timeout_seconds);

}  // namespace atlas
