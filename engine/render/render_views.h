// A mesh's views written to a folder: one PNG per (pass, view), depth also as EXR in metres,
// a contact sheet per pass and cameras.json. What `atlas-bench render` and the render metric do.
#pragma once

#include <string>
#include <vector>

#include "engine/mesh/mesh.h"
#include "engine/render/orbit_cameras.h"
#include "engine/render/render_view.h"

namespace atlas {

/// What to render.
struct ViewSettings {
  OrbitRig rig;
  int size = 512;  ///< square images of size x size pixels
  std::vector<std::string> passes{"rgb", "normal", "depth", "mask"};
  ShadeSettings shade;
  bool centre_at_origin =
      false;             ///< true: look at the origin (a threestudio export as it is); false: the bounding-box centre
  int sheet_every = 10;  ///< the contact sheets hold views 0, k, 2k, ...
};

/// What was written, and where the time went.
struct RenderedViews {
  std::vector<std::string> files;     ///< names relative to the folder, in the order written
  std::vector<std::string> warnings;  ///< e.g. a texture that could not be read
  std::string albedo_source;          ///< "texture", "vertex colours" or "grey"
  long long rays = 0;                 ///< primary rays cast
  double bvh_seconds = 0;             ///< wall time of the BVH build
  double trace_seconds = 0;           ///< tracing and shading, summed over views (CPU time when views run at once)
  double encode_seconds = 0;          ///< image encoding, summed the same way
};

/// The passes a comma-separated list names (rgb, normal, depth, mask); throws std::invalid_argument
/// naming an unknown one.
std::vector<std::string> parse_passes(const std::string& list);

/// The cameras of `settings` around `mesh` (z up): the rig's views around the origin, or around the
/// bounding-box centre. Throws std::invalid_argument for a size below 1 pixel.
std::vector<Camera> view_cameras(const Mesh& mesh, const ViewSettings& settings);

/// Renders `mesh` (z up) into `dir`: <pass>_<view:03d>.png for each pass and view (rgb and normal
/// as RGBA whose alpha is the mask; depth as 16-bit grey, near bright, far dark, background black;
/// mask as grey), depth_<view:03d>.exr (metres, inf for background), sheet_<pass>.png and
/// cameras.json. Each file is written whole. Throws std::invalid_argument for an empty mesh or bad
/// settings and std::runtime_error naming a file that cannot be written.
RenderedViews render_views(const Mesh& mesh, const ViewSettings& settings, const std::string& dir);

/// The image files of folder `dir`, in name order: the rgb_*.png views render_views writes when
/// there are any, else every .png, .jpg and .jpeg. Throws std::invalid_argument naming the folder
/// when it is not one or holds no image.
std::vector<std::string> view_images(const std::string& dir);

}  // namespace atlas
