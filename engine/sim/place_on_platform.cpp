#include "engine/sim/place_on_platform.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace atlas {

Eigen::Quaterniond platform_alignment(const Platform& platform) {
  if (platform.kind == Platform::Kind::kSphere) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), platform.normal);
}

Eigen::Vector3d resting_com(const Platform& platform, const Eigen::Matrix3Xd& rel) {
  if (platform.kind == Platform::Kind::kPlane) {
    const double lowest = (platform.normal.transpose() * rel).minCoeff();
    return platform.point - lowest * platform.normal;
  }
  // A point at horizontal distance rho < R from the sphere's axis is outside the sphere when its
  // height is at least centre_z + sqrt(R^2 - rho^2); the body rests where the tightest one is met.
  const double R = platform.radius;
  double z = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < rel.cols(); ++i) {
    const double rho2 = rel(0, i) * rel(0, i) + rel(1, i) * rel(1, i);
    if (rho2 < R * R) z = std::max(z, platform.point.z() + std::sqrt(R * R - rho2) - rel(2, i));
  }
  if (!std::isfinite(z))
    throw std::invalid_argument("no point of the body lies above the sphere of radius " + std::to_string(R) +
                                " m, so it cannot rest on it");
  return Eigen::Vector3d(platform.point.x(), platform.point.y(), z);
}

Mesh place_on_platform(const Mesh& upright, const Eigen::Vector3d& com, const Platform& platform) {
  const Eigen::Matrix3d R = platform_alignment(platform).toRotationMatrix();
  const Eigen::Matrix3Xd rel = R * (upright.V.rowwise() - com.transpose()).transpose();
  const Eigen::Vector3d c = resting_com(platform, rel);
  Mesh placed = upright;
  placed.V = (rel.colwise() + c).transpose();
  placed.centroid_origin = R * (upright.centroid_origin - com) + c;
  return placed;
}

}  // namespace atlas
