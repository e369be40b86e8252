// `atlas-bench replay`: one perturbation trial, replayed alone, with its trajectory summary.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace atlas {

/// Registers the subcommand on `app`; the returned callback runs it and gives the exit status.
std::function<int()> add_replay_command(CLI::App& app);

}  // namespace atlas
