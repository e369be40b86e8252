#include "engine/mesh/subdivide_midpoint.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

namespace atlas {
namespace {

uint64_t edge_key(int a, int b) {
  const auto lo = static_cast<uint64_t>(std::min(a, b)), hi = static_cast<uint64_t>(std::max(a, b));
  return (lo << 32) | hi;
}

Mesh subdivide_once(const Mesh& m) {
  const Eigen::Index n = m.V.rows();
  std::unordered_map<uint64_t, int> midpoint;
  midpoint.reserve(static_cast<size_t>(3 * m.F.rows()));
  std::vector<std::pair<int, int>> edges;  // new vertex k's edge
  auto mid = [&](int a, int b) {
    const auto [it, fresh] = midpoint.emplace(edge_key(a, b), static_cast<int>(n + Eigen::Index(edges.size())));
    if (fresh) edges.emplace_back(a, b);
    return it->second;
  };
  Mesh out = m;
  out.F.resize(4 * m.F.rows(), 3);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const int a = m.F(f, 0), b = m.F(f, 1), c = m.F(f, 2);
    const int ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
    out.F.row(4 * f + 0) << a, ab, ca;
    out.F.row(4 * f + 1) << ab, b, bc;
    out.F.row(4 * f + 2) << ca, bc, c;
    out.F.row(4 * f + 3) << ab, bc, ca;
  }
  const Eigen::Index added = static_cast<Eigen::Index>(edges.size());
  out.V.conservativeResize(n + added, 3);
  if (m.UV.rows() == n) out.UV.conservativeResize(n + added, 2);
  if (m.C.rows() == n) out.C.conservativeResize(n + added, 3);
  for (Eigen::Index k = 0; k < added; ++k) {
    const auto [a, b] = edges[static_cast<size_t>(k)];
    out.V.row(n + k) = 0.5 * (m.V.row(a) + m.V.row(b));
    if (m.UV.rows() == n) out.UV.row(n + k) = 0.5 * (m.UV.row(a) + m.UV.row(b));
    if (m.C.rows() == n) out.C.row(n + k) = 0.5 * (m.C.row(a) + m.C.row(b));
  }
  return out;
}

}  // namespace

Mesh subdivide_midpoint(const Mesh& mesh, int levels) {
  if (levels < 0)
    throw std::invalid_argument("subdivide_midpoint: levels must be at least 0, got " + std::to_string(levels));
  Mesh out = mesh;
  for (int l = 0; l < levels; ++l) out = subdivide_once(out);
  return out;
}

int subdivision_levels_for(const Mesh& mesh, long vertices, int max_levels) {
  // V' = V + E, E' = 2 E + 3 F, F' = 4 F for a triangle mesh's distinct edges.
  std::vector<uint64_t> keys;
  keys.reserve(static_cast<size_t>(3 * mesh.F.rows()));
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) keys.push_back(edge_key(mesh.F(f, k), mesh.F(f, (k + 1) % 3)));
  std::sort(keys.begin(), keys.end());
  long v = static_cast<long>(mesh.V.rows()),
       e = static_cast<long>(std::unique(keys.begin(), keys.end()) - keys.begin()),
       faces = static_cast<long>(mesh.F.rows());
  int levels = 0;
  while (v < vertices && levels < max_levels) {
    v += e;
    e = 2 * e + 3 * faces;
    faces *= 4;
    ++levels;
  }
  return levels;
}

}  // namespace atlas
