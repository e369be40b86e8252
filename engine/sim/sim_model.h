// The constant part of a simulation (MuJoCo's mjModel): one rigid body's mass properties, its
// contact candidates, the contact law's constants and the platform. Built once per mesh.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/sim/physics_profile.h"
#include "engine/sim/platform.h"

namespace atlas {

/// A ball of contact candidates (body frame, about the centre of mass) that lets a step skip every
/// candidate inside it at once: a signed distance is 1-Lipschitz, so if the ball's centre is more
/// than its radius above the platform, no point in it can touch.
struct ContactCluster {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0;
  double pivot_reach = 0;  ///< largest distance of a point in the ball from SimModel::pivot, m
  int begin = 0;           ///< first column of SimModel::contact_points (or first fine cluster, for a group)
  int end = 0;             ///< one past the last
};

/// Most candidates in one leaf ball of SimModel::clusters.
constexpr int kContactClusterSize = 8;

/// One rigid body against one static platform. The body frame is the mesh frame at placement:
/// at t = 0 the body's rotation is the identity and its origin is the mesh origin.
template <class T = double>
struct SimModel {
  using Vec3 = Eigen::Matrix<T, 3, 1>;
  using Mat3 = Eigen::Matrix<T, 3, 3>;

  T mass = T(0);                         ///< kg
  Vec3 com_body = Vec3::Zero();          ///< centre of mass in the body frame, m
  Mat3 inertia_body = Mat3::Zero();      ///< about the centre of mass, body axes, kg m^2
  Mat3 inv_inertia_body = Mat3::Zero();  ///< its inverse, 1 / (kg m^2)
  /// Contact candidates, body frame, relative to the centre of mass, m: 3 by #C, stored cluster by
  /// cluster; `contact_vertex[i]` is the mesh vertex of column i. Forces are summed in ascending
  /// vertex order, so any candidate set that contains every touching vertex gives the same sums.
  Eigen::Matrix<T, 3, Eigen::Dynamic> contact_points;
  std::vector<int> contact_vertex;
  /// The same candidates as scalars, one coordinate per column (#C by 3, m), so that a plane's
  /// heights of a cluster are computed together.
  Eigen::Matrix<double, Eigen::Dynamic, 3> contact_xyz;
  double reach = 0;   ///< largest |contact point|, m: scale of the rounding slack
  double height = 0;  ///< the body's extent along its z axis (upright: its height), m
  /// The point under the centre of mass at the level of the lowest candidate (body frame, about
  /// the centre of mass): where a standing body rocks. Candidates near it barely move when the
  /// body rocks, which is what lets the culling bound their travel tightly.
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();  ///< m
  std::vector<ContactCluster> clusters;             ///< leaves of at most kContactClusterSize candidates
  std::vector<ContactCluster> blocks;               ///< balls of about 64 candidates over ranges of `clusters`
  std::vector<ContactCluster> groups;               ///< balls of about 512 candidates over ranges of `blocks`
  std::vector<ContactCluster> regions;              ///< balls of about 4096 candidates over ranges of `groups`
  ContactMaterial material;                         ///< the contact law's constants (their units on ContactMaterial)
  double thickness = 1e-5;        ///< contact shell: a point touches within this height of the platform, m
  double angular_damping = 0.05;  ///< fraction of the angular velocity lost per second, 1/s (Warp's)
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.81);  ///< m/s^2
  Platform platform;
  std::string contacts = "all";  ///< "all" vertices or "hull" vertices
};

}  // namespace atlas
