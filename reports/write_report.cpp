#include "reports/write_report.h"

#include <cstdlib>
#include <filesystem>

#include "engine/io/json_text.h"
#include "engine/io/write_atomic.h"
#include "reports/report_data.h"
#include "reports/report_html.h"
#include "reports/report_tables.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

std::string default_figures_command() {
  if (const char* c = std::getenv("ATLAS_BENCH_FIGURES"); c != nullptr && *c != '\0') return c;
  return "python3 " + shell_quote(std::string(ATLAS_SOURCE_DIR) + "/reports/figures.py");
}

ReportFiles write_report(const std::string& store_dir, const ReportSettings& s) {
  const ReportData d = report_data(read_store(store_dir), s.bootstrap, s.elo_criterion);
  ReportFiles out;
  out.out_dir = s.out_dir.empty() ? (fs::path(store_dir) / "report").string() : s.out_dir;
  auto put = [&](const std::string& name, const std::string& text) {
    write_file_atomic((fs::path(out.out_dir) / name).string(), text);
    out.files.push_back(name);
  };
  put("tables.md", tables_markdown(d));
  put("tables.tex", tables_latex(d));
  put("tables.csv", tables_csv(d));
  const std::string summary = (fs::path(out.out_dir) / "summary.json").string();
  put("summary.json", json_text(figure_summary(d)) + "\n");
  std::vector<std::string> figures;
  if (!s.figures_command.empty()) {
    const std::string cmd = s.figures_command + " " + shell_quote(summary) + " " + shell_quote(out.out_dir) + " >&2";
    const int status = std::system(cmd.c_str());
    if (status != 0)
      out.figures_error = "the figures command failed (" + cmd + ", status " + std::to_string(status) + ")";
    for (const char* f : {"fig_success", "fig_trd_scatter", "fig_trd_hist", "fig_dso_threshold"}) {
      if (!fs::exists(fs::path(out.out_dir) / (std::string(f) + ".svg"))) continue;
      figures.push_back(std::string(f) + ".svg");
      out.files.push_back(std::string(f) + ".svg");
      out.files.push_back(std::string(f) + ".pdf");
    }
  }
  put("index.html", report_html(d, figures));
  return out;
}

}  // namespace atlas
