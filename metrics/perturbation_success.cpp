#include "metrics/perturbation_success.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>

#include "mesh/convex_hull.h"
#include "parallel/task_pool.h"
#include "random/counter_rng.h"
#include "metrics/tilt.h"
#include "sim/build_sim_model.h"
#include "sim/place_on_platform.h"
#include "sim/simulate_body.h"
#include "sim/step_loop.h"

namespace atlas {
namespace {

// Rest test for early exit: speeds below these for a whole window of samples, after settling.
constexpr double kRestSpeed = 1e-5;     // m/s at the centre of mass, and rad/s
constexpr int kRestSamples = 10;        // 0.2 s at the default 0.02 s sampling
constexpr double kEarliestRest = 0.5;   // s

}  // namespace

TrialTilt trial_tilt(const std::string& mesh_id, double phi_max, int trial, uint64_t seed) {
  uint64_t bits = 0;
  std::memcpy(&bits, &phi_max, sizeof bits);
  uint64_t key = splitmix64(fnv1a(mesh_id) ^ splitmix64(seed));
  key = splitmix64(key ^ bits);
  key = splitmix64(key ^ static_cast<uint64_t>(trial));
  const uint64_t a = splitmix64(key), b = splitmix64(a);
  return TrialTilt{phi_max * (2.0 * unit_interval(a) - 1.0), phi_max * (2.0 * unit_interval(b) - 1.0)};
}

struct PerturbationBody::Impl {
  Platform platform;
  bool use_hull = true;         // the plane's shortcut applies
  SimModel<double> hull_model;  // candidates near the hull (the plane's shortcut)
  SimModel<double> all_model;   // every vertex, for trials that sink deeper than the band, and spheres
  Eigen::Matrix3Xd top_points;  // hull vertices relative to the COM: the top is always one of them
  Eigen::Matrix3Xd all_points;  // every vertex relative to the COM: a sphere can touch any of them
  double band = 0;
};

PerturbationBody::PerturbationBody(const Mesh& upright, const MassProperties& mp, const PhysicsProfile& profile,
                                   const Platform& platform)
    : impl_(std::make_unique<Impl>()) {
  impl_->platform = platform;
  impl_->use_hull = platform.hull_contacts_suffice();
  impl_->band = default_hull_band(upright);
  if (impl_->use_hull)
    impl_->hull_model = build_sim_model(upright, mp, profile, platform, ContactSet::kHull, impl_->band);
  impl_->all_model = build_sim_model(upright, mp, profile, platform, ContactSet::kAll, impl_->band);
  impl_->all_points = (upright.V.rowwise() - mp.com.transpose()).transpose();
  std::vector<int> hull;
  try {
    hull = convex_hull(upright.V).vertices;
  } catch (const std::runtime_error&) {
    hull.resize(static_cast<size_t>(upright.V.rows()));
    for (size_t i = 0; i < hull.size(); ++i) hull[i] = static_cast<int>(i);
  }
  impl_->top_points.resize(3, static_cast<Eigen::Index>(hull.size()));
  for (size_t i = 0; i < hull.size(); ++i)
    impl_->top_points.col(static_cast<Eigen::Index>(i)) = upright.V.row(hull[i]).transpose() - mp.com;
}

PerturbationBody::~PerturbationBody() = default;

const char* PerturbationBody::contacts() const { return impl_->use_hull ? "hull" : "all"; }

TrialResult PerturbationBody::run_trial(double phi_x, double phi_y, const PerturbationSettings& st) const {
  const Platform& platform = impl_->platform;
  const Eigen::Quaterniond q0 = platform_alignment(platform) *
                                Eigen::Quaterniond(Eigen::AngleAxisd(phi_y, Eigen::Vector3d::UnitY())) *
                                Eigen::Quaterniond(Eigen::AngleAxisd(phi_x, Eigen::Vector3d::UnitX()));
  // The top: the largest height above the platform (a convex function of the point for a plane
  // or a sphere, so it is attained at a hull vertex).
  auto top = [&](const SimState<double>& s) {
    if (platform.kind == Platform::Kind::kPlane) {  // n·x + max_i (Rᵀn)·c_i: one dot product per point
      const Eigen::Vector3d u = s.q.toRotationMatrix().transpose() * platform.normal;
      return platform.signed_distance(s.x_com) + (u.transpose() * impl_->top_points).maxCoeff();
    }
    const Eigen::Matrix3Xd p = (s.q.toRotationMatrix() * impl_->top_points).colwise() + s.x_com;
    double h = -std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < p.cols(); ++i) h = std::max(h, platform.signed_distance(Eigen::Vector3d(p.col(i))));
    return h;
  };
  const Eigen::Matrix3d R0 = q0.toRotationMatrix();
  const Eigen::Vector3d x0 =
      resting_com(platform, R0 * (impl_->use_hull ? impl_->top_points : impl_->all_points));  // lowest point touching
  // The trial's observer: the top's deviation at every sample, the verdict, and the early exit.
  struct TrialObserver : StepObserver {
    const PerturbationSettings& st;
    const decltype(top)& top_of;
    const Eigen::Quaterniond& q0;
    double h0 = 0;  // the top's height at the tilted start
    TrialResult r;
    int resting = 0;
    TrialObserver(const PerturbationSettings& settings, const decltype(top)& t, const Eigen::Quaterniond& q)
        : st(settings), top_of(t), q0(q) {}
    void restart() {
      r = TrialResult{};
      r.initial_height = h0;
      r.success = true;
      resting = 0;
    }
    bool on_sample(long /*k*/, double t, const SimState<double>& s) {
      r.t_end = t;
      const double h = top_of(s);
      const double dev = std::abs(h - r.initial_height) / r.initial_height;
      r.worst_deviation = std::max(r.worst_deviation, dev);
      if (st.record_samples) r.samples.push_back({t, h, tilt_deg(q0, s.q)});
      if (!std::isfinite(dev) || dev > st.height_tolerance) {
        r.success = false;  // the verdict is decided: the top has left the band
        if (st.early_exit) return false;
      }
      resting = (s.v.norm() < kRestSpeed && s.w.norm() < kRestSpeed) ? resting + 1 : 0;
      return !(st.early_exit && r.success && resting >= kRestSamples && t >= kEarliestRest);
    }
  };
  SimState<double> s0;
  s0.q = q0;
  s0.x_com = x0;
  TrialObserver obs(st, top, q0);
  obs.h0 = top(s0);
  obs.restart();
  const SimModel<double>& first = impl_->use_hull ? impl_->hull_model : impl_->all_model;
  bool fell_back = false;
  const LoopEnd end = step_loop_with_fallback(
      first, [&]() -> const SimModel<double>& { return impl_->all_model; }, impl_->band, s0, st.sim, obs, &fell_back);
  TrialResult r = std::move(obs.r);
  if (end.diverged) {
    r.success = false;  // a state that stops being finite has left every band
    r.t_end = end.t;
  }
  r.stopped_early = end.stopped;
  r.final_tilt_deg = tilt_deg(q0, end.state.q);
  r.hull_fallback = fell_back;
  return r;
}

