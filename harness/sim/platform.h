// What the body stands on: a static surface that reports, for a point, how far above it the point
// is and which way the surface faces there.
#pragma once

#include <Eigen/Core>
#include <string>

namespace atlas {

/// A static support. Today a plane through `point` with unit normal `normal` (the ground, or an
/// incline when the normal is tilted); the contact law only asks `signed_distance` and `normal_at`.
struct Platform {
  std::string name = "plane";
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();

  /// Height of world point `p` above the surface (negative inside it).
  template <class T>
  T signed_distance(const Eigen::Matrix<T, 3, 1>& p) const {
    return (p - point.cast<T>()).dot(normal.cast<T>());
  }
  /// Outward unit normal of the surface at the point closest to `p`.
  template <class T>
  Eigen::Matrix<T, 3, 1> normal_at(const Eigen::Matrix<T, 3, 1>& /*p*/) const {
    return normal.cast<T>();
  }
  /// True when, as for any plane, only convex-hull points of the body can ever touch it.
  bool hull_contacts_suffice() const { return true; }
};

/// The ground plane z = 0 with normal +z.
inline Platform ground_plane() { return Platform{}; }

}  // namespace atlas
