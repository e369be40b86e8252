// threestudio's test cameras (docs/protocol.md §4), which Atlas3D's CLIP scores and GPTEval3D's judge bundles
// are rendered from: views on a circle around the object at one elevation, OpenGL convention
// (the camera looks along its own -z).
#pragma once

#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace atlas {

/// The circle of views.
struct OrbitRig {
  int views = 120;            ///< azimuths 0, 360/views, ... degrees
  double elevation_deg = 15;  ///< above the horizontal plane through the centre
  double distance = 2.0;      ///< from the centre, metres
  double fovy_deg = 70;       ///< vertical field of view
  /// true: azimuths 0, 360/(views - 1), ..., 360 degrees, the last view the first one again: the
  /// spacing of threestudio's test split (`torch.linspace(0, 360, n_test_views)`), which GPTEval3D's
  /// renders follow. false: 0, 360/views, ..., its validation split's.
  bool endpoint = false;
};

/// One pinhole camera of W by H pixels.
struct Camera {
  double azimuth_deg = 0, elevation_deg = 0;
  Eigen::Matrix4d c2w = Eigen::Matrix4d::Identity();  ///< columns: right, up, back (-lookat), position
  int width = 0, height = 0;
  double focal = 0;  ///< in pixels: H / (2 tan(fovy / 2))

  /// The camera's position in the world.
  Eigen::Vector3d position() const { return c2w.block<3, 1>(0, 3); }

  /// The world direction through image point (x, y) in pixels from the top-left corner (a pixel
  /// centre is (i + 0.5, j + 0.5)), not normalised: right x' + up y' - back with (x', y') on the
  /// image plane at distance 1.
  Eigen::Vector3d direction(double x, double y) const {
    return c2w.block<3, 1>(0, 0) * ((x - 0.5 * width) / focal) + c2w.block<3, 1>(0, 1) * ((0.5 * height - y) / focal) -
           c2w.block<3, 1>(0, 2);
  }

  /// The same direction as a unit vector.
  Eigen::Vector3d ray(double x, double y) const { return direction(x, y).normalized(); }
};

/// The camera at `azimuth_deg`, `elevation_deg`, `distance` from `centre`: position
/// centre + d (cos e cos a, cos e sin a, sin e); lookat = normalize(centre - position),
/// right = normalize(lookat x z), up = right x lookat. Throws std::invalid_argument when it would
/// look straight up or down (no right vector) or the size or field of view is not positive.
Camera orbit_camera(double azimuth_deg, double elevation_deg, double distance, double fovy_deg,
                    const Eigen::Vector3d& centre, int width, int height);

/// The rig's views around `centre`, in azimuth order (OrbitRig::endpoint: which spacing).
std::vector<Camera> orbit_cameras(const OrbitRig& rig, const Eigen::Vector3d& centre, int width, int height);

/// cameras.json's content: per view its azimuth, elevation, c2w (4 by 4, row-major) and
/// intrinsics (fx, fy, cx, cy, width, height).
nlohmann::json cameras_json(const std::vector<Camera>& cameras);

}  // namespace atlas
