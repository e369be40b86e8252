#include "harness/cli/render_command.h"

#include <cstdio>
#include <memory>
#include <sstream>

#include "engine/image/write_image.h"
#include "engine/mesh/load_mesh.h"
#include "engine/mesh/load_upright.h"
#include "engine/mesh/mass_properties.h"
#include "engine/mesh/up_axis.h"
#include "engine/render/fall_strip.h"
#include "engine/render/render_views.h"
#include "engine/sim/physics_profile.h"
#include "engine/sim/platform.h"
#include "harness/cli/argument_checks.h"
#include "harness/cli/exit_status.h"

namespace atlas {
namespace {

/// white, black or R,G,B with each in [0, 1].
Eigen::Vector3d parse_background(const std::string& text) {
  if (text == "white") return Eigen::Vector3d::Ones();
  if (text == "black") return Eigen::Vector3d::Zero();
  std::stringstream in(text);
  Eigen::Vector3d c;
  char comma1 = 0, comma2 = 0;
  if (in >> c.x() >> comma1 >> c.y() >> comma2 >> c.z() && comma1 == ',' && comma2 == ',' && (in >> std::ws).eof() &&
      c.minCoeff() >= 0 && c.maxCoeff() <= 1)
    return c;
  throw std::invalid_argument("--background '" + text + "': expected white, black or R,G,B with each in [0, 1]");
}

}  // namespace

std::function<int()> add_render_command(CLI::App& app) {
  struct Args {
    std::string mesh, out, passes = "rgb,normal,depth,mask", center = "bbox", up = "+z", background = "white";
    std::string profile = "atlas3d", platform = "plane";
    int views = 120, size = 512, spp = 4, sheet_every = 10;
    double elevation = 15, distance = 2.0, fovy = 70, extent = 0;
    bool fall = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Render MESH with Embree from threestudio's test cameras (views on a circle at one elevation, "
      "OpenGL convention) into DIR: <pass>_<view>.png per pass and view, depth_<view>.exr in metres, "
      "sheet_<pass>.png (every 10th view) and cameras.json. With --fall, write fall.png instead: the "
      "TRD run's body at t = 0, 0.25, 0.5, 1 and 2 s on its platform.");
  cmd->add_option("mesh", a->mesh, "mesh file (OBJ with its MTL texture, PLY with vertex colours, OFF, ...)")
      ->required();
  cmd->add_option("--out", a->out, "folder to write")->required();
  cmd->add_option("--views", a->views, "views at azimuths 0, 360/N, ... degrees")
      ->check(CLI::Range(1, 3600))
      ->capture_default_str();
  cmd->add_option("--size", a->size, "image side in pixels")->check(CLI::Range(1, 8192))->capture_default_str();
  cmd->add_option("--passes", a->passes, "comma-separated: rgb, normal, depth, mask")
      ->capture_default_str()
      ->check(parsed_by("PASSES", [](const std::string& t) { parse_passes(t); }));
  cmd->add_option("--elevation", a->elevation, "camera elevation, degrees")->capture_default_str();
  cmd->add_option("--distance", a->distance, "camera distance from the centre, metres")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--fovy", a->fovy, "vertical field of view, degrees")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 179.9));
  cmd->add_option("--center", a->center,
                  "bbox: place the mesh upright and look at its bounding-box centre; origin: keep the file's "
                  "coordinates (turned z-up) and look at the origin, as for a threestudio export")
      ->check(CLI::IsMember({"bbox", "origin"}))
      ->capture_default_str();
  cmd->add_option("--up", a->up, "up axis of the file")->capture_default_str()->check(up_axis_spec());
  cmd->add_option("--extent", a->extent, "scale so the largest side is this many metres (0: keep units; bbox only)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--background", a->background, "white, black or R,G,B in [0, 1]")->capture_default_str();
  cmd->add_option("--spp", a->spp, "samples per pixel, on a stratified grid (deterministic)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option("--sheet-every", a->sheet_every, "the contact sheets hold every k-th view")
      ->check(CLI::Range(1, 3600))
      ->capture_default_str();
  cmd->add_flag("--fall", a->fall, "write fall.png, the filmstrip of the TRD run, instead of the views");
  cmd->add_option("--profile", a->profile, "physics profile of the fall (and whose centre of mass is placed)")
      ->check(profile_name())
      ->capture_default_str();
  cmd->add_option("--platform", a->platform, "what the body falls on: plane, incline:DEG or sphere:RADIUS")
      ->check(platform_spec())
      ->capture_default_str();
  return when_parsed(cmd, "render", [=] {
    // Every value is checked before the mesh is read, --platform also without --fall.
    const PhysicsProfile profile = physics_profile(a->profile);
    const Platform platform = parse_platform(a->platform);
    const std::vector<std::string> passes = parse_passes(a->passes);
    ShadeSettings shade;
    shade.spp = a->spp;
    shade.background = parse_background(a->background);
    if (a->fall) {
      const Mesh mesh = load_upright(a->mesh, a->up, profile.mass, a->extent);
      const MassProperties mp = mass_properties(mesh, profile.mass, profile.density);
      std::vector<std::string> warnings;
      FallStripSettings fs;
      fs.spp = a->spp;
      SimSettings sim;
      sim.dt = 0;  // the body's stable step, as the render metric's filmstrip
      const Image strip = fall_strip(mesh, mp, profile, platform, ContactSet::kAuto, sim, fs, &warnings);
      for (const std::string& w : warnings) std::fprintf(stderr, "atlas-bench render: warning: %s\n", w.c_str());
      write_image(a->out + "/fall.png", strip);
      std::printf("wrote %s/fall.png (t = 0, 0.25, 0.5, 1, 2 s; %s on %s)\n", a->out.c_str(), profile.name.c_str(),
                  platform.name.c_str());
      return;
    }
    ViewSettings s;
    s.rig = {a->views, a->elevation, a->distance, a->fovy};
    s.size = a->size;
    s.passes = passes;
    s.shade = shade;
    s.sheet_every = a->sheet_every;
    s.centre_at_origin = a->center == "origin";
    Mesh mesh;
    if (s.centre_at_origin) {
      mesh = load_mesh(a->mesh);
      orient_z_up(mesh, a->up);
    } else {
      mesh = load_upright(a->mesh, a->up, profile.mass, a->extent);
    }
    std::fprintf(stderr, "render: %d views of %s at %d px, %d spp\n", a->views, a->mesh.c_str(), a->size, a->spp);
    const RenderedViews r = render_views(mesh, s, a->out);
    for (const std::string& w : r.warnings) std::fprintf(stderr, "atlas-bench render: warning: %s\n", w.c_str());
    const double mrays = r.trace_seconds > 0 ? 1e-6 * double(r.rays) / r.trace_seconds : 0;
    std::printf(
        "wrote %zu files to %s (albedo: %s; %.1f M rays, %.1f Mrays/s; bvh %.2f s, trace %.2f s, encode %.2f s)\n",
        r.files.size(), a->out.c_str(), r.albedo_source.c_str(), 1e-6 * double(r.rays), mrays, r.bvh_seconds,
        r.trace_seconds, r.encode_seconds);
  });
}

}  // namespace atlas
