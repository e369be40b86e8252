#include "methods/make_it_stand/make_it_stand_method.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <map>
#include <stdexcept>
#include <tuple>

#include "engine/io/number_text.h"
#include "engine/mesh/convention_mass_properties.h"
#include "engine/mesh/solid_voxels.h"
#include "engine/sim/physics_profile.h"
#include "methods/config_reader.h"
#include "methods/config_writer.h"
#include "metrics/placed_verdict.h"
#include "metrics/static_stability.h"

namespace atlas {
namespace {

// Signed distance from p to the convex polygon P (counter-clockwise): positive inside.
double inside_distance(const std::vector<Eigen::Vector2d>& P, const Eigen::Vector2d& p) {
  if (P.size() < 3) return -1e300;
  double d = 1e300;
  bool outside = false;
  double nearest = 1e300;
  for (size_t k = 0; k < P.size(); ++k) {
    const Eigen::Vector2d a = P[k], b = P[(k + 1) % P.size()], e = b - a;
    const double side = (e.x() * (p - a).y() - e.y() * (p - a).x()) / e.norm();
    d = std::min(d, side);
    outside = outside || side < 0;
    const double t = std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
    nearest = std::min(nearest, (a + t * e - p).norm());
  }
  return outside ? -nearest : d;
}

// The area centroid of the convex polygon P.
Eigen::Vector2d polygon_centroid(const std::vector<Eigen::Vector2d>& P) {
  double area = 0;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (size_t k = 0; k < P.size(); ++k) {
    const Eigen::Vector2d a = P[k], b = P[(k + 1) % P.size()];
    const double cross = a.x() * b.y() - b.x() * a.y();
    area += cross / 2;
    c += (a + b) * cross / 6;
  }
  return area != 0 ? Eigen::Vector2d(c / area) : P.front();
}

}  // namespace

namespace {

/// Every key of the config, once (ConfigReader reads them, ConfigWriter writes them back).
template <class Fields>
void make_it_stand_fields(Fields& f, MakeItStandConfig& c) {
  f.text("profile", c.profile);
  f.integer("resolution", c.resolution, 4, 512);
  f.number("shell_fraction", c.shell_fraction, 0, 0.5);
  f.number("theta", c.theta, 0, 1.5);
  f.number("theta_step", c.theta_step, 1e-4, 1.5);
  f.number("theta_max", c.theta_max, 0, 1.5);
  f.number("support_tolerance", c.support_tolerance, 0, 0.5);
}

}  // namespace

MakeItStandConfig make_it_stand_config(const MethodConfig& config) {
  MakeItStandConfig c;
  ConfigReader r(config.values, config.source, "");
  make_it_stand_fields(r, c);
  r.finish();
  physics_profile(c.profile);
  if (c.theta_max < c.theta)
    throw std::invalid_argument(config.source + ": 'theta_max' (" + fixed_text(c.theta_max, 3) +
                                ") must be at least 'theta' (" + fixed_text(c.theta, 3) + ")");
  return c;
}

nlohmann::json MakeItStandMethod::resolved_config(const MethodConfig& config) const {
  MakeItStandConfig c = make_it_stand_config(config);
  ConfigWriter w;
  make_it_stand_fields(w, c);
  return w.json();
}

namespace {

/// Steps from each voxel of `g` to the nearest outside one (26-neighbourhood; 0 outside): how deep
/// inside the solid it lies, in voxels.
std::vector<int> depth_in_voxels(const SolidVoxels& g) {
  std::vector<int> steps(g.inside.size(), -1);
  std::deque<std::tuple<int, int, int>> frontier;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        if (!g.inside[g.at(i, j, k)]) {
          steps[g.at(i, j, k)] = 0;
          frontier.emplace_back(i, j, k);
        }
  while (!frontier.empty()) {
    const auto [i, j, k] = frontier.front();
    frontier.pop_front();
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int a = i + di, b = j + dj, e = k + dk;
          if (a < 0 || b < 0 || e < 0 || a >= g.nx || b >= g.ny || e >= g.nz || steps[g.at(a, b, e)] >= 0) continue;
          steps[g.at(a, b, e)] = steps[g.at(i, j, k)] + 1;
          frontier.emplace_back(a, b, e);
        }
  }
  return steps;
}

/// The voxels that may be carved (inside, deeper than `shell`) on the centre of mass's side of the
/// plane through `target` across `away`, farthest first.
std::vector<size_t> carving_order(const SolidVoxels& g, const std::vector<int>& depth, int shell,
                                  const Eigen::Vector2d& target, const Eigen::Vector2d& away) {
  std::vector<std::pair<double, size_t>> order;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const size_t v = g.at(i, j, k);
        if (!g.inside[v] || depth[v] <= shell) continue;
        const double score = (g.centre(i, j, k).head<2>() - target).dot(away);
        if (score > 0) order.push_back({-score, v});
      }
  std::sort(order.begin(), order.end());
  std::vector<size_t> out;
  out.reserve(order.size());
  for (const auto& [minus_score, v] : order) out.push_back(v);
  return out;
}

