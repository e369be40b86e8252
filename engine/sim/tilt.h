// How far the body's up axis has turned.
#pragma once

#include <Eigen/Geometry>

namespace atlas {

/// Angle in degrees between the up axes (R z) of two orientations; yaw does not count.
double tilt_deg(const Eigen::Quaterniond& from, const Eigen::Quaterniond& to);

}  // namespace atlas
