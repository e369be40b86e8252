// `atlas-bench compare`: two runs of the same suite side by side, the aggregates' deltas, the rows
// whose verdict flipped, and whether the new run is within the regression gate.
#pragma once

#include <string>
#include <vector>

#include "reports/store_rows.h"

namespace atlas {

/// How much worse a new run may be before it counts as a regression (reports/gate.json).
struct Gate {
  double mean_trd_increase = 0.02;       ///< mean TRD of a group may rise by at most this
  double standing_share_decrease = 0.0;  ///< share standing (TRD <= 0.1) may fall by at most this
  double success_decrease = 0.05;        ///< mean success at phi_max = 0.02 may fall by at most this
  int verdict_flips = 0;                 ///< rows that went stands -> falls or success >= 0.95 -> below
  int new_failures = 0;                  ///< rows that failed in the new run and not in the base
  double dso_mean_angle_increase = 2.0;   ///< the DSO protocol's mean angle may rise by at most this, degrees
  double dso_unstable_share_increase = 0;  ///< its share unstable may rise by at most this
  int new_fallbacks = 0;  ///< rows that newly needed the stable-step fallback (docs/protocol.md §2.9)
};

/// Reads a gate file; every key optional, unknown keys are errors naming the file.
Gate load_gate(const std::string& path);

/// One row whose verdict changed for the worse.
struct VerdictFlip {
  std::string label, id, what;
};

/// The comparison.
struct RunComparison {
  std::vector<std::string> not_comparable;  ///< what differs (suite, metric parameters, physics); empty: comparable
  std::string table;                        ///< Markdown: per-group aggregates, base -> new, delta
  std::vector<VerdictFlip> flips;
  std::vector<std::string> regressions;  ///< each gate rule broken, in words
};

/// Compares `base` with `fresh` under `gate`.
RunComparison compare_runs(const StoreView& base, const StoreView& fresh, const Gate& gate);

/// A store reduced to what compare needs (run.json and every row's numbers), to commit as a
/// nightly baseline; read_store reads such a file back in place of a store.
nlohmann::json store_summary(const StoreView& view);

}  // namespace atlas
