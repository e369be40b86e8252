// The face sums with 4 lanes, compiled for AVX2 (without FMA, so no multiply-add is fused and each
// lane rounds as the 2-lane build does).
#include "engine/mesh/face_sums.h"

namespace atlas {

typedef double Lanes4 __attribute__((vector_size(32)));

FaceSums face_sums_avx2(const FaceSumInput& in) { return face_sums_lanes<Lanes4, 4>(in); }

}  // namespace atlas
