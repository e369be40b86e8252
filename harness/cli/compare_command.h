// `atlas-bench compare BASE NEW`: the regression gate of nightly runs.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace atlas {

/// Registers the subcommand on `app`; the returned callback runs it and gives the exit status.
std::function<int()> add_compare_command(CLI::App& app);

}  // namespace atlas