PerturbationResult perturbation_sweep(const PerturbationBody& body, const std::string& mesh_id,
                                      const PerturbationSettings& st) {
  const size_t n_phi = st.phi_max.size(), n = n_phi * static_cast<size_t>(st.trials);
  // Identical tilts (every trial at phi_max = 0, for one) are simulated once.
  std::vector<TrialTilt> tilts;
  std::vector<size_t> tilt_of(n);
  std::map<std::pair<double, double>, size_t> seen;
  for (size_t i = 0; i < n; ++i) {
    const double phi = st.phi_max[i / static_cast<size_t>(st.trials)];
    const TrialTilt t = trial_tilt(mesh_id, phi, static_cast<int>(i % static_cast<size_t>(st.trials)), st.seed);
    const auto [it, fresh] = seen.emplace(std::pair{t.phi_x + 0.0, t.phi_y + 0.0}, tilts.size());
    if (fresh) tilts.push_back(t);
    tilt_of[i] = it->second;
  }
  std::vector<char> tilt_success(tilts.size(), 0);
  parallel_for(tilts.size(), [&](size_t i) {
    tilt_success[i] = body.run_trial(tilts[i].phi_x, tilts[i].phi_y, st).success ? 1 : 0;
  });
  std::vector<char> success(n, 0);
  for (size_t i = 0; i < n; ++i) success[i] = tilt_success[tilt_of[i]];
  PerturbationResult out;
  out.phi_max = st.phi_max;
  out.trials = st.trials;
  out.seed = st.seed;
  for (size_t p = 0; p < n_phi; ++p) {
    int ok = 0;
    for (int t = 0; t < st.trials; ++t) ok += success[p * static_cast<size_t>(st.trials) + static_cast<size_t>(t)];
    out.success_rate.push_back(static_cast<double>(ok) / st.trials);
  }
  return out;
}

}  // namespace atlas
