// The checks of command-line values, as CLI11 validators: made when the line is parsed, before any
// mesh is read, so a bad value exits 2 naming its option instead of failing every mesh with exit 1.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

namespace atlas {

/// A CLI11 check that a value is one `parse` reads: it refuses with the std::invalid_argument
/// message `parse` throws. `kind` names the value in the help ("PROFILE").
CLI::Validator parsed_by(const std::string& kind, const std::function<void(const std::string&)>& parse);

/// The checks of the values the commands share, as CLI11 validators.
CLI::Validator profile_name();       ///< a physics profile (physics_profile)
CLI::Validator contact_set_name();   ///< all, hull or auto
CLI::Validator platform_spec();      ///< plane, incline:DEG or sphere:RADIUS
CLI::Validator up_axis_spec();       ///< an up axis parse_orientation reads (+y, -z@x:8)
CLI::Validator success_rule_name();  ///< a perturbation success rule
CLI::Validator dso_engine_name();    ///< mujoco or native
CLI::Validator step_spec();          ///< a positive number of seconds, or auto

/// Refuses nan and inf (which CLI11's range checks let through) in every floating-point option of
/// `app` and its subcommands, at parse time (exit 2).
void require_finite_floats(CLI::App& app);

}  // namespace atlas
