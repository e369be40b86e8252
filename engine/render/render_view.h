// One view of a scene traced with Embree: the rgb, normal, depth and mask passes of a mesh (and,
// for pictures of the physics, the platform under it), stratified supersampling, deterministic.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/mesh/mesh.h"
#include "engine/query/embree_scene.h"
#include "engine/render/orbit_cameras.h"
#include "engine/render/surface_look.h"

namespace atlas {

/// The ground a body stands on, drawn as a grey checkerboard: the plane through `point` with
/// unit `normal`, or the sphere of `radius` centred at `point`.
struct Ground {
  bool sphere = false;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< of the plane
  double radius = 0;                                  ///< of the sphere
  double checker = 0.1;                               ///< side of the checkerboard's squares, metres
  double extent = 1.0;  ///< the plane is drawn out to this distance from `point` (no horizon to alias)
};

/// A mesh ready to be traced: its BVH and its look, and the ground when there is one.
class RenderScene {
 public:
  /// Builds the BVH of `mesh` (throws std::invalid_argument for a mesh with no triangle) and its
  /// look (a texture it cannot read is a warning in *warnings).
  /// `build`: kForRays for many views, kQuick for a frame or two (the filmstrip's poses).
  RenderScene(const Mesh& mesh, std::vector<std::string>* warnings, std::optional<Ground> ground = std::nullopt,
              BvhBuild build = BvhBuild::kForRays);

  const EmbreeScene& bvh() const { return bvh_; }
  const SurfaceLook& look() const { return look_; }
  const std::optional<Ground>& ground() const { return ground_; }
  /// Points whose convex hull holds the mesh (outline_points): rays that miss their projected
  /// outline need no traversal.
  const Eigen::MatrixX3d& outline() const { return outline_; }

 private:
  Eigen::MatrixX3d outline_;
  EmbreeScene bvh_;
  SurfaceLook look_;
  std::optional<Ground> ground_;
};

/// How a view is shaded and sampled.
struct ShadeSettings {
  int spp = 4;  ///< samples per pixel on a stratified grid (a x b cells, a*b = spp)
  Eigen::Vector3d background{1, 1, 1};
  double ambient = 0.3;  ///< colour = albedo (ambient + (1 - ambient) |n·d|): a head light
  bool depth = true;     ///< trace the pixel-centre ray for the depth pass
};

/// A traced view: W*H pixels, row-major from the top-left.
struct Frame {
  int width = 0, height = 0;
  std::vector<float> rgb;     ///< 3 per pixel: the shaded colour over the background
  std::vector<float> normal;  ///< 3 per pixel: (n + 1) / 2 of the world normal facing the camera, over the background
  std::vector<float> mask;    ///< 1 per pixel: the share of the pixel's samples that hit the surface
  std::vector<float> depth;   ///< 1 per pixel: distance along the pixel-centre ray, metres; inf for background
  long long rays = 0;         ///< primary rays resolved: W * H * (samples per pixel, and the depth pass's centre ray)
  long long traced =
      0;  ///< of those, the rays given to Embree (the rest pass outside the mesh's projected convex hull: background)
};

/// Traces `camera`'s view of `scene`. Pixels are independent and split over the process's task
/// pool, so the frame is the same for any number of threads. Throws std::invalid_argument for
/// spp < 1.
Frame render_view(const RenderScene& scene, const Camera& camera, const ShadeSettings& settings);

}  // namespace atlas
