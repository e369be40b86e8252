#include "harness/cli/fidelity_command.h"

#include <cstdio>
#include <memory>

#include "engine/io/json_text.h"
#include "engine/io/write_atomic.h"
#include "engine/mesh/load_upright.h"
#include "engine/sim/physics_profile.h"
#include "harness/cli/argument_checks.h"
#include "harness/cli/exit_status.h"
#include "harness/run/refine_cost.h"

namespace atlas {

std::function<int()> add_fidelity_command(CLI::App& app) {
  struct Args {
    std::string before, after, up = "+z", profile = "atlas3d", json;
    double extent = 0;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "fidelity",
      "What changing BEFORE into AFTER cost the shape, as a refined row's refine_cost measures it: symmetric "
      "Chamfer and Hausdorff distances (also as fractions of BEFORE's diagonal), the volume change, and DSO's "
      "F-score and Chamfer (fscore_dso, chamfer_dso: unit bounding boxes, 10,000 samples, point-to-point ICP). "
      "Prints JSON.");
  cmd->add_option("before", a->before, "the reference mesh (e.g. a refinement's input)")->required();
  cmd->add_option("after", a->after, "the changed mesh (e.g. its refinement)")->required();
  cmd->add_option("--up", a->up, "up axis of both files")->capture_default_str()->check(up_axis_spec());
  cmd->add_option("--extent", a->extent, "scale each so its largest side is this many metres (0: keep units)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--profile", a->profile, "whose centre of mass each is put upright over")
      ->capture_default_str()
      ->check(profile_name());
  cmd->add_option("--json", a->json, "also write the JSON to this file");
  return when_parsed(cmd, "fidelity", [=] {
    const PhysicsProfile profile = physics_profile(a->profile);
    const Mesh before = load_upright(a->before, a->up, profile.mass, a->extent);
    const Mesh after = load_upright(a->after, a->up, profile.mass, a->extent);
    const std::string text = json_text(refine_cost(before, after, profile)) + "\n";
    if (!a->json.empty()) write_file_atomic(a->json, text);
    std::fputs(text.c_str(), stdout);
  });
}

}  // namespace atlas
