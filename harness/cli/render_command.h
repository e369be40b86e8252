// `atlas-bench render`: a mesh's test views (rgb, normal, depth, mask), contact sheets and
// cameras.json, or the filmstrip of its TRD run.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace atlas {

/// Registers the subcommand on `app`; the returned callback runs it and gives the exit status.
std::function<int()> add_render_command(CLI::App& app);

}  // namespace atlas
