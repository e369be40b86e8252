#include "methods/atlas3d/atlas3d_loop.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <stdexcept>
#include <utility>
#include <vector>

#include "engine/mesh/edge_graph.h"
#include "engine/mesh/mass_properties.h"
#include "engine/mesh/place_upright.h"
#include "engine/parallel/task_pool.h"
#include "engine/sim/build_sim_model.h"
#include "engine/sim/placed_body.h"
#include "engine/sim/standing.h"
#include "methods/atlas3d/l_b_lap.h"
#include "methods/atlas3d/l_margin.h"
#include "methods/atlas3d/l_stable.h"
#include "methods/atlas3d/refine_atlas3d.h"
#include "metrics/static_stability.h"
#include "metrics/trd.h"

namespace atlas {
namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// printf into a string.
std::string formatted(const char* format, ...) {
  va_list args;
  va_start(args, format);
  va_list again;
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  std::string out(static_cast<size_t>(std::max(n, 0)), '\0');
  std::vsnprintf(out.data(), out.size() + 1, format, again);
  va_end(again);
  return out;
}

/// I + lambda K, K = degree - adjacency of the edge graph of F on n vertices (symmetric positive
/// definite for lambda >= 0).
Eigen::SparseMatrix<double> smoothing_operator(const Eigen::MatrixX3i& F, Eigen::Index n, double lambda) {
  const std::vector<std::pair<int, int>> edges = directed_edges(F);
  std::vector<double> degree(static_cast<size_t>(n), 0.0);
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(edges.size() + static_cast<size_t>(n));
  for (const auto& [i, j] : edges) {
    degree[static_cast<size_t>(i)] += 1;
    t.emplace_back(i, j, -lambda);
  }
  for (Eigen::Index i = 0; i < n; ++i) t.emplace_back(i, i, 1.0 + lambda * degree[static_cast<size_t>(i)]);
  Eigen::SparseMatrix<double> M(n, n);
  M.setFromTriplets(t.begin(), t.end());
  return M;
}

/// The budget's Chamfer distance of `iterate` from the input over `diagonal`, where it decides
/// anything: when the search-free bound already lies within `budget` (with a margin far above
/// rounding), that bound is returned, and the comparison with the budget comes out as the exact
/// value's would.
double budget_measure(const SurfaceReference& input, const Mesh& iterate, double budget, double diagonal) {
  const double bound = input.chamfer_bound(iterate) / diagonal;
  if (bound <= budget * (1 - 1e-6)) return bound;
  return input.distance_to(iterate).chamfer / diagonal;
}

}  // namespace

std::string describe(const StopReason& why, const RefineConfig& c) {
  std::string text;
  switch (why.kind) {
    case StopReason::Kind::kAlreadyStands:
      return formatted(
          "already stands: TRD %.4f < %g over 2 s and statically standable (docs/protocol.md §3.8; L_stand(T_max "
          "= %g s) = %.3g, L_stable = %.3g); returned unchanged",
          why.trd, kStandingTrd, c.T_max, why.stand, why.stable);
    case StopReason::Kind::kStands:
      text =
          formatted("stands: L_stand(T_max) < %g and L_stable = 0%s on %d check(s), iteration %d", c.stop_stand_below,
                    c.weights.margin != 0 ? " and L_margin = 0" : "", c.stop_checks, why.iteration);
      break;
    case StopReason::Kind::kBudgetExhausted:
      text = formatted(
          "fidelity budget: Chamfer %.4g of the diagonal > %g at iteration %d%s; returned iteration %d's vertices",
          why.chamfer, c.chamfer_budget, why.iteration,
          why.backoffs > 0 ? (" after " + std::to_string(why.backoffs) + " backoff(s)").c_str() : "", why.returned);
      break;
    case StopReason::Kind::kIterationLimit:
      text = "iteration limit (" + std::to_string(c.iterations) + ")";
      break;
  }
  if (why.worse)
    text += formatted("; L_stand(T_max) %.3g is above the input's %.3g: returned unchanged", why.worse_result,
                      why.worse_input);
  return text;
}

