// `atlas-bench clip-score` (a prompt's CLIP score over image files) and `atlas-bench
// clip-tokenize` (the 77 token ids of a prompt).
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace atlas {

/// Registers clip-score on `app`; the returned callback runs it and gives the exit status.
std::function<int()> add_clip_score_command(CLI::App& app);

/// Registers clip-tokenize on `app`; the returned callback runs it and gives the exit status.
std::function<int()> add_clip_tokenize_command(CLI::App& app);

}  // namespace atlas
