// `atlas-bench refine`: make a mesh stand with a refinement method; write the refined mesh and a
// JSON log of the losses per iteration.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace atlas {

/// Registers the subcommand on `app`; the returned callback runs it and gives the exit status.
std::function<int()> add_refine_command(CLI::App& app);

}  // namespace atlas
