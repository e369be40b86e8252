#include "engine/mesh/edge_graph.h"

#include <algorithm>

namespace atlas {

std::vector<std::pair<int, int>> directed_edges(const Eigen::MatrixX3i& F) {
  std::vector<std::pair<int, int>> edges;
  edges.reserve(static_cast<size_t>(F.rows()) * 6);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int a = 0; a < 3; ++a) {
      const int i = F(f, a), j = F(f, (a + 1) % 3);
      if (i == j) continue;
      edges.emplace_back(i, j);
      edges.emplace_back(j, i);
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}

}  // namespace atlas
