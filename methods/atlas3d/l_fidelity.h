// The fidelity term that stands in for SDS in post-processing mode (paper Fig. 7e): keep the
// refined surface close to the input. Two parts, both with their gradient with respect to every
// vertex and both divided by the input's squared bounding-box diagonal (dimensionless, so their
// weights do not depend on the mesh's units):
//   L_laplacian  keeps the local shape: uniform Laplacian coordinates against the input's;
//   L_chamfer    keeps the surface where it was: symmetric squared Chamfer distance between the
//                vertex sets (nearest vertex, not nearest surface point: exact and cheap; the
//                report's metrics/surface_distance measures the true surfaces).
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "methods/atlas3d/loss_value.h"
#include "methods/atlas3d/point_grid.h"

namespace atlas {

/// What the fidelity term compares against, built once from the input mesh.
struct FidelityReference {
  Eigen::SparseMatrix<double> L;  ///< #V by #V uniform Laplacian: (L V)_i = mean of i's neighbours - x_i
  Eigen::SparseMatrix<double, Eigen::RowMajor> L_rows;  ///< the same L stored row by row
  Eigen::MatrixX3d delta0;                              ///< #V by 3 Laplacian coordinates L V0 of the input
  PointGrid grid0;                                      ///< the input's vertices V0, for nearest-vertex queries
  double diagonal = 1;                                  ///< bounding-box diagonal of V0 (the normaliser), m
};

/// The reference of the input V0 (#V by 3) with faces F (#F by 3); neighbours are along edges of F.
FidelityReference fidelity_reference(const Eigen::MatrixX3d& V0, const Eigen::MatrixX3i& F);

/// L_laplacian = (1 / (#V diag^2)) sum_i ||(L V)_i - (L V0)_i||^2 and its gradient (#V by 3).
/// Zero at V0 and under any translation of V0; a quadratic form in V.
LossValue L_laplacian(const Eigen::MatrixX3d& V, const FidelityReference& reference);

/// Who is nearest to whom in L_chamfer: for each row of V its nearest input vertex, and for each
/// input vertex its nearest row of V.
struct ChamferPairs {
  std::vector<Eigen::Index> to_input;  ///< #V: nearest vertex of V0 to x_i
  std::vector<Eigen::Index> to_moved;  ///< #V0: nearest row of V to y_j
};

/// The nearest-vertex pairs of V (#V by 3) and the reference's V0 (grid searches, exact).
ChamferPairs chamfer_pairs(const Eigen::MatrixX3d& V, const FidelityReference& reference);

/// L_chamfer with the pairs held fixed (a quadratic in V): the loop refreshes the pairs every few
/// iterations, since the searches cost far more than the sums.
LossValue L_chamfer(const Eigen::MatrixX3d& V, const FidelityReference& reference, const ChamferPairs& pairs);

/// L_chamfer = (1 / (2 diag^2)) [ mean_i min_j ||x_i - y_j||^2 + mean_j min_i ||y_j - x_i||^2 ],
/// x the rows of V, y those of V0, and its gradient (#V by 3), exact wherever the nearest
/// vertices are unique (piecewise quadratic). Zero at V0.
LossValue L_chamfer(const Eigen::MatrixX3d& V, const FidelityReference& reference);

}  // namespace atlas
