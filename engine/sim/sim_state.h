// The stepped part of a simulation (MuJoCo's mjData): pose and velocities of the body.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace atlas {

/// Pose and twist of the body in the world frame. `q` rotates body to world (Hamilton, stored
/// xyzw as Eigen and Warp do); `v` is the velocity of the centre of mass; `w` the angular velocity.
template <class T = double>
struct SimState {
  Eigen::Matrix<T, 3, 1> x_com = Eigen::Matrix<T, 3, 1>::Zero();
  Eigen::Quaternion<T> q = Eigen::Quaternion<T>::Identity();
  Eigen::Matrix<T, 3, 1> v = Eigen::Matrix<T, 3, 1>::Zero();
  Eigen::Matrix<T, 3, 1> w = Eigen::Matrix<T, 3, 1>::Zero();
};

}  // namespace atlas
