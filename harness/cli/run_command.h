// `atlas-bench run`: a suite's prompts x sources x methods through the metrics into a results store.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace atlas {

/// Registers the subcommand on `app`; the returned callback runs it and gives the exit status.
std::function<int()> add_run_command(CLI::App& app);

}  // namespace atlas
