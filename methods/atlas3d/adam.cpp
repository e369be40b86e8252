#include "methods/atlas3d/adam.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace atlas {

Adam::Adam(Eigen::Index rows, const AdamSettings& settings)
    : s_(settings), m_(Eigen::MatrixX3d::Zero(rows, 3)), v_(Eigen::MatrixX3d::Zero(rows, 3)) {}

void Adam::step(Eigen::MatrixX3d& X, const Eigen::MatrixX3d& G) {
  if (X.rows() != m_.rows() || G.rows() != m_.rows())
    throw std::invalid_argument("Adam: expected " + std::to_string(m_.rows()) + " rows, got X " +
                                std::to_string(X.rows()) + " and G " + std::to_string(G.rows()));
  ++t_;
  m_ = s_.beta1 * m_ + (1 - s_.beta1) * G;
  v_ = s_.beta2 * v_ + (1 - s_.beta2) * G.cwiseAbs2();
  const double c1 = 1 - std::pow(s_.beta1, t_), c2 = 1 - std::pow(s_.beta2, t_);
  const double largest = std::sqrt(v_.maxCoeff() / c2);
  const double eps = s_.eps + (s_.eps_relative > 0 ? s_.eps_relative * largest : 0.0);
  if (s_.uniform)
    X.array() -= s_.lr * (m_.array() / c1) / (largest + eps);
  else
    X.array() -= s_.lr * (m_.array() / c1) / ((v_.array() / c2).sqrt() + eps);
}

void Adam::restart() {
  m_.setZero();
  v_.setZero();
  t_ = 0;
}

}  // namespace atlas
