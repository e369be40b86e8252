// `atlas-bench prompts select`: draw a prompt set from a prompt library the way Atlas3D did.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace atlas {

/// Registers the subcommand (and its `select` subcommand) on `app`; the returned callback runs it
/// and gives the exit status, or -1 when it was not on the command line.
std::function<int()> add_prompts_command(CLI::App& app);

}  // namespace atlas
