// The penalty contact law of Warp 1.0.2's eval_rigid_contacts (docs/protocol.md §2.4), for every contact
// candidate against the platform, summed into a force and a torque about the centre of mass.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/sim/scalar_part.h"
#include "engine/sim/sim_model.h"
#include "engine/sim/sim_state.h"

namespace atlas {

/// Per-trajectory memory that lets contact_forces skip candidates without changing its result.
/// It accumulates two bounds since the scratch was made: `lift`, on how far the model's pivot
/// point can have moved towards the platform, and `turn`, on how far the rotation can have moved
/// a point at unit distance from the pivot. A candidate at distance ρ from the pivot has then
/// moved at most lift + ρ turn (its "travel"). Balls of candidates remember the travel at which
/// their last measured clearance runs out; because the platform's signed distance is 1-Lipschitz
/// (and on a plane only the height counts), a ball skipped that way cannot be touching. Clusters
/// with a touching candidate are kept on a list and measured every step instead.
/// Any sequence of states may be passed; one scratch per trajectory and thread.
struct ContactScratch {
  std::vector<double> region_until, group_until, block_until, cluster_until;
  std::vector<int> touching;      ///< clusters with a candidate touching at the last step
  std::vector<char> is_touching;  ///< membership of `touching`, per cluster
  std::vector<int> block_of;      ///< the block of each cluster
  std::vector<int> group_of;      ///< the group of each block
  std::vector<int> region_of;     ///< the region of each group
  double lift = 0, turn = 0;
  bool started = false;
  Eigen::Vector3d last_pivot = Eigen::Vector3d::Zero();   ///< world pivot, or (height, 0, 0) on a plane
  Eigen::Vector3d last_normal = Eigen::Vector3d::Zero();  ///< the plane's normal in the body frame
  Eigen::Vector4d last_q = Eigen::Vector4d::Zero();
  bool record_touches = false;  ///< when set, contact_forces appends the columns it found touching
  std::vector<int> touched;     ///< candidate columns touching, in summation order, step after step

