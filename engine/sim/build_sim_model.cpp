#include "engine/sim/build_sim_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "engine/mesh/convex_hull.h"
#include "engine/mesh/mesh_error.h"
#include "engine/mesh/point_clusters.h"
#include "engine/mesh/validate_mesh.h"
#include "engine/sim/no_verdict.h"

namespace atlas {
namespace {

constexpr int kBlockSize = 64;
constexpr int kBlocksPerGroup = 8;
constexpr int kGroupsPerRegion = 8;

/// Balls over runs of `per` consecutive balls of `parts` (which the median cuts laid out side by
/// side): each centred on the middle of its parts' bounding box and holding every part's ball.
std::vector<ContactCluster> balls_over_runs(const std::vector<ContactCluster>& parts, int per) {
  std::vector<ContactCluster> out;
  for (int first = 0; first < static_cast<int>(parts.size()); first += per) {
    const int last = std::min(first + per, static_cast<int>(parts.size()));
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (int b = first; b < last; ++b) {
      const ContactCluster& k = parts[static_cast<size_t>(b)];
      lo = lo.cwiseMin(k.center - Eigen::Vector3d::Constant(k.radius));
      hi = hi.cwiseMax(k.center + Eigen::Vector3d::Constant(k.radius));
    }
    ContactCluster g{0.5 * (lo + hi), 0.0, 0.0, first, last};
    for (int b = first; b < last; ++b) {
      const ContactCluster& k = parts[static_cast<size_t>(b)];
      g.radius = std::max(g.radius, ((k.center - g.center).norm() + k.radius) * (1.0 + 1e-12));
    }
    out.push_back(g);
  }
  return out;
}

}  // namespace

ContactSet parse_contact_set(const std::string& text) {
  if (text == "all") return ContactSet::kAll;
  if (text == "hull") return ContactSet::kHull;
  if (text == "auto") return ContactSet::kAuto;
  throw std::invalid_argument("contact set '" + text + "' is not one of all, hull, auto");
}

void fit_candidate_layout(const Mesh& mesh, CandidateLayout& layout) {
  const Eigen::MatrixX3d& V = mesh.V;
  if (layout.fit_to.rows() == V.rows() && V.size() > 0 &&
      std::memcmp(layout.fit_to.data(), V.data(), sizeof(double) * static_cast<size_t>(V.size())) == 0)
    return;
  ClusterHierarchy& h = layout.clusters;
  if (h.order.size() == static_cast<size_t>(V.rows()) && !h.coarse.empty()) {
    refit_clusters(V, h);
  } else {
    std::vector<int> ids(static_cast<size_t>(V.rows()));
    std::iota(ids.begin(), ids.end(), 0);
    h = cluster_hierarchy(V, std::move(ids), kBlockSize, kContactClusterSize);
  }
  layout.fit_to = V;
}

SimModel<double> build_sim_model(const Mesh& mesh, const MassProperties& mp, const PhysicsProfile& profile,
                                 const Platform& platform, ContactSet contacts, double hull_band,
                                 CandidateLayout* layout) {
  const Eigen::Vector3d box = mesh.V.rows() > 0
                                  ? Eigen::Vector3d(mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff())
                                  : Eigen::Vector3d::Zero();
  const double side = box.maxCoeff();
  if (side > 0 && side < kSmallestSide) {
    char text[320];
    std::snprintf(text, sizeof text,
                  "scale_error: is too small for the contact model (its largest side is %.3g m; the contact constants "
                  "are set for objects about 1 m tall, and below %g m no step is stable); scale it with --extent 1",
                  side, kSmallestSide);
    throw ScaleError(mesh.source + ": " + text);
  }
  if (!(mp.mass > 0) || !std::isfinite(mp.mass))
    throw MeshError(mesh.source, no_volume_reason(mesh) + "; the body has no mass");
  // A solid that fills almost none of its box (a triangle soup capped face by face in profile exact)
  // has a stable step too short to simulate: refuse it rather than step it for hours.
  if (mp.volume < kSmallestVolumeFraction * box.prod()) {
    char text[200];
    std::snprintf(text, sizeof text, "encloses %.3g m^3, %.2g of its bounding box: that is no solid to simulate",
                  mp.volume, mp.volume / box.prod());
    std::string why = text;
    if (mp.capped_loops > 0)
      why += " (profile exact closes its " + std::to_string(mp.capped_loops) +
             " boundary loops one by one; a surface whose triangles share no vertices is such a case)";
    throw MeshError(mesh.source, why);
  }
  SimModel<double> m;
  m.mass = mp.mass;
  m.com_body = mp.com;
  m.inertia_body = mp.inertia;
  const double det = mp.inertia.determinant();
  if (!(std::abs(det) > 0) || !mp.inertia.allFinite())
    throw MeshError(mesh.source, "has a singular inertia tensor (flat or degenerate solid)");
  // A solid's principal moments are positive; an indefinite tensor is no body that can be stepped.
  const Eigen::Vector3d moments = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(mp.inertia).eigenvalues();
  if (!(moments.minCoeff() > 0)) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "has an inertia tensor that is not positive definite (principal moments %.4g, %.4g, %.4g kg m^2)",
                  moments(0), moments(1), moments(2));
    std::string why = text;
    if (mp.capped_loops > 0)
      why += ": profile exact weighs this open surface as the solid its " + std::to_string(mp.capped_loops) +
             " boundary loops' caps close, and that is not a physical solid; close the surface, or judge it under "
             "profile atlas3d";
    throw MeshError(mesh.source, why);
  }
  m.inv_inertia_body = mp.inertia.inverse();
  m.material = profile.material;
  m.thickness = profile.thickness;
  m.angular_damping = profile.angular_damping;
  m.gravity = Eigen::Vector3d(0, 0, -profile.gravity);
  m.platform = platform;

  const bool use_hull =
      contacts == ContactSet::kHull || (contacts == ContactSet::kAuto && platform.hull_contacts_suffice());
  std::vector<int> ids;
  m.contacts = "all";
  if (use_hull) {
    try {
      ids = points_near_hull(mesh.V, convex_hull(mesh.V), hull_band);
      m.contacts = "hull";
    } catch (const std::runtime_error&) {
      ids.clear();  // no 3-D hull (flat point set): fall back to every vertex
    }
  }
  if (ids.empty()) {
    ids.resize(static_cast<size_t>(mesh.V.rows()));
    std::iota(ids.begin(), ids.end(), 0);
  }
  // Every vertex is a candidate: a kept clustering is fit around these positions in the mesh's
  // frame (its balls hold the points; only the culling's tightness depends on it) and moved to the
  // centre of mass's; otherwise the candidates are clustered about the centre of mass.
  ClusterHierarchy own;
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();  // from the clustering's frame to the body frame
  const bool kept = layout != nullptr && m.contacts == "all";
  if (kept) {
    fit_candidate_layout(mesh, *layout);
    shift = -mp.com;
  } else {
    const Eigen::MatrixX3d rel = mesh.V.rowwise() - mp.com.transpose();
    own = cluster_hierarchy(rel, std::move(ids), kBlockSize, kContactClusterSize);
  }
  const ClusterHierarchy& h = kept ? layout->clusters : own;
  // The candidates about the centre of mass, in the clustering's order (cluster by cluster).
  const Eigen::Index n = static_cast<Eigen::Index>(h.order.size());
  m.contact_xyz.resize(n, 3);
  for (int k = 0; k < 3; ++k) {
    const double* from = mesh.V.col(k).data();
    double* to = m.contact_xyz.col(k).data();
    for (Eigen::Index i = 0; i < n; ++i) to[i] = from[h.order[static_cast<size_t>(i)]] - mp.com[k];
  }
  // A ball fit in the mesh's frame and moved holds its moved points up to the rounding of the
  // subtractions (about 1e-16 m), far inside the slack the culling allows (1e-12 m and more).
  m.clusters.reserve(h.fine.size());
  for (const PointCluster& c : h.fine)
    m.clusters.push_back(ContactCluster{c.center + shift, c.radius, 0.0, c.begin, c.end});
  for (size_t b = 0; b < h.coarse.size(); ++b)
    m.blocks.push_back(ContactCluster{h.coarse[b].center + shift, h.coarse[b].radius, 0.0, h.fine_range[b].first,
                                      h.fine_range[b].second});
  // Groups are runs of blocks, regions runs of groups.
  m.groups = balls_over_runs(m.blocks, kBlocksPerGroup);
  m.regions = balls_over_runs(m.groups, kGroupsPerRegion);
  m.contact_vertex = h.order;
  m.contact_points = m.contact_xyz.transpose();
  // Largest distances as the root of the largest square (the root is monotone and correctly
  // rounded: the same number as the largest root, for one root instead of one per candidate).
  m.reach = std::sqrt(m.contact_points.colwise().squaredNorm().maxCoeff());
  m.height = box.z();
  // Gravity is along -z at rest, so the body rocks about the bottom point below its centre of mass.
  m.pivot = Eigen::Vector3d(0, 0, m.contact_xyz.col(2).minCoeff());
  for (ContactCluster& c : m.clusters) {
    double squared = 0;
    for (int i = c.begin; i < c.end; ++i)
      squared = std::max(squared, (m.contact_points.col(i) - m.pivot).squaredNorm());
    c.pivot_reach = std::sqrt(squared);
  }
  for (ContactCluster& b : m.blocks)
    for (int k = b.begin; k < b.end; ++k)
      b.pivot_reach = std::max(b.pivot_reach, m.clusters[static_cast<size_t>(k)].pivot_reach);
  for (ContactCluster& g : m.groups)
    for (int b = g.begin; b < g.end; ++b)
      g.pivot_reach = std::max(g.pivot_reach, m.blocks[static_cast<size_t>(b)].pivot_reach);
  for (ContactCluster& r : m.regions)
    for (int g = r.begin; g < r.end; ++g)
      r.pivot_reach = std::max(r.pivot_reach, m.groups[static_cast<size_t>(g)].pivot_reach);
  return m;
}

}  // namespace atlas
