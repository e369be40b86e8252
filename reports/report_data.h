// The numbers behind the paper's tables, from a store: per (source, method) means with bootstrap
// intervals (Table 1), success per phi_max (Table 2 / Fig. 9), refinement cost, and paired
// differences of each refined method against the baseline of the same source.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "reports/bootstrap.h"
#include "reports/store_rows.h"

namespace atlas {

/// One (source, method) group of rows.
struct GroupSummary {
  std::string label, source, method;
  size_t rows = 0, failed = 0;
  std::optional<Estimate> trd, standing, success;  ///< standing: TRD <= 0.1; success at phi_max = 0.02
  std::optional<Estimate> clip, elo;               ///< when the records carry them
  std::vector<double> phi_max;                     ///< the sweep's values (those of the first row)
  std::vector<Estimate> success_curve;             ///< per phi_max
  // Refinement cost (refined rows only): means.
  std::optional<Estimate> chamfer_pct, hausdorff_pct, volume_change_pct, iterations, seconds;
};

/// A refined group against the baseline of its source, over the prompts both evaluated.
struct BaselineDifference {
  std::string label, baseline;
  size_t pairs = 0;
  std::optional<Estimate> trd, standing, success;  ///< mean of (refined - baseline)
};

/// Everything the report writes.
struct ReportData {
  StoreView store;
  BootstrapSettings bootstrap;
  double phi_table1 = 0.02;  ///< Table 1's success column
  std::vector<GroupSummary> groups;
  std::vector<BaselineDifference> comparisons;
};

/// Summarises `store`; groups in (source, the run's method order).
ReportData report_data(StoreView store, const BootstrapSettings& bootstrap);

/// Whether an interval excludes 0 (the difference is marked in the tables).
inline bool excludes_zero(const Estimate& e) { return e.low > 0 || e.high < 0; }

}  // namespace atlas
