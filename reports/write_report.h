// `atlas-bench report RUN`: the store's tables, figures and HTML page, written to RUN/report/.
#pragma once

#include <string>
#include <vector>

#include "reports/bootstrap.h"

namespace atlas {

/// Where a report goes and how its figures are drawn.
struct ReportSettings {
  std::string out_dir;  ///< default: <store>/report
  BootstrapSettings bootstrap;
  std::string elo_criterion;    ///< the Elo column's criterion (default: overall, else the board's first)
  std::string figures_command;  ///< "python3 <reports/figures.py>"; empty: no figures
};

/// What was written.
struct ReportFiles {
  std::string out_dir;
  std::vector<std::string> files;  ///< names inside out_dir
  std::string figures_error;       ///< why the figures are missing, when they are
};

/// Reads the store at `store_dir` and writes tables.md, tables.tex, tables.csv, summary.json,
/// the figures (fig_*.svg and .pdf, by the figures command) and index.html, each atomically.
/// Throws std::invalid_argument when the store cannot be read.
ReportFiles write_report(const std::string& store_dir, const ReportSettings& settings);

/// The default figures command: python3 and reports/figures.py of the source tree the binary was
/// built from, or $ATLAS_BENCH_FIGURES when set.
std::string default_figures_command();

}  // namespace atlas