template <typename F>
auto Atlas3dLoop::timed(Timings* times, const char* name, F&& f) {
  const auto t0 = Clock::now();
  auto r = f();
  if (times != nullptr) (*times)[name] += since(t0);
  return r;
}

Atlas3dLoop::Atlas3dLoop(const Mesh& upright, const RefineConfig& config, Guidance& guidance, RefineLog* log)
    : upright_(upright),
      c_(config),
      guidance_(guidance),
      log_(log),
      times_(log != nullptr ? &log->timings : nullptr),
      start_(Clock::now()),
      cur_(upright) {
  if (upright.V.rows() == 0 || upright.F.rows() == 0)
    throw std::invalid_argument(upright.source + ": nothing to refine (no vertices or faces)");
  ref_ = timed(times_, "setup", [&] { return fidelity_reference(upright.V, cur_.F); });
  adjacency_ = timed(times_, "setup", [&] { return face_adjacency(cur_.F); });
  stand_.dt = c_.dt;
  stand_.profile = physics_profile(c_.profile);
  stand_.profile.stable_step_fallback = c_.dt_fallback;
}

LossValue Atlas3dLoop::stand_of(const Eigen::MatrixX3d& X, double T) {
  Mesh placed = cur_;
  placed.V = X;
  const double lowest = X.col(2).minCoeff();
  placed.V.col(2).array() -= lowest;
  placed.centroid_origin.z() -= lowest;
  stand_.T = std::max(1.0, std::round(T / c_.dt)) * c_.dt;
  return L_stand(placed, stand_, &stand_layout_);
}

void Atlas3dLoop::finish(const StopReason& why) {
  if (log_ == nullptr) return;
  log_->stop_reason = describe(why, c_);
  log_->seconds = since(start_);
}

void Atlas3dLoop::emit(IterationRecord& rec) {
  rec.seconds = since(start_);
  if (log_ == nullptr) return;
  log_->iterations.push_back(rec);
  if (log_->on_iteration) log_->on_iteration(rec);
}

bool Atlas3dLoop::already_stands() {
  if (!c_.skip_if_standing) return false;
  const Eigen::MatrixX3d& V = cur_.V;
  const LossValue s = timed(times_, "stand", [&] { return stand_of(V, c_.T_max); });
  stand_input_ = s.value;
  // The one definition of standing (engine/sim/standing.h): the report counts a faller the same way.
  // A mesh that settles onto another foot barely turns but is not standable as placed (cow): it is
  // refined, not skipped. The support band is evaluate's, 0.5 % of the height.
  const bool standable =
      static_stability_in_band(V, mass_properties(upright_, stand_.profile.mass, stand_.profile.density).com, 0.005)
          .standable;
  if (!standable) return false;
  Mesh placed = upright_;
  place_upright(placed, mass_properties(placed, stand_.profile.mass, stand_.profile.density).com);
  const MassProperties mp = mass_properties(placed, stand_.profile.mass, stand_.profile.density);
  const double trd_input = timed(times_, "stand", [&] {
    return trd(PlacedBody(placed, mp, stand_.profile, ground_plane()).record(0, 0, SimSettings{}).trajectory);
  });
  if (!stands_as_placed(trd_input, standable)) return false;
  const LossValue st =
      timed(times_, "stable", [&] { return L_stable(V, cur_.F, c_.stable, upright_.centroid_origin); });
  StopReason why;
  why.kind = StopReason::Kind::kAlreadyStands;
  why.trd = trd_input;
  why.stand = s.value;
  why.stable = st.value;
  finish(why);
  return true;
}

