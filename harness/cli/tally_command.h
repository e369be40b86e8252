// `atlas-bench tally TRIALS.csv`: the paper's appendix tallies of real-world trials (user study,
// robot arm) as Markdown and LaTeX tables.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace atlas {

/// Registers the subcommand on `app`; the returned callback runs it and gives the exit status.
std::function<int()> add_tally_command(CLI::App& app);

}  // namespace atlas
