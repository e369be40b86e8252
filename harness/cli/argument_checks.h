// Checks of command-line values that need more than CLI11's validators, made before any mesh is read,
// so a bad value exits 2 naming its option instead of failing every mesh with exit 1.
#pragma once

#include <CLI/CLI.hpp>
#include <stdexcept>
#include <string>

#include "engine/sim/simulate.h"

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

/// Throws std::invalid_argument naming `option` unless `up` is an axis parse_orientation reads.
void check_up_option(const std::string& option, const std::string& up);

/// Refuses nan and inf (which CLI11's range checks let through) in every floating-point option of
/// `app` and its subcommands, at parse time (exit 2).
void require_finite_floats(CLI::App& app);

/// Throws std::invalid_argument naming `option` when `path` is given but names no regular file.
void check_input_file_option(const std::string& option, const std::string& path);

/// Throws std::invalid_argument naming --dt or --T unless the run has a whole number of steps per
/// sample and of samples (dt 0, "auto", checks T only).
void check_run_shape(const SimSettings& settings);

}  // namespace atlas
