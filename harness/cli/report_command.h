// `atlas-bench report RUN`: the paper's tables and figures and an HTML page from a results store.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace atlas {

/// Registers the subcommand on `app`; the returned callback runs it and gives the exit status.
std::function<int()> add_report_command(CLI::App& app);

}  // namespace atlas
