#include "methods/atlas3d/pull_back.h"

#include <stdexcept>

#include <Eigen/Geometry>

namespace atlas {
namespace {

/// The face's (unnormalised) normal in V.
Eigen::Vector3d face_normal(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, Eigen::Index f) {
  const Eigen::Vector3d a = V.row(F(f, 0)).transpose();
  return (V.row(F(f, 1)).transpose() - a).cross(V.row(F(f, 2)).transpose() - a);
}

}  // namespace

bool blend_folds_a_face(const Mesh& input, const Mesh& result, const Mesh& b) {
  for (Eigen::Index f = 0; f < b.F.rows(); ++f) {
    const Eigen::Vector3d from = face_normal(input.V, input.F, f), to = face_normal(result.V, result.F, f);
    if (!(from.dot(to) > 0)) continue;  // the result turned it over (or an end is degenerate): not the blend's doing
    const Eigen::Vector3d n = face_normal(b.V, b.F, f);
    if (n.dot(from) <= 0 && n.dot(to) <= 0) return true;
  }
  return false;
}

Mesh blend(const Mesh& input, const Mesh& result, double alpha) {
  if (input.V.rows() != result.V.rows() || input.F.rows() != result.F.rows() || input.F != result.F)
    throw std::invalid_argument(result.source + ": a blend needs the input's vertices and faces");
  Mesh out = result;
  out.V = input.V + alpha * (result.V - input.V);
  return out;
}

PullBack pull_back(const Mesh& input, Mesh* result, const StandCheck& result_check, const PullBackSettings& settings,
                   const BlendCheck& check_blend) {
  PullBack pb;
  pb.check = result_check;
  if (settings.steps <= 0) return pb;
  double lo = 0, hi = 1;  // lo fails (the input is a faller), hi passes
  Mesh best;
  for (int s = 0; s < settings.steps; ++s) {
    const double mid = 0.5 * (lo + hi);
    Mesh candidate = blend(input, *result, mid);
    ++pb.blends;
    if (blend_folds_a_face(input, *result, candidate)) {
      ++pb.folded;
      lo = mid;
      continue;
    }
    const StandCheck c = check_blend(candidate);
    if (c.passed) {
      hi = mid;
      pb.check = c;
      best = std::move(candidate);
    } else {
      lo = mid;
    }
  }
  if (hi < 1) {
    pb.alpha = hi;
    *result = std::move(best);
  }
  return pb;
}

}  // namespace atlas
