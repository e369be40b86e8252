// `atlas-bench ingest threestudio`: turn a generator's outputs folder into a benchmark suite.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace atlas {

/// Registers the subcommand (and its `threestudio` subcommand) on `app`; the returned callback
/// runs it and gives the exit status, or -1 when it was not on the command line.
std::function<int()> add_ingest_command(CLI::App& app);

}  // namespace atlas
