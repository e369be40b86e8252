#include "methods/atlas3d/pull_back.h"

#include <stdexcept>

namespace atlas {

Mesh blend(const Mesh& input, const Mesh& result, double alpha) {
  if (input.V.rows() != result.V.rows() || input.F != result.F)
    throw std::invalid_argument(result.source + ": a blend needs the input's vertices and faces");
  Mesh out = result;
  out.V = input.V + alpha * (result.V - input.V);
  return out;
}

PullBack pull_back(const Mesh& input, Mesh* result, const StandCheck& result_check, const PullBackSettings& settings,
                   const BlendJudge& judge) {
  PullBack pb;
  pb.check = result_check;
  if (settings.steps <= 0) return pb;
  double lo = 0, hi = 1;  // lo fails (the input is a faller), hi passes
  Mesh best;
  for (int s = 0; s < settings.steps; ++s) {
    const double mid = 0.5 * (lo + hi);
    Mesh candidate = blend(input, *result, mid);
    const StandCheck c = judge(candidate);
    ++pb.blends;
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
