#include "engine/sim/tilt.h"

#include <algorithm>
#include <cmath>

namespace atlas {

double tilt_deg(const Eigen::Quaterniond& from, const Eigen::Quaterniond& to) {
  const Eigen::Vector3d a = from * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d b = to * Eigen::Vector3d::UnitZ();
  // atan2 of |a x b| and a . b stays accurate near 0 and 180 degrees, where acos does not.
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
}

}  // namespace atlas
