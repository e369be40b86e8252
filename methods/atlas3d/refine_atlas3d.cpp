#include "methods/atlas3d/refine_atlas3d.h"

#include "engine/mesh/edge_graph.h"

#include <Eigen/SparseCholesky>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <stdexcept>
#include <utility>
#include <vector>

#include "methods/atlas3d/adam.h"
#include "methods/atlas3d/l_fidelity.h"
#include "methods/atlas3d/l_margin.h"
#include "methods/atlas3d/l_normal.h"
#include "methods/atlas3d/l_stand.h"
#include "metrics/static_stability.h"
#include "engine/parallel/task_pool.h"
#include "metrics/surface_distance.h"
#include "engine/sim/build_sim_model.h"

namespace atlas {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

using Timings = std::map<std::string, double>;

/// Runs `f`, adding its wall time to (*times)[name] when `times` is set.
template <typename F>
auto timed(Timings* times, const char* name, F&& f) {
  const auto t0 = Clock::now();
  auto r = f();
  if (times != nullptr) (*times)[name] += since(t0);
  return r;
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

Mesh refine_atlas3d(const Mesh& upright, const RefineConfig& c, Guidance& guidance, RefineLog* log) {
  const auto start = Clock::now();
  Timings* times = log != nullptr ? &log->timings : nullptr;
  if (upright.V.rows() == 0 || upright.F.rows() == 0)
    throw std::invalid_argument(upright.source + ": nothing to refine (no vertices or faces)");
  Mesh cur = upright;
  const Eigen::MatrixX3i& F = cur.F;
  Eigen::MatrixX3d& V = cur.V;
  const FidelityReference ref = timed(times, "setup", [&] { return fidelity_reference(upright.V, F); });
  const FaceAdjacency adjacency = timed(times, "setup", [&] { return face_adjacency(F); });

  StandSettings stand;
  stand.dt = c.dt;
  stand.profile = physics_profile(c.profile);
  // The hull-band test's clustering of the vertices, built on the first L_stand and refit on the
  // next ones (L_stand's result does not depend on it). Not shared between threads: every
  // L_stand of the loop runs on one half of an iteration, or between iterations.
  ClusterHierarchy hull_layout;
  // L_stand of V: a copy with its lowest vertex on the ground, simulated for a whole number of dt.
  auto stand_of = [&](const Eigen::MatrixX3d& X, double T) {
    Mesh placed = cur;
    placed.V = X;
    const double lowest = X.col(2).minCoeff();
    placed.V.col(2).array() -= lowest;
    placed.centroid_origin.z() -= lowest;
    stand.T = std::max(1.0, std::round(T / c.dt)) * c.dt;
    return L_stand(placed, stand, &hull_layout);
  };
  auto stand_at = [&](double T) { return stand_of(V, T); };
  auto finish = [&](const std::string& reason) {
    if (log != nullptr) {
      log->stop_reason = reason;
      log->seconds = since(start);
    }
  };

  // L_stand(T_max) of the input: the skip test, and the bar the result must beat (not_worse).
  double stand_input = -1;
  if (c.skip_if_standing) {
    const LossValue s = timed(times, "stand", [&] { return stand_at(c.T_max); });
    stand_input = s.value;
    // A mesh that settles onto another foot barely turns but is not standable as placed (cow):
    // it is refined, not skipped. The support band is evaluate's, 0.5 % of the height.
    const bool standable =
        static_stability_in_band(V, mass_properties(upright, stand.profile.mass, stand.profile.density).com, 0.005).standable;
    if (s.value < c.skip_stand_below && standable) {
      const LossValue st = timed(times, "stable", [&] { return L_stable(V, F, c.stable, upright.centroid_origin); });
      char why[200];
      std::snprintf(why, sizeof why, "already stands: L_stand(T_max = %g s) = %.3g < %g, statically standable (L_stable = %.3g); returned unchanged",
                    c.T_max, s.value, c.skip_stand_below, st.value);
      finish(why);
      return upright;
    }
  }

  // A loop that ends without standing returns the input when its result turns further after
  // T_max than the input did (a refinement must not make a mesh fall more).
  auto not_worse = [&](const std::string& reason) -> Mesh {
    if (stand_input < 0) stand_input = timed(times, "stand", [&] { return stand_of(upright.V, c.T_max).value; });
    const double stand_result = timed(times, "stand", [&] { return stand_at(c.T_max).value; });
    // A copy moved sideways simulates the same up to rounding: only a real rise counts.
    if (stand_result > stand_input * (1 + 1e-9) + 1e-12) {
      char why[160];
      std::snprintf(why, sizeof why, "; L_stand(T_max) %.3g is above the input's %.3g: returned unchanged", stand_result,
                    stand_input);
      finish(reason + why);
      return upright;
    }
    finish(reason);
    return cur;
  };

  AdamSettings as;
  as.lr = c.lr_fraction * ref.diagonal;
  as.beta1 = c.beta1;
  as.beta2 = c.beta2;
  as.eps = c.eps;
  as.eps_relative = c.eps_relative;
  as.uniform = c.smoothing > 0;  // smooth steps keep the preconditioned gradient's shape
  Adam adam(V.rows(), as);
  // Smooth steps: Adam on U = M V, M = I + smoothing K, factored once.
  const bool smooth = c.smoothing > 0;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  Eigen::MatrixX3d U;
  if (smooth) {
    timed(times, "setup", [&] {
      const Eigen::SparseMatrix<double> M = smoothing_operator(F, V.rows(), c.smoothing);
      solver.compute(M);
      if (solver.info() != Eigen::Success) throw std::runtime_error(upright.source + ": smoothing operator did not factor");
      U = M * V;
      return 0;
    });
  }
  double T = c.T_min;
  int passed = 0;  // consecutive L_stand iterations meeting the stop rule
  Eigen::MatrixX3d G(V.rows(), 3);
  ChamferPairs pairs;
  Eigen::MatrixX3d stand_gradient = Eigen::MatrixX3d::Zero(V.rows(), 3);  // the last L_stand's, weighted
  Eigen::MatrixX3d within_budget = V;  // the last iterate checked against the fidelity budget and within it
  int within_budget_iteration = 0;
  int backoffs = 0;                     // budget backoffs taken
  double backoff_lr = 1, fidelity = 1;  // their factors on lr and on the fidelity weights
  Eigen::MatrixX3d within_budget_U;     // with smooth steps, U at within_budget
  std::unique_ptr<SurfaceReference> budget_reference;  // the input's surface, prepared once
  // Backtracking: the iterate with the lowest L_stand at the current T, and the step-size factor.
  struct BestAtT {
    double T = -1, value = 0;
    Eigen::MatrixX3d V, U, stand_gradient;
  } best;
  double lr_scale = 1;
  // Stamps an iteration's record with the time and hands it to the log and its progress callback.
  auto emit = [&](IterationRecord& rec) {
    rec.seconds = since(start);
    if (log != nullptr) {
      log->iterations.push_back(rec);
      if (log->on_iteration) log->on_iteration(rec);
    }
  };
  for (int it = 0; it < c.iterations; ++it) {
    IterationRecord rec;
    rec.iteration = it;
    G.setZero();
    auto add = [&](const char* name, double weight, const LossValue& l) {
      rec.terms.push_back({name, l.value, weight * l.value});
      rec.total += weight * l.value;
      if (weight != 0) G += weight * l.gradient;
    };
    const bool budget_due = c.chamfer_budget > 0 && it % c.chamfer_budget_every == 0;
    const bool stand_due = it % c.stand_every == 0;
    if (budget_due && !budget_reference) {
      SurfaceDistanceSettings sds;
      sds.samples = c.chamfer_budget_samples;
      budget_reference = timed(times, "budget", [&] { return std::make_unique<SurfaceReference>(upright, sds); });
    }
    // The iteration's terms in two halves on the process's task pool, each a function of V alone,
    // summed below in a fixed order, so the result is the same as one after the other whichever
    // half evaluates what. On an L_stand iteration L_stand, by far the costliest term, has a half
    // to itself (with the budget's measure, which falls on some of those iterations); on the
    // others the terms are split into two halves of about equal cost (measured on diplodocus:
    // L_stable, L_margin and L_laplacian against L_b_lap, L_normal and the Chamfer terms).
    Timings half_times[2];
    double budget_d = 0;
    LossValue stable, margin, normal, b_lap, laplacian, chamfer, guided, s;
    auto budget_and_stand = [&](Timings* t) {
      if (budget_due) budget_d = timed(t, "budget", [&] { return budget_measure(*budget_reference, cur, c.chamfer_budget, ref.diagonal); });
      if (stand_due) s = timed(t, "stand", [&] { return stand_at(T); });
    };
    auto stability_terms = [&](Timings* t) {
      stable = timed(t, "stable", [&] { return L_stable(V, F, c.stable, upright.centroid_origin); });
      if (c.weights.margin != 0) margin = timed(t, "margin", [&] { return L_margin(V, F, c.margin, upright.centroid_origin); });
    };
    auto b_lap_term = [&](Timings* t) { b_lap = timed(t, "b_lap", [&] { return L_b_lap(V, F, c.b_lap); }); };
    auto laplacian_term = [&](Timings* t) { laplacian = timed(t, "laplacian", [&] { return L_laplacian(V, ref); }); };
    auto surface_terms = [&](Timings* t) {
      normal = timed(t, "normal", [&] { return L_normal(V, adjacency); });
      if (it % c.chamfer_pairs_every == 0) pairs = timed(t, "chamfer_pairs", [&] { return chamfer_pairs(V, ref); });
      chamfer = timed(t, "chamfer", [&] { return L_chamfer(V, ref, pairs); });
      if (c.weights.guidance != 0) guided = timed(t, "guidance", [&] { return guidance.guidance(cur, it); });
    };
    parallel_for(2, [&](size_t half) {
      Timings* t = &half_times[half];
      if (half == 0) {
        budget_and_stand(t);
        if (!stand_due) {
          stability_terms(t);
          laplacian_term(t);
        }
        return;
      }
      if (stand_due) {
        stability_terms(t);
        laplacian_term(t);
      }
      b_lap_term(t);
      surface_terms(t);
    });
    if (times != nullptr)
      for (const Timings& half : half_times)
        for (const auto& [stage, t] : half) (*times)[stage] += t;
    if (budget_due) {
      if (budget_d > c.chamfer_budget && backoffs < c.budget_backoffs) {
        // Back to the last iterate within the budget, with a shorter step and more weight on
        // fidelity; the terms are evaluated there on the next iteration.
        ++backoffs;
        backoff_lr *= c.budget_backoff_lr;
        fidelity *= c.budget_backoff_fidelity;
        V = within_budget;
        if (smooth) U = within_budget_U;
        adam.restart();
        rec.backtracked = true;
        rec.lr = as.lr * lr_scale * backoff_lr;
        emit(rec);
        continue;
      }
      if (budget_d > c.chamfer_budget) {
        V = within_budget;
        char why[200];
        std::snprintf(why, sizeof why,
                      "fidelity budget: Chamfer %.4g of the diagonal > %g at iteration %d%s; returned iteration %d's vertices",
                      budget_d, c.chamfer_budget, it, backoffs > 0 ? (" after " + std::to_string(backoffs) + " backoff(s)").c_str() : "",
                      within_budget_iteration);
        return not_worse(why);
      }
      within_budget = V;
      if (smooth) within_budget_U = U;
      within_budget_iteration = it;
    }
    add("stable", c.weights.stable, stable);
    if (c.weights.margin != 0) add("margin", c.weights.margin, margin);
    add("normal", c.weights.normal, normal);
    add("b_lap", c.weights.b_lap, b_lap);
    add("laplacian", c.weights.laplacian * fidelity, laplacian);
    add("chamfer", c.weights.chamfer * fidelity, chamfer);
    if (c.weights.guidance != 0) add("guidance", c.weights.guidance, guided);
    if (stand_due) {
      rec.terms.push_back({"stand", s.value, c.weights.stand * s.value});
      rec.total += c.weights.stand * s.value;
      rec.stand_evaluated = true;
      rec.T = stand.T;
      const bool same_T = std::abs(best.T - stand.T) < 1e-12;
      const bool at_max = T >= c.T_max - 1e-9;
      // A rise counts only when it is also above the bar this T has to pass.
      const double bar = at_max ? c.stop_stand_below : c.T_adapt_below;
      if (c.stand_backtrack > 0 && same_T && s.value > std::max(c.stand_backtrack * best.value, bar)) {
        // Overshot: back to the best iterate at this T, with a fresh Adam and a shorter step. The
        // other terms are evaluated there on the next iteration.
        rec.backtracked = true;
        V = best.V;
        if (smooth) U = best.U;
        stand_gradient = best.stand_gradient;
        adam.restart();
        lr_scale *= c.stand_backtrack_lr;
        passed = 0;
        rec.lr = as.lr * lr_scale;
        emit(rec);
        continue;
      }
      stand_gradient = c.weights.stand * s.gradient;
      if (c.stand_backtrack > 0 && (!same_T || s.value < best.value)) {
        best.T = stand.T;
        best.value = s.value;
        best.V = V;
        if (smooth) best.U = U;
        best.stand_gradient = stand_gradient;
      }
      if (!c.stand_reuse_gradient) G += stand_gradient;
      const bool margin_met = c.weights.margin == 0 || margin.value == 0;
      passed = (at_max && s.value < c.stop_stand_below && stable.value == 0 && margin_met) ? passed + 1 : 0;
      if (s.value < c.T_adapt_below && !at_max) {
        T = std::min(T + c.T_step, c.T_max);
        lr_scale = 1;  // a new T is a new problem: backtracking starts over
      }
    }
    if (c.stand_reuse_gradient) G += stand_gradient;  // the last L_stand's, on every iteration
    double lr = as.lr * lr_scale * backoff_lr;
    if (c.lr_decay != 1 && c.iterations > 1) lr *= std::pow(c.lr_decay, double(it) / double(c.iterations - 1));
    rec.lr = lr;
    emit(rec);
    if (passed >= c.stop_checks) {
      char why[160];
      std::snprintf(why, sizeof why, "stands: L_stand(T_max) < %g and L_stable = 0%s on %d check(s), iteration %d",
                    c.stop_stand_below, c.weights.margin != 0 ? " and L_margin = 0" : "", c.stop_checks, it);
      finish(why);
      return cur;
    }
    if (!G.allFinite()) throw std::runtime_error(upright.source + ": non-finite gradient at iteration " + std::to_string(it));
    timed(times, "adam", [&] {
      adam.set_lr(lr);
      if (smooth) {
        // dL/dU = M^-1 dL/dV (M symmetric); then V = M^-1 U.
        const Eigen::MatrixX3d GU = solver.solve(G);
        adam.step(U, GU);
        V = solver.solve(U);
      } else {
        adam.step(V, G);
      }
      return 0;
    });
  }
  return not_worse("iteration limit (" + std::to_string(c.iterations) + ")");
}

}  // namespace atlas
