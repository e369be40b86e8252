// Central finite differences of a scalar function of the vertex positions, shared by every
// gradient test of the methods.
#pragma once

#include <cstdio>
#include <functional>
#include <string>

#include <Eigen/Core>
#include <gtest/gtest.h>

namespace atlas::test {

/// A loss as a function of the vertex positions (#V by 3).
using VertexLoss = std::function<double(const Eigen::MatrixX3d&)>;

/// (L(V + h e) - L(V - h e)) / 2h for every vertex coordinate e: #V by 3.
inline Eigen::MatrixX3d central_difference(const VertexLoss& loss, Eigen::MatrixX3d V, double h) {
  Eigen::MatrixX3d g(V.rows(), 3);
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    for (int k = 0; k < 3; ++k) {
      const double x = V(i, k);
      V(i, k) = x + h;
      const double up = loss(V);
      V(i, k) = x - h;
      const double down = loss(V);
      V(i, k) = x;
      g(i, k) = (up - down) / (2 * h);
    }
  return g;
}

/// Largest entry error of `g` against `fd`, relative to the largest finite-difference entry.
inline double relative_error(const Eigen::MatrixX3d& g, const Eigen::MatrixX3d& fd) {
  return (g - fd).cwiseAbs().maxCoeff() / fd.cwiseAbs().maxCoeff();
}

/// relative_error of an analytic `gradient` against central_difference(loss, V, h), printed and
/// recorded in the test's properties under `what`.
inline double gradient_error(const char* what, const VertexLoss& loss, const Eigen::MatrixX3d& gradient,
                             const Eigen::MatrixX3d& V, double h) {
  const double error = relative_error(gradient, central_difference(loss, V, h));
  std::printf("[ fd       ] %s: max relative gradient error %.3e\n", what, error);
  ::testing::Test::RecordProperty(what, std::to_string(error));
  return error;
}

}  // namespace atlas::test
