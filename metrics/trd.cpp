#include "metrics/trd.h"

#include <stdexcept>

namespace atlas {

double trd(const Trajectory& traj) {
  if (traj.states.size() < 2) throw std::invalid_argument("TRD needs at least one sample after t = 0");
  const Eigen::Vector3d up0 = traj.states.front().q * Eigen::Vector3d::UnitZ();
  double sum = 0;
  for (size_t k = 1; k < traj.states.size(); ++k) sum += (traj.states[k].q * Eigen::Vector3d::UnitZ() - up0).norm();
  return sum / static_cast<double>(traj.states.size() - 1);
}

}  // namespace atlas
