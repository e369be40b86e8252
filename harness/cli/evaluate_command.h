// `atlas-bench evaluate`: static stability, TRD and the DSO angle for meshes or a manifest.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace atlas {

/// Registers the subcommand on `app`; the returned callback runs it and gives the exit status.
std::function<int()> add_evaluate_command(CLI::App& app);

}  // namespace atlas
