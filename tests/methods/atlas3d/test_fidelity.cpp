// The fidelity term that stands in for SDS (L_laplacian, L_chamfer): zero at the input, central
// finite differences of both gradients on a generic mesh, translation behaviour, and the
// nearest-point grid behind L_chamfer against brute force.
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "methods/atlas3d/l_fidelity.h"
#include "methods/atlas3d/point_grid.h"
#include "tests/support/finite_difference.h"
#include "tests/support/generic_shapes.h"
#include "tests/support/shapes.h"

namespace atlas {
namespace {

using test::gradient_error;

/// The input (a generic sphere) and a moved copy of it: every vertex displaced independently.
struct Pair {
  Mesh input = test::perturbed(test::sphere(0.5, 2), 0.02, 5);
  Eigen::MatrixX3d moved = test::perturbed(input, 0.03, 11).V;
};

TEST(Fidelity, ZeroAtTheInput) {
  const Pair p;
  const FidelityReference ref = fidelity_reference(p.input.V, p.input.F);
  EXPECT_NEAR(L_laplacian(p.input.V, ref).value, 0, 1e-20);
  EXPECT_EQ(L_chamfer(p.input.V, ref).value, 0);
  EXPECT_EQ(L_chamfer(p.input.V, ref).gradient.cwiseAbs().maxCoeff(), 0);
}

TEST(Fidelity, LaplacianGradientMatchesCentralDifferences) {
  const Pair p;
  const FidelityReference ref = fidelity_reference(p.input.V, p.input.F);
  const LossValue l = L_laplacian(p.moved, ref);
  ASSERT_GT(l.value, 0);
  const double err = gradient_error(
      "L_laplacian", [&](const Eigen::MatrixX3d& V) { return L_laplacian(V, ref).value; }, l.gradient, p.moved, 1e-6);
  EXPECT_LT(err, 1e-6);
}

TEST(Fidelity, LaplacianEqualsEigensSparseProductsBitForBit) {
  // The one-pass loops must keep the refinement's results as they were with Eigen's products.
  const Pair p;
  const FidelityReference ref = fidelity_reference(p.input.V, p.input.F);
  const LossValue l = L_laplacian(p.moved, ref);
  const double scale = 1.0 / (double(p.moved.rows()) * ref.diagonal * ref.diagonal);
  const Eigen::MatrixX3d r = ref.L * p.moved - ref.delta0;
  const Eigen::MatrixX3d gradient = (2 * scale) * (ref.L.transpose() * r);
  EXPECT_EQ(l.value, scale * r.squaredNorm());
  for (Eigen::Index i = 0; i < gradient.rows(); ++i)
    for (int k = 0; k < 3; ++k) ASSERT_EQ(l.gradient(i, k), gradient(i, k)) << "vertex " << i << " coordinate " << k;
}

TEST(Fidelity, ChamferGradientMatchesCentralDifferences) {
  const Pair p;
  const FidelityReference ref = fidelity_reference(p.input.V, p.input.F);
  const LossValue l = L_chamfer(p.moved, ref);
  ASSERT_GT(l.value, 0);
  // h far below the gap between nearest and second-nearest distances: assignments do not switch.
  const double err = gradient_error(
      "L_chamfer", [&](const Eigen::MatrixX3d& V) { return L_chamfer(V, ref).value; }, l.gradient, p.moved, 1e-7);
  EXPECT_LT(err, 1e-5);
}

TEST(Fidelity, LaplacianIgnoresTranslationChamferDoesNot) {
  const Pair p;
  const FidelityReference ref = fidelity_reference(p.input.V, p.input.F);
  const Eigen::MatrixX3d shifted = p.input.V.rowwise() + Eigen::RowVector3d(0.1, -0.05, 0.2);
  EXPECT_NEAR(L_laplacian(shifted, ref).value, 0, 1e-20);
  EXPECT_GT(L_chamfer(shifted, ref).value, 0);
  // A pure translation t of every vertex: each nearest vertex is itself at most, so L <= |t|^2 / diag^2.
  EXPECT_LE(L_chamfer(shifted, ref).value, 0.0525 / (ref.diagonal * ref.diagonal) + 1e-15);
}

TEST(PointGrid, NearestMatchesBruteForce) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const Mesh s = test::perturbed(test::sphere(1.0, 3), 0.05, 2);
  const PointGrid grid(s.V);
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector3d q(2 * u(rng), 2 * u(rng), 2 * u(rng));  // inside and outside the grid's box
    Eigen::Index best = 0;
    (s.V.rowwise() - q.transpose()).rowwise().squaredNorm().minCoeff(&best);
    ASSERT_EQ(grid.nearest(q), best) << "query " << q.transpose();
    for (const Eigen::Index hint : {Eigen::Index(0), best, Eigen::Index(k % s.V.rows())})
      ASSERT_EQ(grid.nearest(q, hint), best) << "query " << q.transpose() << ", hint " << hint;
  }
}

TEST(PointGrid, QueriesNearTheirHintMatchBruteForceTiesIncluded) {
  // The refinement's queries: each vertex a little off its input copy, searched from its own
  // index. On a lattice (points on cell walls, exact ties at midpoints) and on a sphere, the
  // search that may stop after the query's own cell returns brute force's lowest nearest index.
  Eigen::MatrixX3d lattice(6 * 6 * 3, 3);
  int row = 0;
  for (int x = 0; x < 6; ++x)
    for (int y = 0; y < 6; ++y)
      for (int z = 0; z < 3; ++z) lattice.row(row++) << 0.25 * x, 0.25 * y, 0.25 * z;
  const Mesh sphere = test::perturbed(test::sphere(1.0, 3), 0.05, 2);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const Eigen::MatrixX3d* P : {static_cast<const Eigen::MatrixX3d*>(&lattice), &sphere.V}) {
    const PointGrid grid(*P);
    for (Eigen::Index i = 0; i < P->rows(); ++i) {
      for (const double step : {0.0, 1e-9, 1e-3, 0.02, 0.05, 0.08, 0.125})
        for (int k = 0; k < 8; ++k) {
          const Eigen::Vector3d q = P->row(i).transpose() + step * Eigen::Vector3d(u(rng), u(rng), u(rng));
          Eigen::Index best = 0;
          (P->rowwise() - q.transpose()).rowwise().squaredNorm().minCoeff(&best);
          ASSERT_EQ(grid.nearest(q, i), best) << "point " << i << ", step " << step;
        }
      // Half-way to a lattice neighbour: an exact tie between two points.
      const Eigen::Vector3d mid = P->row(i).transpose() + Eigen::Vector3d(0.125, 0, 0);
      Eigen::Index best = 0;
      (P->rowwise() - mid.transpose()).rowwise().squaredNorm().minCoeff(&best);
      ASSERT_EQ(grid.nearest(mid, i), best) << "midpoint of point " << i;
    }
  }
}

TEST(PointGrid, AHintKeepsTheLowerIndexOnTies) {
  // Duplicated points (a UV seam): the lower index wins whichever copy the search starts from.
  Eigen::MatrixX3d P(4, 3);
  P << 0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 1, 0;
  const PointGrid grid(P);
  const Eigen::Vector3d q(0.9, 0.05, 0);
  EXPECT_EQ(grid.nearest(q), 1);
  EXPECT_EQ(grid.nearest(q, 2), 1);
  EXPECT_EQ(grid.nearest(q, 3), 1);
}

}  // namespace
}  // namespace atlas
