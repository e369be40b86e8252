// `atlas-bench elo`: Bradley-Terry ratings of a run's judgments (or any judgments file), per criterion.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace atlas {

/// Adds `elo` to `app`; the returned function runs it when parsed (or returns -1).
std::function<int()> add_elo_command(CLI::App& app);

}  // namespace atlas
