#include "engine/mesh/validate_mesh.h"

#include <algorithm>
#include <map>
#include <numeric>
#include <tuple>
#include <unordered_map>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <nlohmann/json.hpp>

namespace atlas {
namespace {

// Index of each vertex's first occurrence at the same exact position.
std::vector<int> weld_by_position(const Eigen::MatrixX3d& V, int& distinct) {
  std::map<std::tuple<double, double, double>, int> first;
  std::vector<int> id(static_cast<size_t>(V.rows()));
  distinct = 0;
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    auto [it, inserted] = first.emplace(std::make_tuple(V(i, 0), V(i, 1), V(i, 2)), distinct);
    if (inserted) ++distinct;
    id[static_cast<size_t>(i)] = it->second;
  }
  return id;
}

int find_root(std::vector<int>& parent, int x) {
  while (parent[static_cast<size_t>(x)] != x) {
    parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
    x = parent[static_cast<size_t>(x)];
  }
  return x;
}

/// Vertices whose faces form more than one fan: each face around v adds the edge of its other two
/// corners to v's link, and a manifold (or boundary) vertex's link is one connected path or cycle.
int count_non_manifold_vertices(const Eigen::MatrixX3i& F, const std::vector<int>& w, int vertices) {
  std::vector<std::vector<std::pair<int, int>>> link(static_cast<size_t>(vertices));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int t[3] = {w[static_cast<size_t>(F(f, 0))], w[static_cast<size_t>(F(f, 1))],
                      w[static_cast<size_t>(F(f, 2))]};
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
    for (int k = 0; k < 3; ++k) link[static_cast<size_t>(t[k])].emplace_back(t[(k + 1) % 3], t[(k + 2) % 3]);
  }
  int count = 0;
  std::unordered_map<int, int> local;
  std::vector<int> up;
  for (const auto& edges : link) {
    if (edges.size() < 2) continue;
    local.clear();
    up.clear();
    auto id = [&](int u) {
      auto [it, fresh] = local.emplace(u, static_cast<int>(up.size()));
      if (fresh) up.push_back(it->second);
      return it->second;
    };
    for (const auto& [a, b] : edges) {
      const int ra = find_root(up, id(a)), rb = find_root(up, id(b));
      up[static_cast<size_t>(ra)] = rb;
    }
    int roots = 0;
    for (int i = 0; i < static_cast<int>(up.size()); ++i) roots += find_root(up, i) == i;
    count += roots > 1;
  }
  return count;
}

}  // namespace

