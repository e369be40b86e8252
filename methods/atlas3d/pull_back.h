// The pull-back (ours): a refinement result that stands is moved back toward its input along the
// straight line between them, as far as it still stands, so that it changes no more of the shape
// than it has to.
#pragma once

#include <functional>

#include "engine/mesh/mesh.h"
#include "methods/atlas3d/stand_check.h"

namespace atlas {

/// How far back a result is pulled.
struct PullBackSettings {
  int steps = 0;                  ///< bisection halvings of alpha's interval (0: off)
  double margin_at_least = 0.05;  ///< rad, the static margin a pulled-back blend must keep
  /// A blend must also pass the check's perturbation trials with room: a success rate of at least
  /// this (the check asks 0.95 of its 20 trials; the benchmark draws 100 others).
  double success_at_least = 1.0;
};

/// Where the pull-back ended, and what it measured there.
struct PullBack {
  double alpha = 1;  ///< the blend returned: input + alpha (result - input); 1: the result itself
  int blends = 0;    ///< blends made
  int folded = 0;    ///< of them, blends refused unchecked because a face folded over
  StandCheck check;  ///< the check's measurements of the blend returned (of the result when alpha = 1)
};

/// Checks a blend: its stand check, with `passed` false when it must not be returned.
using BlendCheck = std::function<StandCheck(const Mesh& blend)>;

/// The blend input.V + alpha (result.V - input.V) (same faces, the result's other fields).
/// Throws std::invalid_argument when the two do not have the same vertex count and faces.
Mesh blend(const Mesh& input, const Mesh& result, double alpha);

/// Whether some face that input and result both face the same way (their normals' dot product
/// positive) has, in their blend `b`, a normal pointing against (or perpendicular to) both: the
/// blend folds it over or flattens it, which neither end does (a face's normal is quadratic in
/// alpha). A face the result itself turned over is not counted.
bool blend_folds_a_face(const Mesh& input, const Mesh& result, const Mesh& b);

/// Bisects alpha over (0, 1] `settings.steps` times between the input (taken as failing) and
/// `result` (passing, measured as `result_check`), and writes to *result the smallest blend on
/// the bisection's path that `check_blend` passes (the smallest passing alpha overall when passing is
/// monotone in alpha). A blend that folds a face fails unchecked. input and *result must have the
/// same faces.
PullBack pull_back(const Mesh& input, Mesh* result, const StandCheck& result_check, const PullBackSettings& settings,
                   const BlendCheck& check_blend);

}  // namespace atlas