/// What carving left: the voxels emptied, the mass and first moment that remain, the margin.
struct Carving {
  std::vector<char> carved;
  size_t count = 0;
  double mass = 0;
  double margin = 0;
};

/// Empties the voxels of `order` one by one, updating the mass and its first moment, until the
/// toppling angle (`margin_of` the centre of mass) reaches theta or no mass would be left.
template <class MarginOf>
Carving carve(const SolidVoxels& g, const std::vector<size_t>& order, const MassProperties& mp, double voxel_mass,
              double theta, const MarginOf& margin_of) {
  Carving c;
  c.carved.assign(g.inside.size(), 0);
  c.mass = mp.mass;
  Eigen::Vector3d moment = mp.mass * mp.com;
  c.margin = margin_of(mp.com);
  for (const size_t v : order) {
    if (c.mass - voxel_mass <= 0) break;
    const int i = int(v % size_t(g.nx)), j = int(v / size_t(g.nx) % size_t(g.ny)),
              k = int(v / (size_t(g.nx) * size_t(g.ny)));
    c.carved[v] = 1;
    ++c.count;
    c.mass -= voxel_mass;
    moment -= voxel_mass * g.centre(i, j, k);
    c.margin = margin_of(moment / c.mass);
    if (c.margin >= theta) break;
  }
  return c;
}

/// The cavity's boundary: each face between a carved voxel and a kept one, facing into the cavity;
/// its vertices numbered from `first_vertex` (they are appended after the mesh's own).
struct Cavity {
  std::vector<Eigen::Vector3d> V;
  std::vector<Eigen::Vector3i> F;
};

Cavity cavity_surface(const SolidVoxels& g, const std::vector<char>& carved, Eigen::Index first_vertex) {
  Cavity out;
  std::map<std::tuple<int, int, int>, int> lattice;
  auto corner = [&](int i, int j, int k) {
    const auto key = std::make_tuple(i, j, k);
    if (const auto found = lattice.find(key); found != lattice.end()) return found->second;
    const int id = int(first_vertex + Eigen::Index(out.V.size()));
    out.V.push_back(g.origin + g.size * Eigen::Vector3d(i, j, k));
    lattice[key] = id;
    return id;
  };
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        if (!carved[g.at(i, j, k)]) continue;
        const int p[3] = {i, j, k};
        for (int axis = 0; axis < 3; ++axis)
          for (int sign : {-1, 1}) {
            int q[3] = {i, j, k};
            q[axis] += sign;
            if (carved[g.at(q[0], q[1], q[2])]) continue;  // carved voxels lie inside the shell: q is in the grid
            // The shared square, at p[axis] + (sign > 0); corners counter-clockwise about +axis.
            const int u = (axis + 1) % 3, w = (axis + 2) % 3;
            int c0[3] = {p[0], p[1], p[2]};
            c0[axis] += sign > 0 ? 1 : 0;
            int cs[4][3];
            const int du[4] = {0, 1, 1, 0}, dw[4] = {0, 0, 1, 1};
            for (int n = 0; n < 4; ++n) {
              for (int d = 0; d < 3; ++d) cs[n][d] = c0[d];
              cs[n][u] += du[n];
              cs[n][w] += dw[n];
            }
            int id[4];
            for (int n = 0; n < 4; ++n) id[n] = corner(cs[n][0], cs[n][1], cs[n][2]);
            // Facing the cavity: against the neighbour's direction (-sign along the axis).
            if (sign > 0) {
              out.F.emplace_back(id[0], id[2], id[1]);
              out.F.emplace_back(id[0], id[3], id[2]);
            } else {
              out.F.emplace_back(id[0], id[1], id[2]);
              out.F.emplace_back(id[0], id[2], id[3]);
            }
          }
      }
  return out;
}

