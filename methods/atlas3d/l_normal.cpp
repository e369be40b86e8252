#include "methods/atlas3d/l_normal.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Geometry>

namespace atlas {

FaceAdjacency face_adjacency(const Eigen::MatrixX3i& F) {
  FaceAdjacency adjacency;
  if (F.size() == 0) return adjacency;
  if (F.minCoeff() < 0) throw std::invalid_argument("face_adjacency: F has a negative vertex index");
  adjacency.min_vertices = F.maxCoeff() + 1;

  // Every directed edge (F(f,k), F(f,k+1)) keyed by its unordered vertex pair, in (lo, hi, face)
  // order: a counting sort by lo (faces arrive in order), then each lo's few edges by hi, stably.
  struct Edge {
    int lo, hi, face, k;
  };
  auto skipped = [&](Eigen::Index f) { return F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 2) == F(f, 0); };
  std::vector<size_t> bucket(static_cast<size_t>(adjacency.min_vertices) + 1, 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (!skipped(f))
      for (int k = 0; k < 3; ++k) ++bucket[static_cast<size_t>(std::min(F(f, k), F(f, (k + 1) % 3))) + 1];
  for (size_t v = 1; v < bucket.size(); ++v) bucket[v] += bucket[v - 1];
  std::vector<Edge> edges(bucket.back());
  std::vector<size_t> fill(bucket.begin(), bucket.end() - 1);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    if (skipped(f)) continue;
    for (int k = 0; k < 3; ++k) {
      const int u = F(f, k), v = F(f, (k + 1) % 3);
      edges[fill[static_cast<size_t>(std::min(u, v))]++] = {std::min(u, v), std::max(u, v), static_cast<int>(f), k};
    }
  }
  for (size_t v = 0; v + 1 < bucket.size(); ++v)
    std::stable_sort(edges.begin() + static_cast<std::ptrdiff_t>(bucket[v]),
                     edges.begin() + static_cast<std::ptrdiff_t>(bucket[v + 1]),
                     [](const Edge& a, const Edge& b) { return a.hi < b.hi; });

  for (size_t begin = 0; begin < edges.size();) {
    size_t end = begin + 1;
    while (end < edges.size() && edges[end].lo == edges[begin].lo && edges[end].hi == edges[begin].hi) ++end;
    for (size_t a = begin; a < end; ++a) {
      for (size_t b = a + 1; b < end; ++b) {
        const Edge& ef = edges[a];  // the smaller face index: sorted by face within the group
        const Edge& eg = edges[b];
        FacePair pair;
        pair.faces = {ef.face, eg.face};
        const int p = F(ef.face, ef.k), q = F(ef.face, (ef.k + 1) % 3);
        pair.vertices = {p, q, F(ef.face, (ef.k + 2) % 3), F(eg.face, (eg.k + 2) % 3)};
        pair.opposed = F(eg.face, eg.k) == q;
        adjacency.pairs.push_back(pair);
      }
    }
    begin = end;
  }
  // Faces sharing two or three edges (folded or duplicated triangles) are still one pair.
  std::stable_sort(adjacency.pairs.begin(), adjacency.pairs.end(),
                   [](const FacePair& a, const FacePair& b) { return a.faces < b.faces; });
  adjacency.pairs.erase(std::unique(adjacency.pairs.begin(), adjacency.pairs.end(),
                                    [](const FacePair& a, const FacePair& b) { return a.faces == b.faces; }),
                        adjacency.pairs.end());
  // Each face's corners from its vertices in its own winding as a pair names them: f = (p, q, r),
  // g = (q, p, s) or (p, q, s). A cross product of two edges from one corner does not depend on
  // which corner, so every pair naming a face gives it the same normal.
  int face_count = 0;
  for (const FacePair& pair : adjacency.pairs) face_count = std::max(face_count, pair.faces[1] + 1);
  adjacency.corners.assign(static_cast<size_t>(face_count), std::array<int, 3>{-1, -1, -1});
  for (const FacePair& pair : adjacency.pairs) {
    const auto [p, q, r, s] = pair.vertices;
    adjacency.corners[static_cast<size_t>(pair.faces[0])] = {p, q, r};
    adjacency.corners[static_cast<size_t>(pair.faces[1])] =
        pair.opposed ? std::array<int, 3>{q, p, s} : std::array<int, 3>{p, q, s};
  }
  return adjacency;
}

