// The numbers behind the paper's tables, from a store: per (source, method) means with bootstrap
// intervals (Table 1), success per phi_max (Table 2 / Fig. 9), refinement cost, and paired
// differences of each refined method against the baseline of the same source.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "reports/bootstrap.h"
#include "reports/store_rows.h"
#include "reports/tally.h"

namespace atlas {

/// One (source, method) group of rows.
struct GroupSummary {
  std::string label, source, method;
  size_t rows = 0, failed = 0;
  std::optional<Estimate> trd, standing, success;  ///< standing: TRD <= 0.1; success at phi_max = 0.02
  std::optional<Estimate> clip;                    ///< when the records carry them
  std::optional<Estimate> elo;  ///< the store's Elo board on ReportData::elo_criterion (interval: its bootstrap)
  std::vector<double> phi_max;  ///< the sweep's values (those of the first row)
  std::vector<Estimate> success_curve;  ///< per phi_max
  // Refinement cost (refined rows only): means.
  std::optional<Estimate> chamfer_pct, hausdorff_pct, volume_change_pct, iterations, seconds;
  std::optional<Estimate> fscore_dso, chamfer_dso;  ///< DSO's geometry measures (metrics/dso_geometry)
  std::optional<double> volume_change_median;  ///< the median beside the mean: a few thin shapes dominate the mean
  size_t volume_against_box = 0;               ///< rows whose volume change is of their bounding box's volume
  /// Rows with a Hausdorff distance to their input (the method changed the mesh; a row returned
  /// as is has 0), and the mean Chamfer over those rows only.
  size_t changed = 0;
  std::optional<Estimate> chamfer_changed_pct;
  /// The DSO protocol (docs/protocol.md §3.4): mean rotation angle at equilibrium, degrees, and
  /// the share of rows above the threshold (dso_unstable), over rows with an angle.
  std::optional<Estimate> dso_angle, dso_unstable;
  std::vector<double> dso_angles;  ///< each row's angle, for the share-unstable curve
  /// Rows whose simulated runs needed the stable-step fallback (docs/protocol.md §2.9), by id.
  std::vector<std::string> stable_step_ids;
};

/// A refined group against the baseline of its source, over the prompts both evaluated.
struct BaselineDifference {
  std::string label, baseline;
  size_t pairs = 0;
  std::optional<Estimate> trd, standing, success;  ///< mean of (refined - baseline)
  std::optional<Estimate> dso_angle, dso_unstable;  ///< the DSO protocol's, likewise
};

/// Everything the report writes.
struct ReportData {
  StoreView store;
  BootstrapSettings bootstrap;
  double phi_table1 = 0.02;  ///< Table 1's success column
  double dso_threshold_deg = 20;  ///< the DSO protocol's unstable threshold (run.json's dso parameters)
  /// The run's definition of standing as placed (run.json's "standing", from engine/sim/standing.h;
  /// 0.02 for a store written before it was recorded): statically standable and TRD below this.
  double standing_trd = 0.02;
  /// Whether a row with `trd` and `standable_static` stands as placed, by the run's definition.
  bool stands_as_placed(double trd, bool standable_static) const { return standable_static && trd < standing_trd; }
  std::vector<GroupSummary> groups;
  std::vector<BaselineDifference> comparisons;
  std::string elo_criterion;         ///< the Elo column's criterion (empty: the store has no Elo board)
  std::string elo_header;            ///< the Elo column's title: criterion, judges, and whether they are proxies
  std::optional<TrialTally> trials;  ///< the run's real-world trials (the store's tally.csv), when it has them
};

/// Summarises `store`; groups in (source, the run's method order). Throws std::invalid_argument
/// naming the file and line when the store's tally.csv does not read as trials.
/// The Elo column shows `elo_criterion` of the store's judging/elo.json (default: "overall" when
/// rated, else the board's first criterion); a criterion the board lacks is std::invalid_argument.
ReportData report_data(StoreView store, const BootstrapSettings& bootstrap, const std::string& elo_criterion = "");

/// Whether an interval excludes 0 (the difference is marked in the tables).
inline bool excludes_zero(const Estimate& e) { return e.low > 0 || e.high < 0; }

}  // namespace atlas
