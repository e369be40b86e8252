#include "engine/sim/platform.h"

#include <stdexcept>

#include <Eigen/Geometry>

namespace atlas {
namespace {

// The number after "kind:" in `text`, or an error naming what was expected.
double parameter_of(const std::string& text, const std::string& kind, const char* what) {
  const std::string value = text.substr(kind.size() + 1);
  size_t used = 0;
  double x = 0;
  try {
    x = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != value.size() || !std::isfinite(x))
    throw std::invalid_argument("platform '" + text + "': '" + value + "' is not a number (" + what + ")");
  return x;
}

}  // namespace

Platform incline(double degrees) {
  Platform p;
  p.name = "incline:" + std::to_string(degrees);
  p.normal = Eigen::AngleAxisd(degrees * M_PI / 180.0, Eigen::Vector3d::UnitY()) * Eigen::Vector3d::UnitZ();
  return p;
}

Platform sphere_platform(double radius) {
  Platform p;
  p.kind = Platform::Kind::kSphere;
  p.name = "sphere:" + std::to_string(radius);
  p.point = Eigen::Vector3d(0, 0, -radius);
  p.radius = radius;
  return p;
}

Platform parse_platform(const std::string& text) {
  if (text == "plane") return ground_plane();
  if (text.rfind("incline:", 0) == 0) {
    const double deg = parameter_of(text, "incline", "degrees");
    if (!(deg >= 0 && deg < 90))
      throw std::invalid_argument("platform '" + text + "': the incline must be in [0, 90) degrees");
    Platform p = incline(deg);
    p.name = text;
    return p;
  }
  if (text.rfind("sphere:", 0) == 0) {
    const double r = parameter_of(text, "sphere", "radius in metres");
    if (!(r > 0)) throw std::invalid_argument("platform '" + text + "': the sphere radius must be positive");
    Platform p = sphere_platform(r);
    p.name = text;
    return p;
  }
  throw std::invalid_argument("platform '" + text + "' is not one of plane, incline:DEG, sphere:RADIUS");
}

}  // namespace atlas
