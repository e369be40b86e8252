#include "sim/placed_body.h"

#include <limits>
#include <stdexcept>
#include <vector>

#include "mesh/convex_hull.h"
#include "sim/place_on_platform.h"

namespace atlas {

double default_hull_band(const Mesh& mesh) {
  return 0.01 * (mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff()).norm();
}

PlacedBody::PlacedBody(const Mesh& upright, const MassProperties& mp, const PhysicsProfile& profile,
                       const Platform& platform, ContactSet contacts)
    : platform_(platform) {
  use_hull_ = contacts == ContactSet::kHull || (contacts == ContactSet::kAuto && platform.hull_contacts_suffice());
  band_ = default_hull_band(upright);
  if (use_hull_) hull_ = build_sim_model(upright, mp, profile, platform, ContactSet::kHull, band_);
  all_ = build_sim_model(upright, mp, profile, platform, ContactSet::kAll, band_);
  all_points_ = (upright.V.rowwise() - mp.com.transpose()).transpose();
  std::vector<int> hull;
  try {
    hull = convex_hull(upright.V).vertices;
  } catch (const std::runtime_error&) {  // flat or degenerate: every vertex may be the top
    hull.resize(static_cast<size_t>(upright.V.rows()));
    for (size_t i = 0; i < hull.size(); ++i) hull[i] = static_cast<int>(i);
  }
  top_points_.resize(3, static_cast<Eigen::Index>(hull.size()));
  for (size_t i = 0; i < hull.size(); ++i)
    top_points_.col(static_cast<Eigen::Index>(i)) = upright.V.row(hull[i]).transpose() - mp.com;
}

SimState<double> PlacedBody::start(double phi_x, double phi_y) const {
  SimState<double> s;
  s.q = platform_alignment(platform_) * Eigen::Quaterniond(Eigen::AngleAxisd(phi_y, Eigen::Vector3d::UnitY())) *
        Eigen::Quaterniond(Eigen::AngleAxisd(phi_x, Eigen::Vector3d::UnitX()));
  // On a plane the lowest point is a hull vertex; a sphere can touch any vertex.
  const Eigen::Matrix3d R = s.q.toRotationMatrix();
  s.x_com = resting_com(platform_, R * (platform_.hull_contacts_suffice() ? top_points_ : all_points_));
  return s;
}

double PlacedBody::top_height(const SimState<double>& s) const {
  // The largest height above the platform is a convex function of the point for a plane or a
  // sphere, so it is attained at a hull vertex.
  if (platform_.kind == Platform::Kind::kPlane) {  // n·x + max_i (Rᵀn)·c_i: one dot product per point
    const Eigen::Vector3d u = s.q.toRotationMatrix().transpose() * platform_.normal;
    return platform_.signed_distance(s.x_com) + (u.transpose() * top_points_).maxCoeff();
  }
  const Eigen::Matrix3Xd p = (s.q.toRotationMatrix() * top_points_).colwise() + s.x_com;
  double h = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < p.cols(); ++i) h = std::max(h, platform_.signed_distance(Eigen::Vector3d(p.col(i))));
  return h;
}

BodyRun PlacedBody::record(double phi_x, double phi_y, const SimSettings& settings) const {
  const SimState<double> s0 = start(phi_x, phi_y);
  TrajectoryRecorder recorder(s0, settings);
  BodyRun out;
  const LoopEnd end = run(s0, settings, recorder, &out.hull_fallback);
  recorder.finish(end);
  out.model = out.hull_fallback ? all_ : first();
  out.trajectory = std::move(recorder.trajectory);
  return out;
}

BodyRun simulate_body(const Mesh& mesh, const MassProperties& mp, const PhysicsProfile& profile,
                      const Platform& platform, ContactSet contacts, const SimSettings& settings) {
  return PlacedBody(mesh, mp, profile, platform, contacts).record(0, 0, settings);
}

}  // namespace atlas
