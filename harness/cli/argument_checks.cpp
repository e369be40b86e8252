#include "harness/cli/argument_checks.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "engine/mesh/up_axis.h"
#include "engine/sim/step_loop.h"

namespace atlas {

void check_up_option(const std::string& option, const std::string& up) {
  try {
    parse_orientation(up);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(option + ": " + e.what());
  }
}

void require_finite_floats(CLI::App& app) {
  // No description: the help's type names stay as they are.
  const CLI::Validator finite(
      [](std::string& text) {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        const bool number = end != text.c_str();  // anything else is the conversion's to refuse
        return number && !std::isfinite(value) ? "expected a finite number, got " + text : std::string();
      },
      "");
  for (CLI::Option* option : app.get_options())
    if (option->get_type_name().rfind("FLOAT", 0) == 0) option->check(finite);
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) require_finite_floats(*sub);
}

void check_input_file_option(const std::string& option, const std::string& path) {
  if (path.empty()) return;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw std::invalid_argument(option + " " + path + ": no such file");
  if (!std::filesystem::is_regular_file(path, ec)) throw std::invalid_argument(option + " " + path + ": not a regular file");
}

void check_run_shape(const SimSettings& given) {
  SimSettings settings = given;
  const bool automatic = settings.dt == 0;
  if (automatic) settings.dt = settings.sample_dt;  // auto divides the sample step by construction
  try {
    loop_shape(settings);
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    const bool dt_fault = !automatic && what.rfind("T =", 0) != 0;
    throw std::invalid_argument(std::string(dt_fault ? "--dt" : "--T") + ": " + what);
  }
}

}  // namespace atlas
