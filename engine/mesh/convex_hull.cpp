#include "engine/mesh/convex_hull.h"

#include "engine/mesh/point_clusters.h"
#include "engine/parallel/task_pool.h"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <stdexcept>
#include <string>

namespace atlas {

ConvexHull convex_hull(const Eigen::MatrixX3d& P) {
  if (P.rows() < 4) throw std::runtime_error("convex hull needs at least 4 points");
  std::vector<coordT> pts(static_cast<size_t>(P.rows()) * 3);
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    for (int k = 0; k < 3; ++k) pts[static_cast<size_t>(i) * 3 + k] = P(i, k);

  qhT qh_storage;
  qhT* qh = &qh_storage;
  FILE* sink = std::fopen("/dev/null", "w");  // Qhull reports errors through a FILE*; we rethrow
  qh_zero(qh, sink);
  char options[] = "qhull Qt Qs";  // triangulated output; search all points for the initial simplex
  const int code = qh_new_qhull(qh, 3, static_cast<int>(P.rows()), pts.data(), False, options, nullptr, sink);
  ConvexHull hull;
  if (code == 0) {
    std::vector<double> nrm, off;
    facetT* facet;
    FORALLfacets {
      if (facet->upperdelaunay) continue;
      nrm.insert(nrm.end(), {facet->normal[0], facet->normal[1], facet->normal[2]});
      off.push_back(facet->offset);
    }
    vertexT* vertex;
    FORALLvertices { hull.vertices.push_back(qh_pointid(qh, vertex->point)); }
    hull.normals.resize(static_cast<Eigen::Index>(off.size()), 3);
    hull.offsets.resize(static_cast<Eigen::Index>(off.size()));
    for (size_t f = 0; f < off.size(); ++f) {
      hull.normals.row(static_cast<Eigen::Index>(f)) << nrm[3 * f], nrm[3 * f + 1], nrm[3 * f + 2];
      hull.offsets(static_cast<Eigen::Index>(f)) = off[f];
    }
    std::sort(hull.vertices.begin(), hull.vertices.end());
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  std::fclose(sink);
  if (code != 0)
    throw std::runtime_error("Qhull found no 3-D hull (flat or degenerate points), code " + std::to_string(code));
  return hull;
}

std::vector<int> points_near_hull(const Eigen::MatrixX3d& P, const ConvexHull& hull, double band,
                                  ClusterHierarchy* layout) {
  // A point inside the hull is within `band` of its surface iff some facet plane has
  // n . p + offset >= -band. Two levels of point clusters let each facet skip every ball that lies
  // wholly deeper than that, so the work is about (#facets x #coarse balls) plus the near points.
  // A layout of the same points (from earlier positions) is refit, not rebuilt: the median cuts
  // cost a pass over the points per level of the cuts, the refit four passes in all.
  ClusterHierarchy own;
  ClusterHierarchy& h = layout != nullptr ? *layout : own;
  if (layout != nullptr && h.order.size() == static_cast<size_t>(P.rows()) && !h.coarse.empty()) {
    refit_clusters(P, h);
  } else {
    std::vector<int> all(static_cast<size_t>(P.rows()));
    std::iota(all.begin(), all.end(), 0);
    h = cluster_hierarchy(P, std::move(all), 1024, 32);
  }
  const std::vector<int>& ids = h.order;
  // The facets in two halves on the task pool, each marking its own flags (a flag is only ever
  // set, so the union does not depend on the split).
  const Eigen::Index facets = hull.normals.rows();
  std::vector<char> near[2];
  parallel_for(2, [&](size_t half) {
    std::vector<char>& mark = near[half];
    mark.assign(static_cast<size_t>(P.rows()), 0);
    for (Eigen::Index f = half == 0 ? 0 : facets / 2; f < (half == 0 ? facets / 2 : facets); ++f) {
      const Eigen::Vector3d n = hull.normals.row(f).transpose();
      const double off = hull.offsets(f) + band;  // test n . p + off >= 0
      for (size_t c = 0; c < h.coarse.size(); ++c) {
        if (n.dot(h.coarse[c].center) + off + h.coarse[c].radius < 0) continue;
        for (int k = h.fine_range[c].first; k < h.fine_range[c].second; ++k) {
          const PointCluster& leaf = h.fine[static_cast<size_t>(k)];
          if (n.dot(leaf.center) + off + leaf.radius < 0) continue;
          for (int i = leaf.begin; i < leaf.end; ++i) {
            const int id = ids[static_cast<size_t>(i)];
            if (!mark[static_cast<size_t>(id)] && n.dot(P.row(id).transpose()) + off >= 0)
              mark[static_cast<size_t>(id)] = 1;
          }
        }
      }
    }
  });
  std::vector<int> out;
  for (size_t i = 0; i < near[0].size(); ++i)
    if (near[0][i] || near[1][i]) out.push_back(static_cast<int>(i));
  return out;
}

std::vector<int> convex_hull_2d(const Eigen::MatrixX2d& Q) {
  // Andrew's monotone chain.
  std::vector<int> idx(static_cast<size_t>(Q.rows()));
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(),
            [&](int a, int b) { return Q(a, 0) < Q(b, 0) || (Q(a, 0) == Q(b, 0) && Q(a, 1) < Q(b, 1)); });
  idx.erase(std::unique(idx.begin(), idx.end(), [&](int a, int b) { return Q.row(a) == Q.row(b); }), idx.end());
  if (idx.size() < 3) return idx;
  auto cross = [&](int o, int a, int b) {
    return (Q(a, 0) - Q(o, 0)) * (Q(b, 1) - Q(o, 1)) - (Q(a, 1) - Q(o, 1)) * (Q(b, 0) - Q(o, 0));
  };
  std::vector<int> h(2 * idx.size());
  size_t k = 0;
  for (int i : idx) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], i) <= 0) --k;
    h[k++] = i;
  }
  for (size_t j = idx.size() - 1, lower = k + 1; j-- > 0;) {
    const int i = idx[j];
    while (k >= lower && cross(h[k - 2], h[k - 1], i) <= 0) --k;
    h[k++] = i;
  }
  h.resize(k - 1);
  return h;
}

}  // namespace atlas
