// The report's tables in three forms (Markdown, LaTeX booktabs, CSV) and the figures' input.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reports/report_data.h"

namespace atlas {

/// One table of the report: a title, a header, rows of formatted cells, and a note. `links[r]`,
/// when not empty, is where row r's first cell points (its item record, relative to the store).
struct ReportTable {
  std::string title;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string note;
  std::vector<std::string> links;
};

/// The report's tables, formatted once for every output form (see tables_markdown).
std::vector<ReportTable> report_tables(const ReportData& d);

/// Table 1 (per source and method: mean TRD, share standing, success at phi_max = 0.02, CLIP and
/// Elo when present, each with its 95 % bootstrap interval), the paired differences against the
/// baseline (marked * where the interval excludes 0), Table 2 (success per phi_max), the
/// refinement cost, the per-prompt before -> after table, and the real-world trials per figure and
/// method (Wilson intervals) when the store holds a tally.csv, as Markdown.
std::string tables_markdown(const ReportData& d);

/// The same tables as LaTeX (booktabs).
std::string tables_latex(const ReportData& d);

/// The same numbers as one long CSV: table, group, prompt, column, value, ci_low, ci_high, n (the
/// real-world trials: table real_world, group the method, prompt the figure or "Overall").
std::string tables_csv(const ReportData& d);

/// What reports/figures.py draws: success curves, TRD before/after pairs, TRD values per group.
nlohmann::json figure_summary(const ReportData& d);

}  // namespace atlas
