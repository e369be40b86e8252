// `atlas-bench judge plan|run|page|import|export`: pairings and bundles, judges, the human page,
// and judgment files in and out (ours and GPTEval3D's).
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace atlas {

/// Adds `judge` and its subcommands to `app`; the returned function runs the one parsed (or returns -1).
std::function<int()> add_judge_command(CLI::App& app);

}  // namespace atlas
