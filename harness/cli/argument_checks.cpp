#include "harness/cli/argument_checks.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "engine/mesh/up_axis.h"
#include "engine/sim/build_sim_model.h"
#include "engine/sim/physics_profile.h"
#include "engine/sim/platform.h"
#include "metrics/dso_protocol.h"
#include "metrics/perturbation_success.h"

namespace atlas {

CLI::Validator parsed_by(const std::string& kind, const std::function<void(const std::string&)>& parse) {
  return CLI::Validator(
      [parse](std::string& text) {
        try {
          parse(text);
          return std::string();
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
      },
      kind);
}

CLI::Validator profile_name() {
  return parsed_by("PROFILE", [](const std::string& t) { physics_profile(t); });
}
CLI::Validator contact_set_name() {
  return parsed_by("SET", [](const std::string& t) { parse_contact_set(t); });
}
CLI::Validator platform_spec() {
  return parsed_by("PLATFORM", [](const std::string& t) { parse_platform(t); });
}
CLI::Validator up_axis_spec() {
  return parsed_by("AXIS", [](const std::string& t) { parse_orientation(t); });
}
CLI::Validator success_rule_name() {
  return parsed_by("RULE", [](const std::string& t) { parse_success_rule(t); });
}
CLI::Validator dso_engine_name() {
  return parsed_by("ENGINE", [](const std::string& t) { parse_dso_engine(t); });
}

CLI::Validator step_spec() {
  return parsed_by("SECONDS|auto", [](const std::string& t) {
    if (t == "auto") return;
    size_t used = 0;
    double dt = 0;
    try {
      dt = std::stod(t, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != t.size() || !(dt > 0))
      throw std::invalid_argument("expected a positive number of seconds or auto, got '" + t + "'");
  });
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

}  // namespace atlas