void Atlas3dLoop::prepare_step() {
  const Eigen::MatrixX3d& V = cur_.V;
  adam_settings_.lr = c_.lr_fraction * ref_.diagonal;
  adam_settings_.beta1 = c_.beta1;
  adam_settings_.beta2 = c_.beta2;
  adam_settings_.eps = c_.eps;
  adam_settings_.eps_relative = c_.eps_relative;
  adam_settings_.uniform = c_.smoothing > 0;  // smooth steps keep the preconditioned gradient's shape
  adam_ = std::make_unique<Adam>(V.rows(), adam_settings_);
  // Smooth steps: Adam on U = M V, M = I + smoothing K, factored once.
  smooth_ = c_.smoothing > 0;
  if (smooth_) {
    timed(times_, "setup", [&] {
      const Eigen::SparseMatrix<double> M = smoothing_operator(cur_.F, V.rows(), c_.smoothing);
      smoothing_.compute(M);
      if (smoothing_.info() != Eigen::Success)
        throw std::runtime_error(upright_.source + ": smoothing operator did not factor");
      U_ = M * V;
      return 0;
    });
  }
  T_ = c_.T_min;
  G_.resize(V.rows(), 3);
  stand_gradient_ = Eigen::MatrixX3d::Zero(V.rows(), 3);
  within_budget_ = V;
}

void Atlas3dLoop::evaluate_terms(int it) {
  terms_ = Terms{};
  budget_due_ = c_.chamfer_budget > 0 && it % c_.chamfer_budget_every == 0;
  stand_due_ = it % c_.stand_every == 0;
  if (budget_due_ && !budget_reference_) {
    SurfaceDistanceSettings sds;
    sds.samples = c_.chamfer_budget_samples;
    budget_reference_ = timed(times_, "budget", [&] { return std::make_unique<SurfaceReference>(upright_, sds); });
  }
  // The terms in two halves on the process's task pool, each a function of V alone, summed by
  // add_terms in a fixed order, so the result is the same as one after the other whichever half
  // evaluates what. On an L_stand iteration L_stand, by far the costliest term, has a half to itself
  // (with the budget's measure, which falls on some of those iterations); on the others the terms
  // are split into two halves of about equal cost (measured on diplodocus: L_stable, L_margin and
  // L_laplacian against L_b_lap, L_normal and the Chamfer terms).
  const Eigen::MatrixX3d& V = cur_.V;
  const Eigen::MatrixX3i& F = cur_.F;
  Terms& t = terms_;
  auto budget_and_stand = [&](Timings* h) {
    if (budget_due_)
      t.budget = timed(h, "budget",
                       [&] { return budget_measure(*budget_reference_, cur_, c_.chamfer_budget, ref_.diagonal); });
    if (stand_due_) t.stand = timed(h, "stand", [&] { return stand_of(V, T_); });
  };
  auto stability_terms = [&](Timings* h) {
    t.stable = timed(h, "stable", [&] { return L_stable(V, F, c_.stable, upright_.centroid_origin); });
    if (c_.weights.margin != 0)
      t.margin = timed(h, "margin", [&] { return L_margin(V, F, c_.margin, upright_.centroid_origin); });
  };
  auto b_lap_term = [&](Timings* h) { t.b_lap = timed(h, "b_lap", [&] { return L_b_lap(V, F, c_.b_lap); }); };
  auto laplacian_term = [&](Timings* h) { t.laplacian = timed(h, "laplacian", [&] { return L_laplacian(V, ref_); }); };
  auto surface_terms = [&](Timings* h) {
    t.normal = timed(h, "normal", [&] { return L_normal(V, adjacency_); });
    if (it % c_.chamfer_pairs_every == 0) pairs_ = timed(h, "chamfer_pairs", [&] { return chamfer_pairs(V, ref_); });
    t.chamfer = timed(h, "chamfer", [&] { return L_chamfer(V, ref_, pairs_); });
    if (c_.weights.guidance != 0) t.guided = timed(h, "guidance", [&] { return guidance_.guidance(cur_, it); });
  };
  Timings half_times[2];
  parallel_for(2, [&](size_t half) {
    Timings* h = &half_times[half];
    if (half == 0) {
      budget_and_stand(h);
      if (!stand_due_) {
        stability_terms(h);
        laplacian_term(h);
      }
      return;
    }
    if (stand_due_) {
      stability_terms(h);
      laplacian_term(h);
    }
    b_lap_term(h);
    surface_terms(h);
  });
  if (times_ != nullptr)
    for (const Timings& half : half_times)
      for (const auto& [stage, seconds] : half) (*times_)[stage] += seconds;
}

