// The settings of Atlas3D's refinement loop in post-processing mode, and their JSON config file.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "methods/atlas3d/l_b_lap.h"
#include "methods/atlas3d/l_margin.h"
#include "methods/atlas3d/l_stable.h"
#include "methods/atlas3d/pull_back.h"
#include "methods/atlas3d/stand_check.h"

namespace atlas {

/// Weights of the loop's objective. Adam is invariant to a common scale of the gradient (up to eps),
/// so only the ratios matter. stand and stable are the paper's 1e5 (docs/protocol.md §5.7); normal 2e3 and b-lap
/// 2e6 are the paper's 1e4 and 1e7 divided by 5, i.e. stand and stable at 5e5 (the top of the
/// paper's range 1e5 to 5e5) against the paper's normal and b-lap: tuned on the corpus's falling
/// meshes, where at the paper's ratios the smoothness and fidelity terms win before they stand.
/// guidance stands for SDS (weight 1 in the paper). laplacian and chamfer are the fidelity term's
/// (ours; chamfer 6e5, three times laplacian). margin is L_margin's (ours; 0: not evaluated).
struct RefineWeights {
  double normal = 2e3;
  double stand = 1e5;
  double stable = 1e5;
  double b_lap = 2e6;
  double laplacian = 2e5;
  double chamfer = 6e5;
  double guidance = 1;
  double margin = 0;
};

/// The flattened base (ours, issue 35 §3), tried when no attempt passes the check: the input's
/// vertices below z_min + h are raised onto that plane (flatten_below), for h = k / steps x
/// max_height_fraction x its height, k = 1..steps, smallest first, and the first flattening that
/// stands as placed and passes the check with the pull-back's room (its success and margin) is
/// returned. A smooth body balanced on a point (an egg on its tip) stands on the disc this makes,
/// where the loop's own moves grow a thin prop or fail. 0 steps: off.
struct FlattenSettings {
  int steps = 25;
  double max_height_fraction = 0.05;
};

/// Everything the loop uses; every field has a default, and to_json writes all of them.
struct RefineConfig {
  RefineWeights weights;
  int iterations = 1000;         ///< most Adam steps (the stop rule usually ends the loop earlier)
  int chamfer_pairs_every = 10;  ///< L_chamfer's nearest-vertex pairs are searched anew every this many iterations
  /// Coarse meshes (ours): when no attempt on an input of fewer vertices than this passes the
  /// check, the attempts run again on its midpoint subdivision (subdivide_midpoint, at most 4
  /// levels, until it has at least this many): the same surface, its vertices keeping their indices,
  /// new ones appended with interpolated UVs; the best result of all is returned and the log's
  /// `changes` says which. 0: never. (300: tuned on the tuning part; at 1000, flat bottoms of light
  /// bodies gained so many contact vertices that L_stand's explicit penalty contact became unstable.)
  int subdivide_below = 300;
  // Adam: lr is a length in vertex space, lr_fraction times the input's bounding-box diagonal.
  // eps_relative: coordinates whose gradient is well below that fraction of the largest move in
  // proportion to it rather than by a full step (AdamSettings; docs/tuning-log.md gives the measurements).
  double lr_fraction = 1e-3;
  double beta1 = 0.9, beta2 = 0.99, eps = 1e-15, eps_relative = 5e-3;
  /// Smooth steps (Nicolet et al. 2021, "Large steps in inverse rendering of geometry"): Adam acts
  /// on u = (I + smoothing K) V, K the combinatorial Laplacian of the edge graph (degree - adjacency),
  /// and V = (I + smoothing K)^-1 u, with one second moment for all coordinates (their uniform
  /// Adam), so a push on one vertex moves a smooth patch around it (at smoothing 4 its step falls
  /// by about a fifth per ring of edges). 0: plain Adam on V.
  double smoothing = 0;
  /// lr decays geometrically over `iterations` to lr_decay times its first value (1: constant).
  double lr_decay = 1;
  // L_stand and the authors' adaptive simulation time.
  int stand_every = 10;              ///< L_stand evaluated on iterations 0, 10, 20, ...
  bool stand_reuse_gradient = true;  ///< true: its last gradient is applied on every iteration (ours: ten
                                     ///< times the push); false: on those iterations only (the authors')
  double T_min = 0.5;                ///< s, the first L_stand's T
  double T_max = 2.0;                ///< s
  double T_step = 0.1;               ///< s, added after an L_stand below T_adapt_below while T < T_max
  double T_adapt_below = 1e-3;
  /// Backtracking (ours): an L_stand above stand_backtrack times the lowest one seen at the same T
  /// (and above the bar that T must pass: T_adapt_below, or stop_stand_below at T_max) means the
  /// last steps overshot. The loop goes back to that lowest iterate, restarts Adam and multiplies
  /// lr by stand_backtrack_lr, until T next grows (lr is then restored). 0: off (the authors' loop).
  double stand_backtrack = 0;
  double stand_backtrack_lr = 0.5;
  double dt = 1e-3;  ///< s
  /// The stable-step fallback (docs/protocol.md §2.9): an attempt whose L_stand is flagged
  /// integration_unstable at dt runs again at the input's stable step, and so does every later
  /// attempt; the check's runs fall back as PlacedBody::record does. false: such an attempt fails.
  bool dt_fallback = true;
  std::string profile = "atlas3d";
  // Stop rule, checked on L_stand iterations.
  double stop_stand_below = 1e-4;  ///< stop when L_stand at T_max is below this and L_stable is 0 ...
  int stop_checks = 1;             ///< ... on this many consecutive L_stand iterations
  /// Before iteration 0: an input that stands as placed (engine/sim/standing.h: statically
  /// standable and TRD below 0.02, the report's definition) is returned as is.
  bool skip_if_standing = true;
  /// Fidelity budget: every chamfer_budget_every iterations the symmetric surface Chamfer distance
  /// to the input (metrics/surface_distance, chamfer_budget_samples samples a side) is measured; when
  /// it exceeds this fraction of the diagonal the loop stops and returns the last measured iterate
  /// within it. 0: no budget. (0.009: the report's 20000-sample measure is within 1 %.)
  double chamfer_budget = 0.009;
  int chamfer_budget_every = 20;
  int chamfer_budget_samples = 4000;
  /// Budget backoffs (ours): a measure above the budget, while fewer than this many backoffs were
  /// taken, sends the loop back to the last iterate within it with a fresh Adam, lr times
  /// budget_backoff_lr and the fidelity weights (laplacian, chamfer) times budget_backoff_fidelity,
  /// for the rest of the attempt, instead of stopping. 0: the budget stops the loop at once.
  int budget_backoffs = 0;
  double budget_backoff_lr = 0.5;
  double budget_backoff_fidelity = 4;
  StableSettings stable;
  /// L_margin's target and support band; with weights.margin > 0 the stop rule also asks L_margin = 0.
  MarginSettings margin;
  BLapSettings b_lap;
  /// Restarts (ours): a result that fails `check` is refined again from the input under the next
  /// of `restarts`, each a partial config over this one (it may not hold "restarts" itself). The
  /// first attempt that passes is returned; when none does, the one that stands best (success,
  /// then TRD). An attempt whose iterate the simulation cannot step (integration_unstable) fails
  /// with that reason. The second attempt backtracks on L_stand, weighs L_stable 5e5 and L_margin
  /// 1e5 and may take 2000 iterations; the third weighs L_stable 5e5 and L_margin 1e5, may take
  /// 4000 iterations and backs off from the fidelity budget 8 times (lr x 0.7, fidelity x 2 each
  /// time) instead of stopping at it. (L_margin's weight: tuned on the tuning part, docs/tuning-log.md.)
  std::vector<nlohmann::json> restarts = {
      nlohmann::json{{"iterations", 2000},
                     {"stand", {{"backtrack", 10.0}}},
                     {"weights", {{"stable", 5e5}, {"margin", 1e5}}},
                     {"pull_back", {{"steps", 4}}}},
      nlohmann::json{{"iterations", 4000},
                     {"stop", {{"budget_backoffs", 8}, {"budget_backoff_lr", 0.7}, {"budget_backoff_fidelity", 2.0}}},
                     {"weights", {{"stable", 5e5}, {"margin", 1e5}}},
                     {"pull_back", {{"steps", 4}}}}};
  StandCheckSettings check;
  FlattenSettings flatten;
  /// Pull-back (ours): an attempt whose result passes `check` is moved back toward its input,
  /// input + alpha (result - input), to the smallest alpha found by `pull_back.steps` bisection
  /// halvings whose blend still passes the check, with a perturbation success of at least
  /// `pull_back.success_at_least`, and keeps a static margin of at least
  /// `pull_back.margin_at_least` rad (0 steps: off).
  PullBackSettings pull_back;
};

/// The config of restart `k` (0-based) of `base`: base with restarts[k] over it and no restarts of
/// its own. Throws std::invalid_argument naming `source` and the restart for a bad key or value.
RefineConfig restart_config(const RefineConfig& base, size_t k, const std::string& source = "config");

/// The config in `j` over the defaults. Throws std::invalid_argument naming `source` (the file)
/// and the key for an unknown key, a value of the wrong type or out of range.
RefineConfig refine_config_from_json(const nlohmann::json& j, const std::string& source);

/// Every value of `config`, in the file's layout (readable back by refine_config_from_json).
nlohmann::json to_json(const RefineConfig& config);

}  // namespace atlas
