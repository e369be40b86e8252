#include "engine/mesh/boundary_loops.h"

#include <algorithm>
#include <map>
#include <utility>

namespace atlas {

std::vector<std::vector<int>> boundary_loops(const Eigen::MatrixX3i& F) {
  // Count every undirected edge; keep the direction a triangle runs it in.
  std::map<std::pair<int, int>, std::pair<int, std::pair<int, int>>> edges;  // {lo, hi} -> (count, a -> b)
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      if (a == b) continue;
      auto& e = edges[{std::min(a, b), std::max(a, b)}];
      ++e.first;
      e.second = {a, b};
    }
  std::multimap<int, int> next;  // a -> b over the boundary edges
  for (const auto& [key, e] : edges)
    if (e.first == 1) next.emplace(e.second.first, e.second.second);
  std::vector<std::vector<int>> loops;
  while (!next.empty()) {
    std::vector<int> loop;
    const int first = next.begin()->first;
    int at = first;
    for (;;) {
      auto it = next.find(at);
      if (it == next.end()) break;  // an open chain (a non-manifold boundary): kept as walked
      loop.push_back(at);
      at = it->second;
      next.erase(it);
      if (at == first) break;
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

Mesh cap_boundary_loops(const Mesh& mesh, int* capped) {
  const std::vector<std::vector<int>> loops = boundary_loops(mesh.F);
  Mesh out = mesh;
  int n = 0;
  Eigen::Index rows = mesh.V.rows(), faces = mesh.F.rows();
  for (const auto& loop : loops) {
    if (loop.size() < 3) continue;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int v : loop) centre += mesh.V.row(v).transpose();
    centre /= double(loop.size());
    out.V.conservativeResize(rows + 1, 3);
    out.V.row(rows) = centre.transpose();
    if (out.UV.rows() > 0) {
      out.UV.conservativeResize(rows + 1, 2);
      out.UV.row(rows).setZero();
    }
    if (out.C.rows() > 0) {
      Eigen::Vector3d colour = Eigen::Vector3d::Zero();
      for (int v : loop) colour += mesh.C.row(v).transpose();
      out.C.conservativeResize(rows + 1, 3);
      out.C.row(rows) = (colour / double(loop.size())).transpose();
    }
    out.F.conservativeResize(faces + Eigen::Index(loop.size()), 3);
    for (size_t i = 0; i < loop.size(); ++i) {
      const int a = loop[i], b = loop[(i + 1) % loop.size()];
      out.F.row(faces++) << b, a, int(rows);  // the triangle runs a -> b; the cap runs b -> a
    }
    ++rows;
    ++n;
  }
  if (capped != nullptr) *capped = n;
  return out;
}

}  // namespace atlas
