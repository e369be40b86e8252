#include "metrics/mujoco_dso.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <vector>

#ifdef ATLAS_WITH_MUJOCO
#include <mujoco/mujoco.h>
#endif

namespace atlas {

bool mujoco_available() {
#ifdef ATLAS_WITH_MUJOCO
  return true;
#else
  return false;
#endif
}

std::string mujoco_version() {
#ifdef ATLAS_WITH_MUJOCO
  return mj_versionString();
#else
  return "none";
#endif
}

std::string dso_model_xml(const Mesh& mesh) {
  // Weld: referenced vertices, keyed by their coordinates rounded to 8 decimals; the first
  // occurrence of a key keeps its position, and keys are taken in sorted order (numpy's unique).
  std::vector<char> used(static_cast<size_t>(mesh.V.rows()), 0);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) used[static_cast<size_t>(mesh.F(f, k))] = 1;
  std::map<std::array<double, 3>, int> first;  // rounded key -> first vertex with it
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) {
    if (!used[static_cast<size_t>(i)]) continue;
    std::array<double, 3> key;
    for (int k = 0; k < 3; ++k) key[k] = std::nearbyint(mesh.V(i, k) * 1e8) / 1e8;
    first.emplace(key, static_cast<int>(i));
  }
  if (first.empty()) throw std::runtime_error(mesh.source + ": DSO protocol: no referenced vertices");
  std::vector<int> new_index(static_cast<size_t>(mesh.V.rows()), -1);
  Eigen::MatrixX3d W(static_cast<Eigen::Index>(first.size()), 3);
  {
    Eigen::Index n = 0;
    std::map<std::array<double, 3>, int> slot;
    for (const auto& [key, i] : first) {
      W.row(n) = mesh.V.row(i);
      slot[key] = static_cast<int>(n++);
    }
    for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) {
      if (!used[static_cast<size_t>(i)]) continue;
      std::array<double, 3> key;
      for (int k = 0; k < 3; ++k) key[k] = std::nearbyint(mesh.V(i, k) * 1e8) / 1e8;
      new_index[static_cast<size_t>(i)] = slot.at(key);
    }
  }
  // Normalise as DSO: centre on the mean, largest |coordinate| to 0.5, lowest vertex to z = 0.
  W.rowwise() -= W.colwise().mean();
  const double extent = W.cwiseAbs().maxCoeff();
  if (extent > 0) W *= 0.5 / extent;
  W.col(2).array() += -W.col(2).minCoeff();
  std::string verts, faces;
  char buf[128];
  for (Eigen::Index i = 0; i < W.rows(); ++i) {
    std::snprintf(buf, sizeof buf, "%s%.6f %.6f %.6f", i ? "  " : "", W(i, 0), W(i, 1), W(i, 2));
    verts += buf;
  }
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    std::snprintf(buf, sizeof buf, "%s%d %d %d", f ? "  " : "", new_index[static_cast<size_t>(mesh.F(f, 0))],
                  new_index[static_cast<size_t>(mesh.F(f, 1))], new_index[static_cast<size_t>(mesh.F(f, 2))]);
    faces += buf;
  }
  return "<mujoco model=\"dso_stability\">\n"
         "  <asset><mesh name=\"m\" scale=\"1 1 1\" vertex=\"" +
         verts + "\" face=\"" + faces +
         "\"/></asset>\n"
         "  <worldbody>\n"
         "    <geom name=\"ground\" type=\"plane\" pos=\"0 0 0\" size=\"0 0 1\"/>\n"
         "    <body name=\"obj\" pos=\"0 0 0\"><joint type=\"free\"/><geom type=\"mesh\" mesh=\"m\"/></body>\n"
         "  </worldbody>\n"
         "</mujoco>\n";
}

DsoResult dso_protocol_mujoco(const Mesh& mesh, const DsoSettings& settings) {
#ifdef ATLAS_WITH_MUJOCO
  const std::string xml = dso_model_xml(mesh);
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  if (mj_addBufferVFS(&vfs, "dso.xml", xml.data(), static_cast<int>(xml.size())) != 0) {
    mj_deleteVFS(&vfs);
    throw std::runtime_error(mesh.source + ": DSO protocol: MuJoCo could not take the model into its VFS");
  }
  char error[1000] = "";
  mjModel* m = mj_loadXML("dso.xml", &vfs, error, sizeof error);
  mj_deleteVFS(&vfs);
  if (m == nullptr) throw std::runtime_error(mesh.source + ": DSO protocol: MuJoCo: " + error);
  m->opt.timestep = settings.dt;
  mjData* d = mj_makeData(m);
  while (d->time < settings.T) mj_step(m, d);
  std::array<double, 4> q;  // w x y z
  bool finite = true;
  for (int k = 0; k < m->nq; ++k) finite = finite && std::isfinite(d->qpos[k]);
  for (int k = 0; k < 4; ++k) q[k] = d->qpos[3 + k];
  mj_deleteData(d);
  mj_deleteModel(m);
  if (!finite) throw std::runtime_error(mesh.source + ": DSO protocol: MuJoCo's state became non-finite");
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& c : q) c /= norm;
  DsoResult r;
  r.angle_deg = 2.0 * std::acos(std::clamp(q[0], -1.0, 1.0)) * 180.0 / M_PI;
  const double up_z = 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]);
  r.tilt_deg = std::acos(std::clamp(up_z, -1.0, 1.0)) * 180.0 / M_PI;
  r.unstable = r.angle_deg > settings.threshold_deg;
  r.dt = settings.dt;  // MuJoCo steps the protocol at its own step
  return r;
#else
  (void)settings;
  throw std::runtime_error(mesh.source +
                           ": DSO protocol: this build has no MuJoCo (run scripts/setup.sh, then "
                           "scripts/build.sh), or pass --dso-engine native");
#endif
}

}  // namespace atlas
