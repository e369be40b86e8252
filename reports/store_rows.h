// A results store read back for reporting: run.json and every item record, nothing else. The
// report writers and `compare` see the benchmark only through this.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace atlas {

/// One item record, reduced to what the tables need (a missing number is nullopt).
struct ReportRow {
  std::string id, prompt, source, method;
  std::string error;  ///< empty when the row was evaluated
  std::optional<double> trd;
  std::optional<bool> standable_static;
  std::optional<double> margin_rad;
  std::vector<double> phi_max, success_rate;  ///< empty without the perturbation metric
  std::optional<double> dso_angle_deg;
  std::optional<bool> dso_unstable;         ///< the DSO protocol's verdict: angle above its threshold
  std::optional<bool> authors_dt_unstable;  ///< a simulated run needed the stable-step fallback
  std::optional<double> clip;  ///< when the clip metric ran
  std::string clip_status;     ///< clip metric: scored, not configured, not built, no prompt
  bool refined = false;        ///< a method other than the baseline ran
  std::optional<double> chamfer_pct, hausdorff_pct, volume_change_pct, iterations, refine_seconds;
  std::optional<double> fscore_dso, chamfer_dso;  ///< DSO's geometry measures against the input
  bool volume_against_box = false;  ///< volume_change_pct is of the bounding box's volume (a thin shape)
  std::string stop_reason;
  std::string record;                                ///< path of the record, relative to the store
  std::map<std::string, std::string> render_sheets;  ///< render metric: pass -> contact sheet, relative to the store
  std::string render_fall;                           ///< render metric: the TRD run's filmstrip, relative to the store
  std::string render_dir;                            ///< render metric: the folder of its views, relative to the store
};

/// The store as the reports see it.
struct StoreView {
  std::string root;
  nlohmann::json run;           ///< run.json
  std::vector<ReportRow> rows;  ///< sorted by (source, method, id)
  nlohmann::json elo;           ///< judging/elo.json (`atlas-bench elo`), null without one
  std::string tally_csv;        ///< tally.csv, the run's real-world trials (empty: the store has none)
  std::string tally_path;       ///< where tally_csv was read (for messages)
};

/// Reads the store at `root` (run.json, the item records and tally.csv when there is one), or a
/// store summary file (see store_summary) when `root` is a file.
/// Throws std::invalid_argument naming the file when run.json or the summary is missing or
/// unreadable, and naming the item and the field when an item is unreadable, breaks the item
/// schema, or was computed under another configuration than run.json's (reports/item_check.h).
StoreView read_store(const std::string& root);

/// `r` as the fields of an item record that read_store reads back.
nlohmann::json row_record(const ReportRow& r);

/// "source/method", the label of a column group in the tables.
std::string row_label(const ReportRow& r);

/// The success rate of `r` at `phi` (within 1e-9), if the sweep has it.
std::optional<double> success_at(const ReportRow& r, double phi);

/// Whether `r` stands in the TRD sense the tables use: TRD <= `threshold` (0.1, as the parity tests).
std::optional<bool> stands(const ReportRow& r, double threshold = 0.1);

}  // namespace atlas
