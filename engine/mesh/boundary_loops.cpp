#include "engine/mesh/boundary_loops.h"

#include <algorithm>
#include <utility>
#include <vector>

namespace atlas {

std::vector<std::vector<int>> boundary_loops(const Eigen::MatrixX3i& F) {
  // Every directed edge a -> b of a triangle, bucketed by its smaller end lo (a counting sort)
  // and ordered by the larger end hi within a bucket: runs of one {lo, hi} count how many
  // triangles share the edge.
  int vertices = 0;
  for (Eigen::Index i = 0; i < F.size(); ++i) vertices = std::max(vertices, F.data()[i] + 1);
  std::vector<size_t> bucket(static_cast<size_t>(vertices) + 1, 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      if (a != b) ++bucket[static_cast<size_t>(std::min(a, b)) + 1];
    }
  for (size_t v = 1; v < bucket.size(); ++v) bucket[v] += bucket[v - 1];
  std::vector<std::pair<int, int>> edges(bucket.back());  // (hi, a) in lo's bucket
  std::vector<size_t> fill(bucket.begin(), bucket.end() - 1);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      if (a != b) edges[fill[static_cast<size_t>(std::min(a, b))]++] = {std::max(a, b), a};
    }
  // The boundary edges (used once), in {lo, hi} order, then grouped by their start a (stably, so
  // each start's edges keep that order): the walk takes a start's edges first to last.
  std::vector<std::pair<int, int>> next;  // a -> b
  for (int lo = 0; lo < vertices; ++lo) {
    const auto first = edges.begin() + static_cast<std::ptrdiff_t>(bucket[static_cast<size_t>(lo)]);
    const auto last = edges.begin() + static_cast<std::ptrdiff_t>(bucket[static_cast<size_t>(lo) + 1]);
    std::sort(first, last, [](const auto& x, const auto& y) { return x.first < y.first; });
    for (auto i = first; i != last;) {
      auto j = i + 1;
      while (j != last && j->first == i->first) ++j;
      if (j - i == 1) next.emplace_back(i->second, i->second == lo ? i->first : lo);
      i = j;
    }
  }
  std::stable_sort(next.begin(), next.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<size_t> cursor(static_cast<size_t>(vertices) + 1, 0), stop(static_cast<size_t>(vertices) + 1, 0);
  for (size_t i = next.size(); i-- > 0;) cursor[static_cast<size_t>(next[i].first)] = i;
  for (size_t i = 0; i < next.size(); ++i) stop[static_cast<size_t>(next[i].first)] = i + 1;
  // Takes the next unused edge starting at `at`, or returns false.
  auto take = [&](int at, int* to) {
    size_t& c = cursor[static_cast<size_t>(at)];
    if (c >= stop[static_cast<size_t>(at)]) return false;
    *to = next[c++].second;
    return true;
  };
  std::vector<std::vector<int>> loops;
  for (size_t scan = 0; scan < next.size(); ++scan) {
    const int first = next[scan].first;  // the smallest start with an unused edge, when one is left
    if (cursor[static_cast<size_t>(first)] >= stop[static_cast<size_t>(first)]) continue;
    std::vector<int> loop;
    int at = first, to = 0;
    while (take(at, &to)) {
      loop.push_back(at);
      at = to;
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
