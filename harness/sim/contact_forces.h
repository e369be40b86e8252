// The penalty contact law of Warp 1.0.2's eval_rigid_contacts (SPEC §2), for every contact
// candidate against the platform, summed into a force and a torque about the centre of mass.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/scalar_part.h"
#include "sim/sim_model.h"
#include "sim/sim_state.h"

namespace atlas {

/// Total contact force and torque (about the world centre of mass) on the body.
template <class T>
struct ContactWrench {
  Eigen::Matrix<T, 3, 1> force = Eigen::Matrix<T, 3, 1>::Zero();
  Eigen::Matrix<T, 3, 1> torque = Eigen::Matrix<T, 3, 1>::Zero();
  int active = 0;          ///< candidates in contact this step
  double max_depth = 0;    ///< deepest penetration below the platform, m
};

/// Evaluates the contact law for state `s`, from the start-of-step pose and velocities.
template <class T>
ContactWrench<T> contact_forces(const SimModel<T>& m, const SimState<T>& s) {
  using Vec3 = Eigen::Matrix<T, 3, 1>;
  struct Touch {
    int vertex;
    Vec3 point;  // contact point, moved inwards by the thickness
    Vec3 n;
    T d;
  };
  ContactWrench<T> out;
  const Eigen::Matrix<T, 3, 3> R = s.q.toRotationMatrix();
  const Eigen::Matrix3d Rd = R.unaryExpr([](const T& x) { return scalar_part(x); });
  const Eigen::Vector3d xd = s.x_com.unaryExpr([](const T& x) { return scalar_part(x); });
  std::vector<Touch> touches;
  // A ball is skipped when its centre is more than its radius (plus the thickness) above the
  // platform; the slack keeps rounding from ever skipping a ball that touches.
  auto clear_of_platform = [&](const ContactCluster& b) {
    const Eigen::Vector3d c = xd + Rd * b.center;
    return m.platform.signed_distance(c) - m.thickness - b.radius >= 1e-12 * (1.0 + c.norm());
  };
  for (const ContactCluster& group : m.groups) {
    if (clear_of_platform(group)) continue;
    for (int k = group.begin; k < group.end; ++k) {
    const ContactCluster& cl = m.clusters[static_cast<size_t>(k)];
    if (clear_of_platform(cl)) continue;
    for (int i = cl.begin; i < cl.end; ++i) {
      const Vec3 p = s.x_com + R * m.contact_points.col(i);
      const Vec3 n = m.platform.normal_at(p);
      // The body's shape thickness moves its contact point inwards along the normal (Warp's bx_a).
      const Vec3 pc = p - T(m.thickness) * n;
      const T d = m.platform.signed_distance(pc);
      if (d < T(0)) touches.push_back(Touch{m.contact_vertex[static_cast<size_t>(i)], pc, n, d});
    }
    }
  }
  std::sort(touches.begin(), touches.end(), [](const Touch& a, const Touch& b) { return a.vertex < b.vertex; });
  const ContactMaterial& mat = m.material;
  for (const Touch& t : touches) {
    const Vec3 r = t.point - s.x_com;
    const Vec3 vel = s.v + s.w.cross(r);
    const T vn = vel.dot(t.n);
    const Vec3 vt = vel - vn * t.n;
    const T normal = T(mat.ke) * (-t.d) + (vn < T(0) ? T(mat.kd) * (-vn) : T(0));
    Vec3 f = normal * t.n;
    const T vt_len = vt.norm();
    if (vt_len > T(0)) {
      const T ft = T(mat.kf) * vt_len < T(mat.mu) * normal ? T(mat.kf) * vt_len : T(mat.mu) * normal;
      f -= (ft / vt_len) * vt;
    }
    out.force += f;
    out.torque += r.cross(f);
    ++out.active;
    out.max_depth = std::max(out.max_depth, -scalar_part(t.d));
  }
  return out;
}

}  // namespace atlas
