#include "methods/atlas3d/step_vjp.h"

#include <cmath>

#include "engine/sim/contact_forces.h"

namespace atlas {

Eigen::Vector4d rotation_vjp(const Eigen::Quaterniond& q, const Eigen::Matrix3d& G) {
  // R = I + 2 (pairs of coefficients); each entry's derivative read off Eigen's formula.
  const double x = q.x(), y = q.y(), z = q.z(), w = q.w();
  Eigen::Vector4d g;
  g[0] = 2 * y * (G(0, 1) + G(1, 0)) + 2 * z * (G(0, 2) + G(2, 0)) - 4 * x * (G(1, 1) + G(2, 2)) +
         2 * w * (G(2, 1) - G(1, 2));
  g[1] = 2 * x * (G(0, 1) + G(1, 0)) + 2 * z * (G(1, 2) + G(2, 1)) - 4 * y * (G(0, 0) + G(2, 2)) +
         2 * w * (G(0, 2) - G(2, 0));
  g[2] = 2 * x * (G(0, 2) + G(2, 0)) + 2 * y * (G(1, 2) + G(2, 1)) - 4 * z * (G(0, 0) + G(1, 1)) +
         2 * w * (G(1, 0) - G(0, 1));
  g[3] = 2 * x * (G(2, 1) - G(1, 2)) + 2 * y * (G(0, 2) - G(2, 0)) + 2 * z * (G(1, 0) - G(0, 1));
  return g;
}

ContactLawVjp contact_law_vjp(const ContactMaterial& mat, const Eigen::Vector3d& vel, const Eigen::Vector3d& n,
                              double d, const Eigen::Vector3d& g_f) {
  // Forward, as contact_force takes it.
  const double vn = vel.dot(n);
  const Eigen::Vector3d vt = vel - vn * n;
  const double normal = mat.ke * (-d) + (vn < 0 ? mat.kd * (-vn) : 0.0);
  const double vt_len = vt.norm();
  ContactLawVjp out;
  out.f = contact_force(mat, vel, n, d);
  // f = normal n - (ft / |vt|) vt
  double g_normal = g_f.dot(n);
  out.g_n = normal * g_f;
  Eigen::Vector3d g_vt = Eigen::Vector3d::Zero();
  if (vt_len > 0) {
    const bool sticking = mat.kf * vt_len < mat.mu * normal;
    const double ft = sticking ? mat.kf * vt_len : mat.mu * normal;
    const double s = ft / vt_len;
    g_vt = -s * g_f;
    const double g_s = -g_f.dot(vt);
    const double g_ft = g_s / vt_len;
    double g_len = -g_s * ft / (vt_len * vt_len);
    if (sticking)
      g_len += mat.kf * g_ft;
    else
      g_normal += mat.mu * g_ft;
    g_vt += (g_len / vt_len) * vt;
  }
  // normal = ke (-d) + kd max(-vn, 0)
  out.g_d = -mat.ke * g_normal;
  double g_vn = vn < 0 ? -mat.kd * g_normal : 0.0;
  // vt = vel - vn n, vn = vel . n
  out.g_vel = g_vt;
  g_vn -= g_vt.dot(n);
  out.g_n -= vn * g_vt;
  out.g_vel += g_vn * n;
  out.g_n += g_vn * vel;
  return out;
}

AngularVjp angular_step_vjp(const Eigen::Matrix3d& I, const Eigen::Matrix3d& I_inv, double angular_damping,
                            const Eigen::Vector3d& torque, double dt, const Eigen::Quaterniond& q,
                            const Eigen::Vector3d& w, const Eigen::Vector4d& g_q1, const Eigen::Vector3d& g_w1,
                            bool through_inertia) {
  // Forward, as integrate_angular takes it.
  const double h = dt;
  const Eigen::Matrix3d R = q.toRotationMatrix();
  const Eigen::Vector3d wb = R.transpose() * w;
  const Eigen::Vector3d Iwb = I * wb;
  const Eigen::Vector3d tb = R.transpose() * torque - wb.cross(Iwb);
  const Eigen::Vector3d u = wb + h * (I_inv * tb);
  const Eigen::Vector3d w1 = R * u;
  const Eigen::Quaterniond dq = Eigen::Quaterniond(0, w1.x(), w1.y(), w1.z()) * q;
  const Eigen::Vector4d q1 = q.coeffs() + (0.5 * h) * dq.coeffs();
  const double norm = q1.norm();
  // Backward.
  AngularVjp out;
  // w_out = w1 (1 - c h); q_out = q1 / |q1|
  Eigen::Vector3d g_w1_total = (1.0 - angular_damping * h) * g_w1;
  const Eigen::Vector4d qn = q1 / norm;
  const Eigen::Vector4d g_q1_raw = (g_q1 - qn * qn.dot(g_q1)) / norm;
  // q1 = q + (h / 2) (0, w1) q
  out.g_q = g_q1_raw;
  const Eigen::Vector4d g_dq = (0.5 * h) * g_q1_raw;
  const Eigen::Vector3d gp_v = g_dq.head<3>(), qv = q.vec();
  const double gp_w = g_dq[3];
  g_w1_total += -gp_w * qv + q.w() * gp_v + qv.cross(gp_v);
  out.g_q.head<3>() += -gp_w * w1 + gp_v.cross(w1);
  out.g_q[3] += gp_v.dot(w1);
  // w1 = R u, u = wb + h I^-1 tb
  Eigen::Matrix3d& G = out.g_R;
  G = g_w1_total * u.transpose();
  const Eigen::Vector3d g_u = R.transpose() * g_w1_total;
  Eigen::Vector3d g_wb = g_u;
  const Eigen::Vector3d g_tb = h * (I_inv.transpose() * g_u);
  // tb = R^T torque - wb x (I wb)
  out.g_torque = R * g_tb;
  G += torque * g_tb.transpose();
  const Eigen::Vector3d g_c = -g_tb;
  g_wb += Iwb.cross(g_c);
  const Eigen::Vector3d g_Iwb = g_c.cross(wb);
  g_wb += I.transpose() * g_Iwb;
  // wb = R^T w
  out.g_w = R * g_wb;
  G += w * g_wb.transpose();
  if (through_inertia) {
    const Eigen::Matrix3d g_inv = h * g_u * tb.transpose();
    out.g_inertia = g_Iwb * wb.transpose() - I_inv.transpose() * g_inv * I_inv.transpose();
  }
  return out;
}

}  // namespace atlas