/// `upright` with the cavity's surface appended: its vertices after the mesh's own (UVs zero,
/// colours grey), its faces after the mesh's.
Mesh with_cavity(const Mesh& upright, const Cavity& cavity) {
  Mesh out = upright;
  const Eigen::Index n = upright.V.rows(), m = upright.F.rows();
  out.V.conservativeResize(n + Eigen::Index(cavity.V.size()), 3);
  for (size_t k = 0; k < cavity.V.size(); ++k) out.V.row(n + Eigen::Index(k)) = cavity.V[k].transpose();
  out.F.conservativeResize(m + Eigen::Index(cavity.F.size()), 3);
  for (size_t k = 0; k < cavity.F.size(); ++k) out.F.row(m + Eigen::Index(k)) = cavity.F[k].transpose();
  if (upright.UV.rows() == n) {
    out.UV.conservativeResize(out.V.rows(), 2);
    out.UV.bottomRows(Eigen::Index(cavity.V.size())).setZero();
  }
  if (upright.C.rows() == n) {
    out.C.conservativeResize(out.V.rows(), 3);
    out.C.bottomRows(Eigen::Index(cavity.V.size())).setConstant(0.7);
  }
  return out;
}

}  // namespace

Mesh MakeItStandMethod::refine_impl(const Mesh& upright, const MethodConfig& config, RefineLog& L) const {
  const MakeItStandConfig c = make_it_stand_config(config);
  const PhysicsProfile profile = physics_profile(c.profile);
  const MassProperties mp = mass_properties(upright, profile.mass, profile.density);
  const double zmin = upright.V.col(2).minCoeff();
  const StaticStability st = static_stability_in_band(upright.V, mp.com, c.support_tolerance);
  const std::vector<Eigen::Vector2d>& P = st.support_polygon;
  auto margin_of = [&](const Eigen::Vector3d& com) {
    return std::atan2(inside_distance(P, com.head<2>()), com.z() - zmin);
  };
  L.changes = {{"carved", false},
               {"judge_under", "exact"},
               {"why_exact", "under atlas3d, Warp's unsigned tetrahedra count a cavity as extra volume"}};
  // The benchmark's definition of standing (engine/sim/standing.h), the simulated run included.
  const PlacedVerdict as_given = placed_verdict(upright, profile, c.support_tolerance);
  if (as_given.stands) {
    L.stop_reason = "already stands (toppling angle " + fixed_text(as_given.margin_rad, 3) + " rad, TRD " +
                    fixed_text(as_given.trd, 4) + "): not carved";
    return upright;
  }
  const SolidVoxels g = solid_voxels(upright, c.resolution);
  const double diagonal = (upright.V.colwise().maxCoeff() - upright.V.colwise().minCoeff()).norm();
  const int shell = int(std::ceil(c.shell_fraction * diagonal / g.size));
  // Carvable voxels on the centre of mass's side of the plane through the target, farthest first.
  const Eigen::Vector2d target = P.size() >= 3 ? polygon_centroid(P) : Eigen::Vector2d(mp.com.head<2>());
  Eigen::Vector2d away = mp.com.head<2>() - target;
  if (away.norm() == 0) away = Eigen::Vector2d::UnitX();
  away.normalize();
  const std::vector<size_t> order = carving_order(g, depth_in_voxels(g), shell, target, away);
  const double voxel_mass = profile.density * g.size * g.size * g.size;
  // Carve to theta; while the simulator still tips the carved body (a positive static margin is
  // not enough under the penalty contact: docs/methods.md), raise the target by theta_step.
  // The last body the simulator tipped, for the log.
  std::string tipped = as_given.trd >= 0 ? "as given: TRD " + fixed_text(as_given.trd, 4) : "";
  size_t simulated_count = 0;
  for (int round = 0;; ++round) {
    const double theta = c.theta + round * c.theta_step;
    if (theta > c.theta_max + 1e-12) {
      L.stop_reason = "not fixable: carved to a toppling angle of " + fixed_text(c.theta_max, 3) +
                      " rad (theta_max), the simulator still tips it (" + tipped + ")";
      return upright;
    }
    const Carving cv = carve(g, order, mp, voxel_mass, theta, margin_of);
    if (cv.margin < theta) {
      L.stop_reason = "not fixable by carving: with every voxel beyond the " + std::to_string(shell) +
                      "-voxel shell on the heavy side emptied (" + std::to_string(cv.count) +
                      "), the toppling angle reaches " + fixed_text(cv.margin, 3) + " rad < theta " +
                      fixed_text(theta, 3) + (tipped.empty() ? "" : "; at a smaller target the simulator tips it (" + tipped + ")");
      if (L.iterations.empty()) {
        IterationRecord it;
        it.iteration = 1;
        it.terms = {{"theta", theta, theta}, {"voxels_carved", double(cv.count), double(cv.count)},
                    {"margin_rad", cv.margin, cv.margin}};
        L.iterations.push_back(it);
      }
      return upright;
    }
    if (cv.count == simulated_count) continue;  // the same body as the last check (0 voxels: as given)
    simulated_count = cv.count;
    const Cavity cavity = cavity_surface(g, cv.carved, upright.V.rows());
    Mesh carved = with_cavity(upright, cavity);
    const PlacedVerdict check = placed_verdict(carved, profile, c.support_tolerance);
    IterationRecord it;
    it.iteration = int(L.iterations.size()) + 1;
    it.terms = {{"theta", theta, theta},
                {"voxels_carved", double(cv.count), double(cv.count)},
                {"margin_rad", cv.margin, cv.margin},
                {"trd", check.trd, check.trd}};
    it.total = check.trd;
    it.stand_evaluated = check.trd >= 0;
    L.iterations.push_back(it);
    if (L.on_iteration) L.on_iteration(it);
    if (!check.error.empty()) {
      L.stop_reason = "no verdict: the body carved to a toppling angle of " + fixed_text(cv.margin, 3) +
                      " rad could not be simulated (" + check.error + ")";
      return upright;
    }
    if (!check.stands) {
      tipped = "at theta " + fixed_text(theta, 3) + " rad: TRD " + fixed_text(check.trd, 4);
      continue;
    }
    L.changes = {{"carved", true},
                 {"voxels_carved", cv.count},
                 {"voxel_size", g.size},
                 {"shell_voxels", shell},
                 {"carved_volume", double(cv.count) * g.size * g.size * g.size},
                 {"mass_before", mp.mass},
                 {"mass_after", cv.mass},
                 {"toppling_angle_before", margin_of(mp.com)},
                 {"toppling_angle_after", cv.margin},
                 {"theta_used", theta},
                 {"trd_after", check.trd},
                 {"dt", check.dt},
                 {"cavity_vertices", cavity.V.size()},
                 {"cavity_triangles", cavity.F.size()},
                 {"vertex_order", "the outer surface as given (vertices, faces, UVs), then the cavity's shell"},
                 {"judge_under", "exact"},
                 {"why_exact", "under atlas3d, Warp's unsigned tetrahedra count a cavity as extra volume"}};
    if (!tipped.empty()) L.changes["target_raised"] = "the simulator tipped the body carved to a smaller target (" + tipped + ")";
    L.stop_reason = "stands: " + std::to_string(cv.count) + " voxels of " + fixed_text(g.size * 100, 2) + " cm carved (" +
                    fixed_text(100 * (1 - cv.mass / mp.mass), 1) + " % of the mass), toppling angle " +
                    fixed_text(margin_of(mp.com), 3) + " -> " + fixed_text(cv.margin, 3) + " rad, TRD " +
                    fixed_text(check.trd, 4) + (tipped.empty() ? "" : " (target raised to " + fixed_text(theta, 3) + " rad: " + tipped + ")");
    return carved;
  }
}

}  // namespace atlas
