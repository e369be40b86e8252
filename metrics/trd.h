// Time-averaged rotation deviation, Atlas3D eq. (8) (docs/protocol.md §3.1).
#pragma once

#include "engine/sim/simulate.h"

namespace atlas {

/// TRD = (1/T) integral_0^T ||R(t) z - R(0) z|| dt by the right-endpoint rule over the
/// trajectory's samples t_k = k * sample_dt, k = 1..N (0.02 s over 2 s: 100 samples). In [0, 2].
double trd(const Trajectory& traj);

}  // namespace atlas
