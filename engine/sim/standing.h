// The benchmark's one definition of a mesh that stands as placed (docs/protocol.md §3.8): the
// refinements' "already stands" early exits and the report's fallers and targets all decide with it.
#pragma once

namespace atlas {

/// TRD (over the 2 s run on the ground) below which a statically standable mesh stands.
constexpr double kStandingTrd = 0.02;

/// Whether a mesh stands as placed: statically standable (its centre of mass over the support
/// polygon of the 0.5 % band) and TRD below kStandingTrd.
inline bool stands_as_placed(double trd, bool standable_static) { return standable_static && trd < kStandingTrd; }

}  // namespace atlas