ValidationReport validate_mesh(const Mesh& mesh) {
  ValidationReport r;
  r.vertices = static_cast<int>(mesh.V.rows());
  r.faces = static_cast<int>(mesh.F.rows());
  const std::vector<int> w = weld_by_position(mesh.V, r.welded_vertices);

  const double diag = (mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff()).norm();
  const double area_eps = 1e-14 * diag * diag;

  // Directed edge counts keyed by the undirected welded edge (lo, hi).
  struct EdgeUse {
    int forward = 0, backward = 0, first_face = -1;
  };
  std::unordered_map<long long, EdgeUse> edges;
  edges.reserve(static_cast<size_t>(mesh.F.rows()) * 2);
  std::vector<int> parent(static_cast<size_t>(mesh.F.rows()));
  std::iota(parent.begin(), parent.end(), 0);

  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const int a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
    const Eigen::Vector3d e1 = (mesh.V.row(b) - mesh.V.row(a)).transpose();
    const Eigen::Vector3d e2 = (mesh.V.row(c) - mesh.V.row(a)).transpose();
    r.signed_volume += mesh.V.row(a).dot(mesh.V.row(b).cross(mesh.V.row(c))) / 6.0;
    const int wa = w[static_cast<size_t>(a)], wb = w[static_cast<size_t>(b)], wc = w[static_cast<size_t>(c)];
    if (wa == wb || wb == wc || wa == wc || 0.5 * e1.cross(e2).norm() <= area_eps) {
      ++r.degenerate_faces;
      if (wa == wb || wb == wc || wa == wc) continue;  // no proper edges to count
    }
    const int tri[3] = {wa, wb, wc};
    for (int k = 0; k < 3; ++k) {
      const int u = tri[k], v = tri[(k + 1) % 3];
      const long long key = static_cast<long long>(std::min(u, v)) << 32 | static_cast<unsigned>(std::max(u, v));
      EdgeUse& e = edges[key];
      (u < v ? e.forward : e.backward) += 1;
      if (e.first_face < 0) {
        e.first_face = static_cast<int>(f);
      } else {
        parent[static_cast<size_t>(find_root(parent, static_cast<int>(f)))] = find_root(parent, e.first_face);
      }
    }
  }
  for (const auto& [key, e] : edges) {
    const int uses = e.forward + e.backward;
    if (uses == 1) ++r.boundary_edges;
    if (uses > 2) ++r.non_manifold_edges;
    if (uses == 2 && (e.forward == 2 || e.backward == 2)) ++r.inconsistent_edges;
  }
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    if (find_root(parent, static_cast<int>(f)) == f) ++r.components;
  r.non_manifold_vertices = count_non_manifold_vertices(mesh.F, w, r.welded_vertices);
  r.closed = r.boundary_edges == 0 && r.non_manifold_edges == 0 && !edges.empty();

  if (r.boundary_edges > 0)
    r.warnings.push_back("open surface: " + std::to_string(r.boundary_edges) +
                         " boundary edges; volume and mass are approximate");
  if (r.non_manifold_edges > 0)
    r.warnings.push_back(std::to_string(r.non_manifold_edges) + " non-manifold edges (shared by 3+ faces)");
  if (r.non_manifold_vertices > 0)
    r.warnings.push_back(std::to_string(r.non_manifold_vertices) +
                         " non-manifold vertices (two or more fans of faces meet at one vertex, e.g. a bowtie)");
  if (r.inconsistent_edges > 0)
    r.warnings.push_back(std::to_string(r.inconsistent_edges) + " edges with inconsistent face orientation");
  if (r.degenerate_faces > 0) r.warnings.push_back(std::to_string(r.degenerate_faces) + " degenerate faces");
  if (r.signed_volume < 0) r.warnings.push_back("negative signed volume: faces wound inside out");
  if (r.signed_volume == 0) r.warnings.push_back("zero signed volume: the surface bounds no solid");
  return r;
}

nlohmann::json to_json(const ValidationReport& r) {
  return {{"vertices", r.vertices},
          {"faces", r.faces},
          {"welded_vertices", r.welded_vertices},
          {"closed", r.closed},
          {"boundary_edges", r.boundary_edges},
          {"non_manifold_edges", r.non_manifold_edges},
          {"non_manifold_vertices", r.non_manifold_vertices},
          {"inconsistent_edges", r.inconsistent_edges},
          {"degenerate_faces", r.degenerate_faces},
          {"components", r.components},
          {"signed_volume", r.signed_volume},
          {"warnings", r.warnings}};
}

std::string no_volume_reason(const Mesh& mesh) {
  if (mesh.F.rows() == 0) return "point cloud: no faces, so it bounds no volume";
  const Eigen::RowVector3d mean = mesh.V.colwise().mean();
  const Eigen::MatrixX3d centred = mesh.V.rowwise() - mean;
  const Eigen::Vector3d spread = Eigen::JacobiSVD<Eigen::MatrixX3d>(centred).singularValues();
  if (!(spread(2) > 1e-12 * std::max(spread(0), 1e-300)))
    return "is flat (every vertex lies in one plane), so it bounds no volume";
  const ValidationReport r = validate_mesh(mesh);
  if (r.degenerate_faces == mesh.F.rows()) return "has faces without area only, so it bounds no volume";
  if (!r.closed)
    return "is open (" + std::to_string(r.boundary_edges) + " boundary edges) and its holes close no volume";
  return "has parts whose volumes cancel (inside-out or overlapping shells), so it bounds no volume";
}

}  // namespace atlas
