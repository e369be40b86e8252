// Checks of command-line values that need more than CLI11's validators, made before any mesh is read,
// so a bad value exits 2 naming its option instead of failing every mesh with exit 1.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>
#include <string>


namespace atlas {

/// parse(), with a std::invalid_argument it throws prefixed by `option` ("--profile: unknown ...").
template <class Parse>
auto parse_option(const char* option, Parse&& parse) -> decltype(parse()) {
  try {
    return parse();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(option) + ": " + e.what());
  }
}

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

/// Throws std::invalid_argument naming `option` unless `up` is an axis parse_orientation reads.
void check_up_option(const std::string& option, const std::string& up);

/// Refuses nan and inf (which CLI11's range checks let through) in every floating-point option of
/// `app` and its subcommands, at parse time (exit 2).
void require_finite_floats(CLI::App& app);

/// Throws std::invalid_argument naming `option` when `path` is given but names no regular file.
void check_input_file_option(const std::string& option, const std::string& path);

}  // namespace atlas
