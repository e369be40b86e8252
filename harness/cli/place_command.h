// `atlas-bench place`: write a mesh as the simulator sees it (z up, standing on z = 0).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace atlas {

/// Registers the subcommand on `app`; the returned callback runs it and gives the exit status.
std::function<int()> add_place_command(CLI::App& app);

}  // namespace atlas
