#include "engine/render/orbit_cameras.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

namespace atlas {

Camera orbit_camera(double azimuth_deg, double elevation_deg, double distance, double fovy_deg,
                    const Eigen::Vector3d& centre, int width, int height) {
  if (width < 1 || height < 1) throw std::invalid_argument("camera: the image needs at least one pixel");
  if (!(fovy_deg > 0 && fovy_deg < 180)) throw std::invalid_argument("camera: fovy must be in (0, 180) degrees");
  if (!(distance > 0)) throw std::invalid_argument("camera: the distance must be positive");
  const double a = azimuth_deg * std::numbers::pi / 180, e = elevation_deg * std::numbers::pi / 180;
  Camera c;
  c.azimuth_deg = azimuth_deg;
  c.elevation_deg = elevation_deg;
  c.width = width;
  c.height = height;
  c.focal = height / (2 * std::tan(0.5 * fovy_deg * std::numbers::pi / 180));
  const Eigen::Vector3d position =
      centre + distance * Eigen::Vector3d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
  const Eigen::Vector3d lookat = (centre - position).normalized();
  const Eigen::Vector3d side = lookat.cross(Eigen::Vector3d::UnitZ());
  if (side.norm() < 1e-9)
    throw std::invalid_argument("camera: elevation " + std::to_string(elevation_deg) + " looks straight along z");
  const Eigen::Vector3d right = side.normalized();
  const Eigen::Vector3d up = right.cross(lookat);
  c.c2w.block<3, 1>(0, 0) = right;
  c.c2w.block<3, 1>(0, 1) = up;
  c.c2w.block<3, 1>(0, 2) = -lookat;
  c.c2w.block<3, 1>(0, 3) = position;
  return c;
}

std::vector<Camera> orbit_cameras(const OrbitRig& rig, const Eigen::Vector3d& centre, int width, int height) {
  if (rig.views < 1) throw std::invalid_argument("cameras: at least one view");
  std::vector<Camera> out;
  out.reserve(size_t(rig.views));
  const int parts = rig.endpoint ? std::max(rig.views - 1, 1) : rig.views;
  for (int k = 0; k < rig.views; ++k)
    out.push_back(
        orbit_camera(360.0 * k / parts, rig.elevation_deg, rig.distance, rig.fovy_deg, centre, width, height));
  return out;
}

nlohmann::json cameras_json(const std::vector<Camera>& cameras) {
  nlohmann::json views = nlohmann::json::array();
  for (size_t k = 0; k < cameras.size(); ++k) {
    const Camera& c = cameras[k];
    nlohmann::json m = nlohmann::json::array();
    for (int r = 0; r < 4; ++r) m.push_back({c.c2w(r, 0), c.c2w(r, 1), c.c2w(r, 2), c.c2w(r, 3)});
    views.push_back({{"view", k},
                     {"azimuth_deg", c.azimuth_deg},
                     {"elevation_deg", c.elevation_deg},
                     {"c2w", m},
                     {"intrinsics",
                      {{"fx", c.focal},
                       {"fy", c.focal},
                       {"cx", 0.5 * c.width},
                       {"cy", 0.5 * c.height},
                       {"width", c.width},
                       {"height", c.height}}}});
  }
  return {{"convention", "OpenGL: the camera looks along its -z; c2w columns are right, up, back, position"},
          {"views", views}};
}

}  // namespace atlas