Atlas3dLoop::Budget Atlas3dLoop::check_budget(int it) {
  if (!(terms_.budget > c_.chamfer_budget)) {  // (a NaN measure passes, as it always has)
    within_budget_ = cur_.V;
    if (smooth_) within_budget_U_ = U_;
    within_budget_iteration_ = it;
    return Budget::kWithin;
  }
  // Back to the last iterate within the budget: with a shorter step and more weight on fidelity
  // while backoffs remain (the terms are evaluated there on the next iteration), else to stop.
  cur_.V = within_budget_;
  if (backoffs_ >= c_.budget_backoffs) return Budget::kExhausted;
  ++backoffs_;
  backoff_lr_ *= c_.budget_backoff_lr;
  fidelity_ *= c_.budget_backoff_fidelity;
  if (smooth_) U_ = within_budget_U_;
  adam_->restart();
  return Budget::kBackedOff;
}

void Atlas3dLoop::add_terms(IterationRecord& rec) {
  G_.setZero();
  auto add = [&](const char* name, double weight, const LossValue& l) {
    rec.terms.push_back({name, l.value, weight * l.value});
    rec.total += weight * l.value;
    if (weight != 0) G_ += weight * l.gradient;
  };
  add("stable", c_.weights.stable, terms_.stable);
  if (c_.weights.margin != 0) add("margin", c_.weights.margin, terms_.margin);
  add("normal", c_.weights.normal, terms_.normal);
  add("b_lap", c_.weights.b_lap, terms_.b_lap);
  add("laplacian", c_.weights.laplacian * fidelity_, terms_.laplacian);
  add("chamfer", c_.weights.chamfer * fidelity_, terms_.chamfer);
  if (c_.weights.guidance != 0) add("guidance", c_.weights.guidance, terms_.guided);
}

bool Atlas3dLoop::handle_stand(IterationRecord& rec) {
  const LossValue& s = terms_.stand;
  rec.terms.push_back({"stand", s.value, c_.weights.stand * s.value});
  rec.total += c_.weights.stand * s.value;
  rec.stand_evaluated = true;
  rec.T = stand_.T;
  const bool same_T = std::abs(best_.T - stand_.T) < 1e-12;
  const bool at_max = T_ >= c_.T_max - 1e-9;
  // A rise counts only when it is also above the bar this T has to pass.
  const double bar = at_max ? c_.stop_stand_below : c_.T_adapt_below;
  if (c_.stand_backtrack > 0 && same_T && s.value > std::max(c_.stand_backtrack * best_.value, bar)) {
    // Overshot: back to the best iterate at this T, with a fresh Adam and a shorter step. The
    // other terms are evaluated there on the next iteration.
    cur_.V = best_.V;
    if (smooth_) U_ = best_.U;
    stand_gradient_ = best_.stand_gradient;
    adam_->restart();
    lr_scale_ *= c_.stand_backtrack_lr;
    passed_ = 0;
    return true;
  }
  stand_gradient_ = c_.weights.stand * s.gradient;
  if (c_.stand_backtrack > 0 && (!same_T || s.value < best_.value)) {
    best_.T = stand_.T;
    best_.value = s.value;
    best_.V = cur_.V;
    if (smooth_) best_.U = U_;
    best_.stand_gradient = stand_gradient_;
  }
  if (!c_.stand_reuse_gradient) G_ += stand_gradient_;
  const bool margin_met = c_.weights.margin == 0 || terms_.margin.value == 0;
  passed_ = (at_max && s.value < c_.stop_stand_below && terms_.stable.value == 0 && margin_met) ? passed_ + 1 : 0;
  if (s.value < c_.T_adapt_below && !at_max) {
    T_ = std::min(T_ + c_.T_step, c_.T_max);
    lr_scale_ = 1;  // a new T is a new problem: backtracking starts over
  }
  return false;
}

