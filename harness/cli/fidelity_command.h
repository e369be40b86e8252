// `atlas-bench fidelity`: what changing one mesh into another cost the shape, as a refined row's
// refine_cost measures it (Chamfer, Hausdorff, volume change, DSO's F-score and Chamfer).
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace atlas {

/// Registers the subcommand on `app`; the returned callback runs it and gives the exit status.
std::function<int()> add_fidelity_command(CLI::App& app);

}  // namespace atlas
