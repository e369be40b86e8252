#include "engine/sim/placed_body.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <tuple>
#include <vector>

#include <Eigen/Eigenvalues>

#include "engine/mesh/convex_hull.h"
#include "engine/sim/no_verdict.h"
#include "engine/sim/place_on_platform.h"

namespace atlas {

double default_hull_band(const Mesh& mesh) {
  return 0.01 * (mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff()).norm();
}

PlacedBody::PlacedBody(const Mesh& upright, const MassProperties& mp, const PhysicsProfile& profile,
                       const Platform& platform, ContactSet contacts)
    : platform_(platform), stable_step_fallback_(profile.stable_step_fallback) {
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
  std::tie(sink_, contacts_) = settling();
  const double height = upright.V.col(2).maxCoeff() - upright.V.col(2).minCoeff();
  if (sink_ > kLargestSinkFraction * height) {
    char text[400];
    std::snprintf(
        text, sizeof text,
        "scale_error: the contact springs let this %.4g kg body sink %.3g m at rest, more than half its %.3g m "
        "height (ke = %g N/m per contact is set for objects about 1 m tall), so no simulated verdict would mean "
        "anything; scale it with --extent 1",
        mp.mass, sink_, height, profile.material.ke);
    throw ScaleError(upright.source + ": " + text);
  }
}

SimState<double> PlacedBody::start(double phi_x, double phi_y) const {
  SimState<double> s;
  s.q = platform_alignment(platform_) * Eigen::Quaterniond(Eigen::AngleAxisd(phi_y, Eigen::Vector3d::UnitY())) *
        Eigen::Quaterniond(Eigen::AngleAxisd(phi_x, Eigen::Vector3d::UnitX()));
  // On a plane the lowest point is a hull vertex; a sphere can touch any vertex.
  const Eigen::Matrix3d R = s.q.toRotationMatrix();
  s.x_com = resting_com(platform_, R * (platform_.hull_contacts_suffice() ? top_points_ : all_points_));
  // Lifted by the contact's thickness, so the start presses no spring: a start inside the shell
  // would push a light body off the ground with energy the run never had.
  const Eigen::Vector3d n = platform_.kind == Platform::Kind::kPlane ? platform_.normal : Eigen::Vector3d::UnitZ();
  s.x_com += all_.thickness * n;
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

std::pair<double, int> PlacedBody::settling() const {
  const SimState<double> s = start(0, 0);
  const Eigen::Matrix3Xd p = (s.q.toRotationMatrix() * all_points_).colwise() + s.x_com;
  std::vector<double> z(static_cast<size_t>(p.cols()));
  for (Eigen::Index i = 0; i < p.cols(); ++i)
    z[static_cast<size_t>(i)] = platform_.signed_distance(Eigen::Vector3d(p.col(i)));
  std::sort(z.begin(), z.end());
  const Eigen::Vector3d n = platform_.kind == Platform::Kind::kPlane ? platform_.normal : Eigen::Vector3d::UnitZ();
  const double load = all_.mass * std::abs(all_.gravity.dot(n)) / all_.material.ke;  // Σ depths the springs need
  // With the k lowest vertices pressed in, k (δ + thickness) - Σ_{i<k} z_i = load; the answer is
  // the k whose δ puts exactly those k below the surface.
  double sum = 0, depth = 0;
  size_t k = 1;
  for (; k <= z.size(); ++k) {
    sum += z[k - 1];
    depth = (load + sum) / double(k);  // δ + thickness
    if (k == z.size() || depth <= z[k]) break;
  }
  return {std::max(depth - all_.thickness, 0.0), static_cast<int>(std::min(k, z.size()))};
}

double PlacedBody::settled_sink() const { return sink_; }

int PlacedBody::settled_contacts() const { return contacts_; }

double PlacedBody::stable_dt(double sample_dt, double cap) const {
  // A contact at distance r from the centre of mass moves the body like a mass I_min / r^2 when it
  // turns it, so the lighter of that and m is the mass each bound must hold for.
  const double n = std::max(1, settled_contacts());
  const double i_min = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(all_.inertia_body).eigenvalues().minCoeff();
  const double m = all_.reach > 0 ? std::min(all_.mass, i_min / (all_.reach * all_.reach)) : all_.mass;
  const double damping = std::max(all_.material.kd, all_.material.kf);
  double dt = std::min(cap, sample_dt);
  if (damping > 0) dt = std::min(dt, m / (damping * n));
  if (all_.material.ke > 0) dt = std::min(dt, 1.0 / std::sqrt(all_.material.ke * n / m));
  return sample_dt / std::ceil(sample_dt / dt * (1 - 1e-12));
}

SimSettings PlacedBody::resolved(SimSettings settings) const {
  if (settings.dt == 0) settings.dt = stable_dt(settings.sample_dt, 1e-3);
  return settings;
}

double PlacedBody::fallback_dt(const SimSettings& settings) const {
  if (!stable_step_fallback_ || settings.dt <= 0) return 0;
  const double dt = stable_dt(settings.sample_dt, settings.dt);
  return dt < settings.dt && dt >= kSmallestFallbackStep ? dt : 0;
}

BodyRun PlacedBody::record(double phi_x, double phi_y, const SimSettings& settings) const {
  const SimState<double> s0 = start(phi_x, phi_y);
  TrajectoryRecorder recorder(s0, settings);
  BodyRun out;
  out.dt = settings.dt;
  const LoopEnd end = run(s0, settings, recorder, &out.hull_fallback);
  if (end.unstable && fallback_dt(settings) > 0) {
    SimSettings stable = settings;
    stable.dt = fallback_dt(settings);
    out = record(phi_x, phi_y, stable);  // stable by the bound: it has no fallback of its own
    out.stable_step_fallback = true;
    return out;
  }
  if (end.unstable)
    throw IntegrationUnstable(integration_unstable_message(all_.mass, all_.height, settings.dt, end,
                                                           stable_dt(settings.sample_dt, settings.sample_dt)));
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
