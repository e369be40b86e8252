// `atlas-bench place`: write a mesh as the simulator sees it (z up, standing on z = 0).
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace atlas {

/// Registers the subcommand on `app`; the returned callback runs it and gives the exit status.
std::function<int()> add_place_command(CLI::App& app);

}  // namespace atlas