  /// Records the new pose (centre of mass `x`, rotation `R` from xyzw quaternion `q`) and
  /// grows `lift` and `turn` by the largest change it can have made.
  template <class T>
  void advance(const SimModel<T>& m, const Eigen::Vector3d& x, const Eigen::Vector4d& q, const Eigen::Matrix3d& R) {
    const bool plane = m.platform.kind == Platform::Kind::kPlane;
    // On a plane a candidate's height is n·(pivot) + (Rᵀn)·(c - pivot): only the pivot's height
    // and the body-frame normal matter. Elsewhere the point itself moves by |Δpivot| + chord ρ.
    const Eigen::Vector3d u = R.transpose() * m.platform.normal;
    const Eigen::Vector3d p = x + R * m.pivot;
    const Eigen::Vector3d pivot = plane ? Eigen::Vector3d((p - m.platform.point).dot(m.platform.normal), 0, 0) : p;
    if (!started) {
      started = true;
      region_until.assign(m.regions.size(), 0.0);
      group_until.assign(m.groups.size(), 0.0);
      block_until.assign(m.blocks.size(), 0.0);
      cluster_until.assign(m.clusters.size(), 0.0);
      touching.clear();
      is_touching.assign(m.clusters.size(), 0);
      block_of.assign(m.clusters.size(), 0);
      group_of.assign(m.blocks.size(), 0);
      region_of.assign(m.groups.size(), 0);
      for (size_t b = 0; b < m.blocks.size(); ++b)
        for (int k = m.blocks[b].begin; k < m.blocks[b].end; ++k)
          block_of[static_cast<size_t>(k)] = static_cast<int>(b);
      for (size_t g = 0; g < m.groups.size(); ++g)
        for (int b = m.groups[g].begin; b < m.groups[g].end; ++b)
          group_of[static_cast<size_t>(b)] = static_cast<int>(g);
      for (size_t r = 0; r < m.regions.size(); ++r)
        for (int g = m.regions[r].begin; g < m.regions[r].end; ++g)
          region_of[static_cast<size_t>(g)] = static_cast<int>(r);
    } else {
      double rotation;
      if (plane) {
        rotation = (u - last_normal).norm();
      } else {
        const Eigen::Quaterniond a(last_q(3), last_q(0), last_q(1), last_q(2)), b(q(3), q(0), q(1), q(2));
        rotation = 2.0 * (b * a.conjugate()).vec().norm() / std::max(1e-300, a.norm() * b.norm());
      }
      // A little extra for rounding in these bounds themselves.
      const double pad = 1e-15 * (1.0 + x.norm() + m.reach);
      lift += (pivot - last_pivot).norm() * (1.0 + 1e-9) + pad;
      turn += rotation * (1.0 + 1e-9) + 1e-15;
    }
    last_pivot = pivot;
    last_normal = u;
    last_q = q;
  }
};

/// Total contact force and torque (about the world centre of mass) on the body.
template <class T>
struct ContactWrench {
  Eigen::Matrix<T, 3, 1> force = Eigen::Matrix<T, 3, 1>::Zero();
  Eigen::Matrix<T, 3, 1> torque = Eigen::Matrix<T, 3, 1>::Zero();
  int active = 0;        ///< candidates in contact this step
  double max_depth = 0;  ///< deepest penetration below the platform, m
};

/// Where a body-frame candidate `c` (about the centre of mass) is against the platform: the
/// contact point (moved inwards by the thickness, Warp's bx_a), the outward normal there, and the
/// signed distance d of the moved point (touching when d < 0).
template <class T>
struct ContactPoint {
  Eigen::Matrix<T, 3, 1> point;
  Eigen::Matrix<T, 3, 1> n;
  T d;
};

/// The contact geometry at world point `p` of the body (before the thickness shift).
template <class T>
ContactPoint<T> contact_at(const Platform& platform, double thickness, const Eigen::Matrix<T, 3, 1>& p) {
  const Eigen::Matrix<T, 3, 1> n = platform.normal_at(p);
  const Eigen::Matrix<T, 3, 1> pc = p - T(thickness) * n;
  return ContactPoint<T>{pc, n, platform.signed_distance(pc)};
}

/// The contact geometry of candidate `c` for a body at `x_com` rotated by `R`.
template <class T>
ContactPoint<T> contact_point(const Platform& platform, double thickness, const Eigen::Matrix<T, 3, 1>& x_com,
                              const Eigen::Matrix<T, 3, 3>& R, const Eigen::Matrix<T, 3, 1>& c) {
  return contact_at<T>(platform, thickness, Eigen::Matrix<T, 3, 1>(x_com + R * c));
}

/// Warp's contact law for one touching point with velocity `vel`, normal `n` and depth d < 0: the
/// penalty force n (ke |d| + kd max(-v_n, 0)) and the friction -unit(v_t) min(kf |v_t|, mu normal).
template <class T>
Eigen::Matrix<T, 3, 1> contact_force(const ContactMaterial& mat, const Eigen::Matrix<T, 3, 1>& vel,
                                     const Eigen::Matrix<T, 3, 1>& n, const T& d) {
  using Vec3 = Eigen::Matrix<T, 3, 1>;
  const T vn = vel.dot(n);
  const Vec3 vt = vel - vn * n;
  const T normal = T(mat.ke) * (-d) + (vn < T(0) ? T(mat.kd) * (-vn) : T(0));
  Vec3 f = normal * n;
  const T vt_len = vt.norm();
  if (vt_len > T(0)) {
    const T ft = T(mat.kf) * vt_len < T(mat.mu) * normal ? T(mat.kf) * vt_len : T(mat.mu) * normal;
    f -= (ft / vt_len) * vt;
  }
  return f;
}

/// Adds one touching contact's force (contact_force at the point's velocity v + w x r) and its
/// torque r x f about the centre of mass, r = contact point - x_com.
template <class T>
void add_contact_force(const ContactMaterial& mat, const Eigen::Matrix<T, 3, 1>& x_com, const Eigen::Matrix<T, 3, 1>& v,
                       const Eigen::Matrix<T, 3, 1>& w, const ContactPoint<T>& t, ContactWrench<T>& out) {
  using Vec3 = Eigen::Matrix<T, 3, 1>;
  const Vec3 r = t.point - x_com;
  const Vec3 vel = v + w.cross(r);
  const Vec3 f = contact_force(mat, vel, t.n, t.d);
  out.force += f;
  out.torque += r.cross(f);
  ++out.active;
  out.max_depth = std::max(out.max_depth, -scalar_part(t.d));
}

/// Evaluates the contact law for state `s`, from the start-of-step pose and velocities. With a
/// `scratch` carried along one trajectory, candidates that provably cannot have reached the
/// platform since they were last measured are skipped (see ContactScratch); the result is the same.
template <class T>
ContactWrench<T> contact_forces(const SimModel<T>& m, const SimState<T>& s, ContactScratch* scratch = nullptr) {
  ContactWrench<T> out;
  const Eigen::Matrix<T, 3, 3> R = s.q.toRotationMatrix();
  const Eigen::Matrix3d Rd = R.unaryExpr([](const T& x) { return scalar_part(x); });
  const Eigen::Vector3d xd = s.x_com.unaryExpr([](const T& x) { return scalar_part(x); });
  // Touching contacts in the order found, and (mesh vertex, slot, column) to sum them by vertex.
  thread_local std::vector<ContactPoint<T>> found;  // reused: no allocation per step
  thread_local std::vector<std::array<int, 3>> order;
  found.clear();
  order.clear();
  if (scratch) scratch->advance(m, xd, s.q.coeffs().unaryExpr([](const T& x) { return scalar_part(x); }), Rd);
  // On a plane a candidate's height is one dot product with the body-frame normal; a candidate
  // clearly above the plane (by more than any rounding: `slack`) is settled without the full formula.
  const bool plane = m.platform.kind == Platform::Kind::kPlane;
  const Eigen::Vector3d normal_body = Rd.transpose() * m.platform.normal;
  const double height0 = (xd - m.platform.point).dot(m.platform.normal) - m.thickness;
  const double slack = 1e-12 * (1.0 + xd.norm() + m.reach);
  // A ball is skipped when its centre is more than its radius (plus the thickness) above the
  // platform; the slack keeps rounding from ever skipping a ball that touches.
  auto measured_clearance = [&](const ContactCluster& b) {
    const double above = plane ? height0 + normal_body.dot(b.center)
                               : m.platform.signed_distance(Eigen::Vector3d(xd + Rd * b.center)) - m.thickness;
    return above - b.radius - slack;
  };
  constexpr double kNever = std::numeric_limits<double>::infinity();
  // Measures every candidate of `cl`, records the touching ones, and returns the least clearance
  // left among them (0 when one touches). On a plane the heights come first, in one pass without
  // branches over the coordinates stored apart; only candidates within the slack of the plane
  // take the full formula.
  auto measure_cluster = [&](const ContactCluster& cl) {
    const int n = cl.end - cl.begin;
    double height[kContactClusterSize];
    if (plane) {
      const double* const X = m.contact_xyz.col(0).data() + cl.begin;
      const double* const Y = m.contact_xyz.col(1).data() + cl.begin;
      const double* const Z = m.contact_xyz.col(2).data() + cl.begin;
      for (int j = 0; j < n; ++j)
        height[j] = height0 + normal_body.x() * X[j] + normal_body.y() * Y[j] + normal_body.z() * Z[j];
    }
    double least = kNever;
    for (int j = 0; j < n; ++j) {
      if (plane && height[j] > slack) {
        least = std::min(least, height[j] - slack);
        continue;
      }
      const int i = cl.begin + j;
      const ContactPoint<T> cp = contact_point<T>(m.platform, m.thickness, s.x_com, R, m.contact_points.col(i));
      if (cp.d < T(0)) {
        order.push_back({m.contact_vertex[static_cast<size_t>(i)], static_cast<int>(found.size()), i});
        found.push_back(cp);
        least = 0;
      } else {
        // The thickness shift moves the point by exactly the thickness, and the signed distance
        // is 1-Lipschitz, so d is a true lower bound on the distance still to travel.
        least = std::min(least, std::max(0.0, scalar_part(cp.d) - slack));
      }
    }
    return least;
  };
  if (!scratch) {
    for (const ContactCluster& region : m.regions) {
      if (measured_clearance(region) > 0) continue;
      for (int g = region.begin; g < region.end; ++g) {
        const ContactCluster& group = m.groups[static_cast<size_t>(g)];
        if (measured_clearance(group) > 0) continue;
        for (int b = group.begin; b < group.end; ++b) {
          const ContactCluster& block = m.blocks[static_cast<size_t>(b)];
          if (measured_clearance(block) > 0) continue;
          for (int k = block.begin; k < block.end; ++k) {
            const ContactCluster& cl = m.clusters[static_cast<size_t>(k)];
            if (measured_clearance(cl) <= 0) measure_cluster(cl);
          }
        }
      }
    }
  } else {
    // With a scratch, the clusters that touched at the last step are measured first. One whose
    // candidates all stand clear now leaves the list, and its clearance joins its block's and
    // group's memory (valid: their points lie no nearer the pivot, so their travel grows at least
    // as fast). A block's, group's or region's memory covers only its other clusters, so a group with a
    // foot on the ground is not searched again until one of those could arrive.
    ContactScratch& sc = *scratch;
    const double lift = sc.lift, turn = sc.turn;
    auto moved = [&](const ContactCluster& b) { return lift + b.pivot_reach * turn; };
    size_t kept = 0;
    for (size_t a = 0; a < sc.touching.size(); ++a) {
      const int k = sc.touching[a];
      const ContactCluster& cl = m.clusters[static_cast<size_t>(k)];
      const double least = measure_cluster(cl);
      if (least <= 0) {
        sc.touching[kept++] = k;
        continue;
      }
      sc.is_touching[static_cast<size_t>(k)] = 0;
      sc.cluster_until[static_cast<size_t>(k)] = moved(cl) + least;
      const size_t b = static_cast<size_t>(sc.block_of[static_cast<size_t>(k)]);
      const size_t g = static_cast<size_t>(sc.group_of[b]);
      const size_t r = static_cast<size_t>(sc.region_of[g]);
      sc.block_until[b] = std::min(sc.block_until[b], moved(m.blocks[b]) + least);
      sc.group_until[g] = std::min(sc.group_until[g], moved(m.groups[g]) + least);
      sc.region_until[r] = std::min(sc.region_until[r], moved(m.regions[r]) + least);
    }
    sc.touching.resize(kept);
    // Searches ball `ball` with memory `until` (its travel `now`); `inside` searches its children
    // and returns the least clearance left among them. Returns the clearance left to the ball.
    auto search = [&](const ContactCluster& ball, double& until, auto&& inside) {
      const double now = moved(ball);
      if (now < until) return until - now;
      double least = measured_clearance(ball);
      if (least <= 0) least = inside(ball);
      until = now + least;
      return least;
    };
    for (size_t r = 0; r < m.regions.size(); ++r) {
      search(m.regions[r], sc.region_until[r], [&](const ContactCluster& region) {
        double region_least = kNever;
        for (int gi = region.begin; gi < region.end; ++gi) {
          const size_t g = static_cast<size_t>(gi);
          const double left_group = search(m.groups[g], sc.group_until[g], [&](const ContactCluster& group) {
            double group_least = kNever;
            for (int b = group.begin; b < group.end; ++b) {
              const size_t bu = static_cast<size_t>(b);
              const double left = search(m.blocks[bu], sc.block_until[bu], [&](const ContactCluster& block) {
                double block_least = kNever;  // least clearance left among the block's clusters not touching
                for (int k = block.begin; k < block.end; ++k) {
                  const size_t ku = static_cast<size_t>(k);
                  if (sc.is_touching[ku]) continue;  // measured above
                  const ContactCluster& cl = m.clusters[ku];
                  const double now = moved(cl);
                  if (now < sc.cluster_until[ku]) {
                    block_least = std::min(block_least, sc.cluster_until[ku] - now);
                    continue;
                  }
                  double least = measured_clearance(cl);
                  if (least <= 0) least = measure_cluster(cl);
                  if (least <= 0) {
                    sc.is_touching[ku] = 1;
                    sc.touching.push_back(k);
                  } else {
                    sc.cluster_until[ku] = now + least;
                    block_least = std::min(block_least, least);
                  }
                }
                return block_least;
              });
              group_least = std::min(group_least, left);
            }
            return group_least;
          });
          region_least = std::min(region_least, left_group);
        }
        return region_least;
      });
    }
  }
  std::sort(order.begin(), order.end(),
            [](const std::array<int, 3>& a, const std::array<int, 3>& b) { return a[0] < b[0]; });
  for (const std::array<int, 3>& o : order) {
    add_contact_force(m.material, s.x_com, s.v, s.w, found[static_cast<size_t>(o[1])], out);
    if (scratch && scratch->record_touches) scratch->touched.push_back(o[2]);
  }
  return out;
}

}  // namespace atlas