LossValue L_normal(const Eigen::MatrixX3d& V, const FaceAdjacency& adjacency) {
  if (V.rows() < adjacency.min_vertices)
    throw std::invalid_argument("L_normal: V has " + std::to_string(V.rows()) + " rows, the face adjacency needs " +
                                std::to_string(adjacency.min_vertices));
  LossValue out;
  out.gradient = Eigen::MatrixX3d::Zero(V.rows(), 3);
  if (adjacency.pairs.empty()) return out;
  const double weight = 1.0 / double(adjacency.pairs.size());

  // Each face's (unnormalised) normal once. Vertices are read from, and the gradient gathered in,
  // a row-major copy: a vertex's three coordinates then share a cache line.
  using Rows = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  const Rows P = V;
  Rows grad = Rows::Zero(V.rows(), 3);
  auto at = [&](int i) { return Eigen::Vector3d(P(i, 0), P(i, 1), P(i, 2)); };
  const std::vector<std::array<int, 3>>& corners = adjacency.corners;
  const size_t face_count = corners.size();
  std::vector<Eigen::Vector3d> normal(face_count, Eigen::Vector3d::Zero());
  std::vector<double> squared(face_count, 0.0);
  for (size_t f = 0; f < corners.size(); ++f) {
    if (corners[f][0] < 0) continue;
    const Eigen::Vector3d a = at(corners[f][0]);
    normal[f] = (at(corners[f][1]) - a).cross(at(corners[f][2]) - a);
    squared[f] = normal[f].squaredNorm();
  }

  // Each face's unit normal and weight / |n| once (a face is in about three pairs); the same
  // operations on the same numbers as per pair, so the same bits.
  std::vector<Eigen::Vector3d> unit(face_count, Eigen::Vector3d::Zero());
  std::vector<double> scale(face_count, 0.0);
  for (size_t f = 0; f < face_count; ++f) {
    if (squared[f] == 0.0) continue;
    const double len = std::sqrt(squared[f]);
    unit[f] = normal[f] / len;
    scale[f] = weight / len;
  }

  // Per pair, 1 - n_f . n_g / (|n_f| |n_g|) and its derivative with respect to each raw normal:
  // d/dn_f = -(w - (u . w) u) / |n_f| with u, w the unit normals (and f, g swapped).
  std::vector<Eigen::Vector3d> dn(face_count, Eigen::Vector3d::Zero());
  for (const FacePair& pair : adjacency.pairs) {
    const size_t f = static_cast<size_t>(pair.faces[0]), g = static_cast<size_t>(pair.faces[1]);
    const double ff = squared[f], gg = squared[g];
    if (ff == 0.0 || gg == 0.0) {
      out.value += weight;
      continue;
    }
    const double cosine = normal[f].dot(normal[g]) / std::sqrt(ff * gg);
    out.value += weight * (1.0 - cosine);
    const Eigen::Vector3d& u = unit[f];
    const Eigen::Vector3d& w = unit[g];
    dn[f] -= scale[f] * (w - cosine * u);
    dn[g] -= scale[g] * (u - cosine * w);
  }

  // Through n = (b - a) x (c - a): dL/d(b - a) = (c - a) x G, dL/d(c - a) = G x (b - a).
  for (size_t f = 0; f < corners.size(); ++f) {
    if (corners[f][0] < 0 || squared[f] == 0.0) continue;
    const auto [ia, ib, ic] = corners[f];
    const Eigen::Vector3d a = at(ia);
    const Eigen::Vector3d e1 = at(ib) - a, e2 = at(ic) - a;
    const Eigen::Vector3d g1 = e2.cross(dn[f]), g2 = dn[f].cross(e1);
    grad.row(ib) += g1.transpose();
    grad.row(ic) += g2.transpose();
    grad.row(ia) -= (g1 + g2).transpose();
  }
  out.gradient = grad;
  return out;
}

LossValue L_normal(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) { return L_normal(V, face_adjacency(F)); }

}  // namespace atlas
