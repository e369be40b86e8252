// Atlas3D's refinement loop (refine_atlas3d) as named steps, on the model of Ceres'
// TrustRegionMinimizer: run() is the loop, each step a method, the loop's state members. One
// iteration: evaluate the terms (in two halves on the task pool), check the fidelity budget, sum
// the terms, handle L_stand (backtrack, adapt T), test the stop rule, take the Adam step.
#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <string>

#include <Eigen/SparseCholesky>

#include "engine/mesh/mesh.h"
#include "engine/sim/build_sim_model.h"
#include "methods/atlas3d/adam.h"
#include "methods/atlas3d/guidance.h"
#include "methods/atlas3d/l_fidelity.h"
#include "methods/atlas3d/l_normal.h"
#include "methods/atlas3d/l_stand.h"
#include "methods/atlas3d/loss_value.h"
#include "methods/atlas3d/refine_config.h"
#include "methods/refine_log.h"
#include "metrics/surface_distance.h"

namespace atlas {

/// Why the loop ended, with the values its one formatter (describe) writes into the log.
struct StopReason {
  enum class Kind {
    kAlreadyStands,    ///< the input stands as placed (stands_as_placed): returned unchanged
    kStands,           ///< the stop rule held on stop_checks L_stand iterations
    kBudgetExhausted,  ///< the fidelity budget was exceeded with no backoff left
    kIterationLimit,   ///< `iterations` steps taken
  } kind = Kind::kIterationLimit;
  double trd = 0;      ///< kAlreadyStands: the input's TRD over 2 s
  double stand = 0;    ///< kAlreadyStands: L_stand(T_max) of the input
  double stable = 0;   ///< kAlreadyStands: its L_stable
  double chamfer = 0;  ///< kBudgetExhausted: the measure that exceeded the budget
  int iteration = 0;   ///< kStands, kBudgetExhausted: the iteration it ended on
  int returned = 0;    ///< kBudgetExhausted: the iteration whose vertices are returned
  int backoffs = 0;    ///< kBudgetExhausted: backoffs taken before
  bool worse = false;  ///< the result turned further after T_max than the input: returned unchanged
  double worse_result = 0, worse_input = 0;  ///< with `worse`: their L_stand(T_max)
};

/// The log's text of `why`, under config `c`.
std::string describe(const StopReason& why, const RefineConfig& c);

/// One run of the loop on one input; see refine_atlas3d for what it computes.
class Atlas3dLoop {
 public:
  /// The loop on `upright` under `config`, with `guidance` (SDS's stand-in) and `log` (may be null).
  Atlas3dLoop(const Mesh& upright, const RefineConfig& config, Guidance& guidance, RefineLog* log);

  /// Runs to the stop rule, the budget or the iteration limit; returns the refined mesh.
  Mesh run();

 private:
  using Clock = std::chrono::steady_clock;
  using Timings = std::map<std::string, double>;
  /// An iteration's terms, each a function of the vertices alone.
  struct Terms {
    LossValue stable, margin, normal, b_lap, laplacian, chamfer, guided, stand;
    double budget = 0;  ///< the fidelity budget's measure, when due
  };
  /// The iterate with the lowest L_stand at the current T (backtracking's target).
  struct BestAtT {
    double T = -1, value = 0;
    Eigen::MatrixX3d V, U, stand_gradient;
  };
  enum class Budget { kWithin, kBackedOff, kExhausted };

  // Steps, in the order an iteration takes them.
  bool already_stands();                                    ///< the skip test before iteration 0
  void prepare_step();                                      ///< Adam and (smooth steps) the factored smoothing operator
  void evaluate_terms(int it);                              ///< every term due at `it`, in two halves on the task pool
  Budget check_budget(int it);                              ///< the fidelity budget: within, backed off, or exhausted
  void add_terms(IterationRecord& rec);                     ///< the weighted terms into rec and the gradient
  bool handle_stand(IterationRecord& rec);                  ///< L_stand: true when it overshot and the loop backtracked
  double step_size(int it) const;                           ///< Adam's lr at `it`
  bool stop_rule_met() const;                               ///< stop_checks consecutive passing L_stand iterations
  void take_step(double lr);                                ///< the Adam step (on U with smooth steps)
  Mesh not_worse(StopReason why);                           ///< the result, or the input when the result fell further
  void finish(const StopReason& why);                       ///< the stop reason and the time into the log
  void emit(IterationRecord& rec);                          ///< the iteration's record into the log, stamped
  LossValue stand_of(const Eigen::MatrixX3d& X, double T);  ///< L_stand of X placed on the ground
  /// f(), its wall time added to `times` (when not null) under `name`.
  template <typename F>
  auto timed(Timings* times, const char* name, F&& f);

  // The inputs.
  const Mesh& upright_;
  const RefineConfig& c_;
  Guidance& guidance_;
  RefineLog* log_;
  Timings* times_;
  Clock::time_point start_;
  // Fixed for the run.
  Mesh cur_;  ///< the iterate (its V is the optimised vertices)
  FidelityReference ref_;
  FaceAdjacency adjacency_;
  StandSettings stand_;
  CandidateLayout stand_layout_;  ///< L_stand's candidate clustering, refit from one call to the next
  AdamSettings adam_settings_;
  std::unique_ptr<Adam> adam_;
  bool smooth_ = false;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> smoothing_;
  Eigen::MatrixX3d U_;                                  ///< with smooth steps, (I + smoothing K) V
  std::unique_ptr<SurfaceReference> budget_reference_;  ///< the input's surface, prepared on first use
  // The loop's state.
  double stand_input_ = -1;  ///< L_stand(T_max) of the input, once simulated
  double T_ = 0;
  int passed_ = 0;  ///< consecutive L_stand iterations meeting the stop rule
  Eigen::MatrixX3d G_;
  ChamferPairs pairs_;
  Eigen::MatrixX3d stand_gradient_;                   ///< the last L_stand's, weighted
  Eigen::MatrixX3d within_budget_, within_budget_U_;  ///< the last iterate measured within the budget
  int within_budget_iteration_ = 0;
  int backoffs_ = 0;
  double backoff_lr_ = 1, fidelity_ = 1;  ///< the backoffs' factors on lr and the fidelity weights
  BestAtT best_;
  double lr_scale_ = 1;  ///< backtracking's factor on lr, reset when T grows
  bool budget_due_ = false, stand_due_ = false;
  Terms terms_;
};

}  // namespace atlas
