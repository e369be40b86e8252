#include "engine/mesh/point_clusters.h"

#include <algorithm>
#include <limits>
#include <utility>
#include <vector>

#include "engine/parallel/task_pool.h"

namespace atlas {
namespace {

/// Ranges at least this long split their two halves across the task pool (each half then holds
/// thousands of points, well above the cost of handing it over).
constexpr int kParallelRange = 8192;

/// The corners of the bounding box of the points ids[begin, end).
std::pair<Eigen::Vector3d, Eigen::Vector3d> bounds(const Eigen::MatrixX3d& P, const std::vector<int>& ids, int begin,
                                                   int end) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (int i = begin; i < end; ++i) {
    lo = lo.cwiseMin(P.row(ids[static_cast<size_t>(i)]).transpose());
    hi = hi.cwiseMax(P.row(ids[static_cast<size_t>(i)]).transpose());
  }
  return {lo, hi};
}

/// The ball of the points ids[begin, end) with the bounding box [lo, hi]: centred on the box.
PointCluster ball(const Eigen::MatrixX3d& P, const std::vector<int>& ids, int begin, int end, const Eigen::Vector3d& lo,
                  const Eigen::Vector3d& hi) {
  PointCluster c;
  c.center = 0.5 * (lo + hi);
  for (int i = begin; i < end; ++i)
    c.radius = std::max(c.radius, (P.row(ids[static_cast<size_t>(i)]).transpose() - c.center).norm());
  c.radius *= 1.0 + 1e-12;  // rounding in the distance must never exclude a point
  c.begin = begin;
  c.end = end;
  return c;
}

/// refit_clusters with the points already in the clustering's order: row i of Q is the point
/// h.order[i].
void refit_in_order(const Eigen::MatrixX3d& Q, ClusterHierarchy& h) {
  // Two passes over the points: the fine clusters' boxes (a coarse cluster's box is the union of its
  // fine ones', the same corners as over its points), then every point's distance to both centres.
  std::vector<Eigen::Vector3d> lo(h.fine.size()), hi(h.fine.size());
  for (size_t k = 0; k < h.fine.size(); ++k) {
    Eigen::Vector3d l = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), u = -l;
    for (int i = h.fine[k].begin; i < h.fine[k].end; ++i) {
      l = l.cwiseMin(Q.row(i).transpose());
      u = u.cwiseMax(Q.row(i).transpose());
    }
    lo[k] = l;
    hi[k] = u;
    h.fine[k].center = 0.5 * (l + u);
    h.fine[k].radius = 0;
  }
  for (size_t c = 0; c < h.coarse.size(); ++c) {
    Eigen::Vector3d l = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), u = -l;
    for (int k = h.fine_range[c].first; k < h.fine_range[c].second; ++k) {
      l = l.cwiseMin(lo[static_cast<size_t>(k)]);
      u = u.cwiseMax(hi[static_cast<size_t>(k)]);
    }
    PointCluster& coarse = h.coarse[c];
    coarse.center = 0.5 * (l + u);
    coarse.radius = 0;
    for (int k = h.fine_range[c].first; k < h.fine_range[c].second; ++k) {
      PointCluster& fine = h.fine[static_cast<size_t>(k)];
      for (int i = fine.begin; i < fine.end; ++i) {
        // the same expressions as ball(), so the same roundings
        fine.radius = std::max(fine.radius, (Q.row(i).transpose() - fine.center).norm());
        coarse.radius = std::max(coarse.radius, (Q.row(i).transpose() - coarse.center).norm());
      }
      fine.radius *= 1.0 + 1e-12;  // as ball() pads it
    }
    coarse.radius *= 1.0 + 1e-12;
  }
}

}  // namespace

void cluster_points(const Eigen::MatrixX3d& P, std::vector<int>& ids, int begin, int end, int leaf_size,
                    std::vector<PointCluster>& out) {
  if (end <= begin) return;
  const auto [lo, hi] = bounds(P, ids, begin, end);
  if (end - begin <= leaf_size) {
    out.push_back(ball(P, ids, begin, end, lo, hi));
    return;
  }
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const int mid = begin + (end - begin) / 2;
  std::nth_element(ids.begin() + begin, ids.begin() + mid, ids.begin() + end,
                   [&](int a, int b) { return P(a, axis) < P(b, axis) || (P(a, axis) == P(b, axis) && a < b); });
  if (end - begin < kParallelRange) {
    cluster_points(P, ids, begin, mid, leaf_size, out);
    cluster_points(P, ids, mid, end, leaf_size, out);
    return;
  }
  // The halves reorder disjoint ranges of ids; their clusters are appended in range order, as the
  // sequential recursion appends them.
  std::vector<PointCluster> halves[2];
  parallel_for(2, [&](size_t k) {
    if (k == 0)
      cluster_points(P, ids, begin, mid, leaf_size, halves[0]);
    else
      cluster_points(P, ids, mid, end, leaf_size, halves[1]);
  });
  for (const std::vector<PointCluster>& h : halves) out.insert(out.end(), h.begin(), h.end());
}

ClusterHierarchy cluster_hierarchy(const Eigen::MatrixX3d& P, std::vector<int> ids, int coarse_size, int fine_size) {
  ClusterHierarchy h;
  h.order = std::move(ids);
  cluster_points(P, h.order, 0, static_cast<int>(h.order.size()), coarse_size, h.coarse);
  for (const PointCluster& c : h.coarse) {
    const int first = static_cast<int>(h.fine.size());
    cluster_points(P, h.order, c.begin, c.end, fine_size, h.fine);
    h.fine_range.emplace_back(first, static_cast<int>(h.fine.size()));
  }
  return h;
}

void refit_clusters(const Eigen::MatrixX3d& P, ClusterHierarchy& h) {
  Eigen::MatrixX3d Q(static_cast<Eigen::Index>(h.order.size()), 3);
  for (int k = 0; k < 3; ++k)
    for (size_t i = 0; i < h.order.size(); ++i) Q(static_cast<Eigen::Index>(i), k) = P(h.order[i], k);
  refit_in_order(Q, h);
}

}  // namespace atlas