double Atlas3dLoop::step_size(int it) const {
  double lr = adam_settings_.lr * lr_scale_ * backoff_lr_;
  if (c_.lr_decay != 1 && c_.iterations > 1) lr *= std::pow(c_.lr_decay, double(it) / double(c_.iterations - 1));
  return lr;
}

bool Atlas3dLoop::stop_rule_met() const { return passed_ >= c_.stop_checks; }

void Atlas3dLoop::take_step(double lr) {
  timed(times_, "adam", [&] {
    adam_->set_lr(lr);
    if (smooth_) {
      // dL/dU = M^-1 dL/dV (M symmetric); then V = M^-1 U.
      const Eigen::MatrixX3d GU = smoothing_.solve(G_);
      adam_->step(U_, GU);
      cur_.V = smoothing_.solve(U_);
    } else {
      adam_->step(cur_.V, G_);
    }
    return 0;
  });
}

Mesh Atlas3dLoop::not_worse(StopReason why) {
  // A loop that ends without standing returns the input when its result turns further after
  // T_max than the input did (a refinement must not make a mesh fall more).
  if (stand_input_ < 0) stand_input_ = timed(times_, "stand", [&] { return stand_of(upright_.V, c_.T_max).value; });
  const double stand_result = timed(times_, "stand", [&] { return stand_of(cur_.V, c_.T_max).value; });
  // A copy moved sideways simulates the same up to rounding: only a real rise counts.
  if (stand_result > stand_input_ * (1 + 1e-9) + 1e-12) {
    why.worse = true;
    why.worse_result = stand_result;
    why.worse_input = stand_input_;
    finish(why);
    return upright_;
  }
  finish(why);
  return cur_;
}

Mesh Atlas3dLoop::run() {
  if (already_stands()) return upright_;
  prepare_step();
  for (int it = 0; it < c_.iterations; ++it) {
    IterationRecord rec;
    rec.iteration = it;
    evaluate_terms(it);
    if (budget_due_) {
      const Budget b = check_budget(it);
      if (b == Budget::kBackedOff) {
        rec.backtracked = true;
        rec.lr = adam_settings_.lr * lr_scale_ * backoff_lr_;
        emit(rec);
        continue;
      }
      if (b == Budget::kExhausted) {
        StopReason why;
        why.kind = StopReason::Kind::kBudgetExhausted;
        why.chamfer = terms_.budget;
        why.iteration = it;
        why.backoffs = backoffs_;
        why.returned = within_budget_iteration_;
        return not_worse(why);
      }
    }
    add_terms(rec);
    if (stand_due_ && handle_stand(rec)) {
      rec.backtracked = true;
      rec.lr = adam_settings_.lr * lr_scale_;
      emit(rec);
      continue;
    }
    if (c_.stand_reuse_gradient) G_ += stand_gradient_;  // the last L_stand's, on every iteration
    const double lr = step_size(it);
    rec.lr = lr;
    emit(rec);
    if (stop_rule_met()) {
      StopReason why;
      why.kind = StopReason::Kind::kStands;
      why.iteration = it;
      finish(why);
      return cur_;
    }
    if (!G_.allFinite())
      throw std::runtime_error(upright_.source + ": non-finite gradient at iteration " + std::to_string(it));
    take_step(lr);
  }
  return not_worse(StopReason{});
}

Mesh refine_atlas3d(const Mesh& upright, const RefineConfig& config, Guidance& guidance, RefineLog* log) {
  return Atlas3dLoop(upright, config, guidance, log).run();
}

}  // namespace atlas
