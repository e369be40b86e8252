// What the body stands on (paper §5, "standability on different platforms"): the ground plane,
// an incline, or a sphere. The contact law only asks a platform two things about a point: how far
// above the surface it is, and which way the surface faces there.
#pragma once

#include <cmath>
#include <string>

#include <Eigen/Core>

namespace atlas {

/// A static support surface.
///   plane   through `point` with unit outward `normal` (the ground; an incline when tilted)
///   sphere  centre `point`, radius `radius` (the body sits on its top)
struct Platform {
  enum class Kind { kPlane, kSphere };
  Kind kind = Kind::kPlane;
  std::string name = "plane";  ///< as the user wrote it: plane, incline:DEG or sphere:RADIUS
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double radius = 0;

  /// Height of world point `p` above the surface (negative inside it). 1-Lipschitz in `p`.
  template <class T>
  T signed_distance(const Eigen::Matrix<T, 3, 1>& p) const {
    if (kind == Kind::kSphere) return (p - point.cast<T>()).norm() - T(radius);
    return (p - point.cast<T>()).dot(normal.cast<T>());
  }
  /// Outward unit normal of the surface at the point closest to `p`.
  template <class T>
  Eigen::Matrix<T, 3, 1> normal_at(const Eigen::Matrix<T, 3, 1>& p) const {
    if (kind == Kind::kSphere) {
      const Eigen::Matrix<T, 3, 1> r = p - point.cast<T>();
      const T len = r.norm();
      return len > T(0) ? Eigen::Matrix<T, 3, 1>(r / len) : Eigen::Matrix<T, 3, 1>::UnitZ();
    }
    return normal.cast<T>();
  }
  /// True for planes: only convex-hull points of a body can touch a plane first, so a hull-band
  /// candidate set is exact. On a sphere concave parts of the body can touch, so it is false.
  bool hull_contacts_suffice() const { return kind == Kind::kPlane; }
};

/// The ground plane z = 0 with normal +z.
inline Platform ground_plane() { return Platform{}; }

/// A plane through the origin tilted by `degrees` about the y axis: normal R_y(θ) z, so it runs
/// downhill towards +x.
Platform incline(double degrees);

/// A sphere of radius `radius` whose top is the origin (centre (0, 0, -radius)).
Platform sphere_platform(double radius);

/// Parses "plane", "incline:DEG" (0 <= DEG < 90) or "sphere:RADIUS" (RADIUS > 0, metres);
/// throws std::invalid_argument saying what is wrong.
Platform parse_platform(const std::string& text);

}  // namespace atlas
