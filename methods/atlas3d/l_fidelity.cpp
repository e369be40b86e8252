#include "methods/atlas3d/l_fidelity.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "engine/mesh/edge_graph.h"

namespace atlas {
namespace {

/// The uniform Laplacian of the edge graph of F on n vertices; an isolated vertex has a zero row.
Eigen::SparseMatrix<double> uniform_laplacian(const Eigen::MatrixX3i& F, Eigen::Index n) {
  const std::vector<std::pair<int, int>> edges = directed_edges(F);
  std::vector<int> degree(n, 0);
  for (const auto& e : edges) ++degree[e.first];
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(edges.size() + n);
  for (const auto& e : edges) t.emplace_back(e.first, e.second, 1.0 / degree[e.first]);
  for (Eigen::Index i = 0; i < n; ++i)
    if (degree[i] > 0) t.emplace_back(i, i, -1.0);
  Eigen::SparseMatrix<double> L(n, n);
  L.setFromTriplets(t.begin(), t.end());
  return L;
}

void check_rows(const Eigen::MatrixX3d& V, const FidelityReference& ref, const char* what) {
  if (V.rows() != ref.delta0.rows())
    throw std::invalid_argument(std::string(what) + ": V has " + std::to_string(V.rows()) + " rows, the reference " +
                                std::to_string(ref.delta0.rows()));
}

}  // namespace

FidelityReference fidelity_reference(const Eigen::MatrixX3d& V0, const Eigen::MatrixX3i& F) {
  if (V0.rows() == 0) throw std::invalid_argument("fidelity_reference: no vertices");
  if (F.size() > 0 && (F.minCoeff() < 0 || F.maxCoeff() >= V0.rows()))
    throw std::invalid_argument("fidelity_reference: F indexes a vertex outside V0");
  FidelityReference ref;
  ref.L = uniform_laplacian(F, V0.rows());
  ref.L_rows = ref.L;
  ref.delta0 = ref.L * V0;
  ref.grid0 = PointGrid(V0);
  const double d = (V0.colwise().maxCoeff() - V0.colwise().minCoeff()).norm();
  ref.diagonal = d > 0 ? d : 1.0;
  return ref;
}

LossValue L_laplacian(const Eigen::MatrixX3d& V, const FidelityReference& ref) {
  check_rows(V, ref, "L_laplacian");
  const double scale = 1.0 / (double(V.rows()) * ref.diagonal * ref.diagonal);
  // r = L V - L V0 and the gradient 2 scale L^T r, each in one pass over L's nonzeros for all three
  // coordinates (L by rows, then by columns), vertices and residuals read row by row. Every sum
  // runs in the order of Eigen's sparse products, so the result is theirs bit for bit.
  using Rows = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  const Eigen::Index n = V.rows();
  const Rows P = V;
  Rows r(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    double x = 0, y = 0, z = 0;
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(ref.L_rows, i); it; ++it) {
      const double w = it.value();
      const Eigen::Index k = it.index();
      x += w * P(k, 0);
      y += w * P(k, 1);
      z += w * P(k, 2);
    }
    r(i, 0) = x - ref.delta0(i, 0);
    r(i, 1) = y - ref.delta0(i, 1);
    r(i, 2) = z - ref.delta0(i, 2);
  }
  LossValue out;
  out.value = scale * Eigen::MatrixX3d(r).squaredNorm();
  out.gradient.resize(n, 3);
  const double s = 2 * scale;
  for (Eigen::Index i = 0; i < n; ++i) {
    double x = 0, y = 0, z = 0;
    for (Eigen::SparseMatrix<double>::InnerIterator it(ref.L, i); it; ++it) {
      const double w = s * it.value();
      const Eigen::Index k = it.index();
      x += w * r(k, 0);
      y += w * r(k, 1);
      z += w * r(k, 2);
    }
    out.gradient(i, 0) = x;
    out.gradient(i, 1) = y;
    out.gradient(i, 2) = z;
  }
  return out;
}

ChamferPairs chamfer_pairs(const Eigen::MatrixX3d& V, const FidelityReference& ref) {
  check_rows(V, ref, "chamfer_pairs");
  const Eigen::MatrixX3d& Y = ref.grid0.points();
  ChamferPairs p;
  p.to_input.resize(V.rows());
  // Vertex i moved from input vertex i, so each search starts from its own index.
  for (Eigen::Index i = 0; i < V.rows(); ++i) p.to_input[i] = ref.grid0.nearest(V.row(i).transpose(), i);
  const PointGrid grid(V);
  p.to_moved.resize(Y.rows());
  for (Eigen::Index j = 0; j < Y.rows(); ++j) p.to_moved[j] = grid.nearest(Y.row(j).transpose(), j);
  return p;
}

LossValue L_chamfer(const Eigen::MatrixX3d& V, const FidelityReference& ref, const ChamferPairs& pairs) {
  check_rows(V, ref, "L_chamfer");
  const Eigen::MatrixX3d& Y = ref.grid0.points();
  if (pairs.to_input.size() != size_t(V.rows()) || pairs.to_moved.size() != size_t(Y.rows()))
    throw std::invalid_argument("L_chamfer: the pairs were made for other meshes");
  const double n = double(V.rows()), m = double(Y.rows());
  const double scale = 0.5 / (ref.diagonal * ref.diagonal);
  LossValue out;
  out.gradient = Eigen::MatrixX3d::Zero(V.rows(), 3);
  // V to V0: each moving vertex against its nearest input vertex.
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const Eigen::RowVector3d d = V.row(i) - Y.row(pairs.to_input[i]);
    out.value += scale * d.squaredNorm() / n;
    out.gradient.row(i) += (2 * scale / n) * d;
  }
  // V0 to V: each input vertex pulls its nearest moving vertex.
  for (Eigen::Index j = 0; j < Y.rows(); ++j) {
    const Eigen::Index i = pairs.to_moved[j];
    const Eigen::RowVector3d d = V.row(i) - Y.row(j);
    out.value += scale * d.squaredNorm() / m;
    out.gradient.row(i) += (2 * scale / m) * d;
  }
  return out;
}

LossValue L_chamfer(const Eigen::MatrixX3d& V, const FidelityReference& ref) {
  return L_chamfer(V, ref, chamfer_pairs(V, ref));
}

}  // namespace atlas
