#include "harness/cli/place_command.h"

#include <memory>

#include "engine/mesh/file_extension.h"
#include "engine/mesh/load_upright.h"
#include "engine/mesh/save_obj.h"
#include "engine/sim/physics_profile.h"
#include "harness/cli/argument_checks.h"
#include "harness/cli/exit_status.h"

namespace atlas {

std::function<int()> add_place_command(CLI::App& app) {
  struct Args {
    std::string mesh, up = "+z", profile = "atlas3d", out, frame = "upright";
    double extent = 0;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "place",
      "Write MESH rotated to z-up and placed upright (lowest vertex on z = 0, centre of mass over the "
      "origin) as OBJ: the exact input a reference simulator needs to reproduce our run.");
  cmd->add_option("mesh", a->mesh, "mesh file")->required();
  cmd->add_option("--up", a->up, "up axis of the file")->capture_default_str()->check(up_axis_spec());
  cmd->add_option("--profile", a->profile, "whose centre of mass is put over the origin")
      ->capture_default_str()
      ->check(profile_name());
  cmd->add_option("--out", a->out, "OBJ file to write")->required();
  cmd->add_option("--extent", a->extent, "scale so the largest side is this many metres (0: keep units)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--frame", a->frame,
                  "upright: centre of mass over the origin; atlas3d: moved sideways so the point the atlas3d "
                  "centroid is taken about is the origin (lowest vertex still on z = 0): the frame Atlas3D's own "
                  "code computes in, which keeps an open surface the same body when the file is evaluated again")
      ->check(CLI::IsMember({"upright", "atlas3d"}))
      ->capture_default_str();
  return when_parsed(cmd, "place", [=] {
    const PhysicsProfile profile = physics_profile(a->profile);
    if (lowercase_extension(a->out) != ".obj")
      throw std::invalid_argument("--out " + a->out + ": place writes OBJ; name a .obj file");
    Mesh m = load_upright(a->mesh, a->up, profile.mass, a->extent);
    if (a->frame == "atlas3d") to_atlas3d_frame(m);
    save_obj(m, a->out);
  });
}

}  // namespace atlas
