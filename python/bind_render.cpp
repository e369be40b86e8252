// render: threestudio's test views of a mesh as numpy arrays, the same numbers as the files
// `atlas-bench render` writes (rgb and normal as their PNGs' colour channels, depth as its EXR).
#include <algorithm>
#include <cstdint>
#include <nanobind/stl/string.h>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/image/quantised.h"
#include "engine/mesh/load_upright.h"
#include "engine/mesh/up_axis.h"
#include "engine/parallel/task_pool.h"
#include "engine/render/render_view.h"
#include "engine/render/render_views.h"
#include "engine/sim/physics_profile.h"
#include "python/bindings.h"
#include "python/engine_call.h"
#include "python/json_arguments.h"
#include "python/mesh_arrays.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace atlas::python {
namespace {

/// A numpy array owning `values`, of `shape`.
template <class T>
nb::object array_of(std::vector<T>&& values, std::vector<size_t> shape) {
  auto* data = new std::vector<T>(std::move(values));
  nb::capsule owner(data, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  return nb::cast(nb::ndarray<nb::numpy, T>(data->data(), shape.size(), shape.data(), owner));
}

/// The views' pixels, pass by pass, view after view.
struct Views {
  std::vector<std::uint8_t> rgb, normal;  ///< 3 per pixel
  std::vector<float> depth, mask;         ///< 1 per pixel
  std::vector<Camera> cameras;
  std::vector<std::string> warnings;
  std::string albedo_source;
};

/// Renders the views of `s` of `mesh` (z up) into memory, views at once on the task pool.
Views trace(const Mesh& mesh, const ViewSettings& s) {
  Views out;
  out.cameras = view_cameras(mesh, s);
  const RenderScene scene(mesh, &out.warnings);
  out.albedo_source = scene.look().albedo_source();
  auto has = [&](const char* pass) { return std::find(s.passes.begin(), s.passes.end(), pass) != s.passes.end(); };
  ShadeSettings shade = s.shade;
  shade.depth = has("depth");
  const size_t pixels = size_t(s.size) * size_t(s.size), n = out.cameras.size();
  if (has("rgb")) out.rgb.resize(n * pixels * 3);
  if (has("normal")) out.normal.resize(n * pixels * 3);
  if (has("depth")) out.depth.resize(n * pixels);
  if (has("mask")) out.mask.resize(n * pixels);
  parallel_for(n, [&](size_t k) {
    const Frame f = render_view(scene, out.cameras[k], shade);
    auto put = [&](auto& to, const auto& from) { std::copy(from.begin(), from.end(), to.begin() + k * from.size()); };
    if (!out.rgb.empty()) put(out.rgb, quantised<std::uint8_t>(f.rgb));
    if (!out.normal.empty()) put(out.normal, quantised<std::uint8_t>(f.normal));
    if (!out.depth.empty()) put(out.depth, f.depth);
    if (!out.mask.empty()) put(out.mask, f.mask);
  });
  return out;
}

}  // namespace

void bind_render(nb::module_& m) {
  m.def(
      "render",
      [](nb::handle mesh, const std::string& options, int threads) {
        const Options o(options);
        const MeshArgument arg = mesh_argument(mesh);
        ViewSettings s;
        s.rig.views = o.get("views", s.rig.views);
        s.rig.elevation_deg = o.get("elevation", s.rig.elevation_deg);
        s.rig.distance = o.get("distance", s.rig.distance);
        s.rig.fovy_deg = o.get("fovy", s.rig.fovy_deg);
        s.size = o.get("size", s.size);
        s.passes = parse_passes(o.get("passes", std::string("rgb,normal,depth,mask")));
        s.shade.spp = o.get("spp", s.shade.spp);
        const std::vector<double> bg = o.get("background", std::vector<double>{1, 1, 1});
        if (bg.size() != 3) throw std::invalid_argument("background: expected 3 values in [0, 1]");
        s.shade.background = {bg[0], bg[1], bg[2]};
        const std::string center = o.get("center", std::string("bbox"));
        if (center != "bbox" && center != "origin")
          throw std::invalid_argument("center '" + center + "': expected bbox or origin");
        s.centre_at_origin = center == "origin";
        Views v;
        {
          EngineCall call(threads);
          const PhysicsProfile profile = physics_profile(o.get("profile", std::string("atlas3d")));
          Mesh placed = resolve(arg);
          if (s.centre_at_origin)
            orient_z_up(placed, o.get("up", std::string("+z")));
          else
            make_upright(placed, o.get("up", std::string("+z")), profile.mass, o.get("extent", 0.0));
          v = trace(placed, s);
        }
        const size_t n = v.cameras.size(), h = size_t(s.size), w = size_t(s.size);
        nb::dict d;
        if (!v.rgb.empty()) d["rgb"] = array_of(std::move(v.rgb), {n, h, w, 3});
        if (!v.normal.empty()) d["normal"] = array_of(std::move(v.normal), {n, h, w, 3});
        if (!v.depth.empty()) d["depth"] = array_of(std::move(v.depth), {n, h, w});
        if (!v.mask.empty()) d["mask"] = array_of(std::move(v.mask), {n, h, w});
        d["cameras"] = json_bytes(cameras_json(v.cameras));
        nb::list warnings;
        for (const std::string& text : v.warnings) warnings.append(os_str(text));
        d["warnings"] = warnings;
        d["albedo_source"] = v.albedo_source;
        return d;
      },
      "mesh"_a, "options"_a, "threads"_a,
      "The views `atlas-bench render` draws, as arrays: rgb and normal (views, H, W, 3) uint8, depth (views, H, W) "
      "float32 in metres (inf for background), mask (views, H, W) float32 coverage, cameras as JSON.");
}

}  // namespace atlas::python
