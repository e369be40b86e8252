#include "harness/cli/compare_command.h"

#include <cstdio>
#include <memory>

#include "reports/compare_runs.h"

namespace atlas {

std::function<int()> add_compare_command(CLI::App& app) {
  struct Args {
    std::string base, fresh, gate;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "compare",
      "Compare two runs of the same suite (results stores, or store summaries written by `report --summary-out`): "
      "per source/method the change of mean TRD, share standing and success at phi_max = 0.02, and every row whose "
      "verdict flipped for the worse. Exit status: 0 within the gate, 1 a regression, 2 not comparable (another suite, "
      "metric parameters or physics) or bad arguments.");
  cmd->add_option("base", a->base, "the reference run (store folder or summary file)")->required();
  cmd->add_option("new", a->fresh, "the run to check (store folder or summary file)")->required();
  cmd->add_option("--gate", a->gate, "tolerances (JSON; default: the built-in values, documented in reports/gate.json)");
  return [cmd, a]() -> int {
    if (!cmd->parsed()) return -1;
    try {
      const Gate gate = a->gate.empty() ? Gate{} : load_gate(a->gate);
      const StoreView base = read_store(a->base), fresh = read_store(a->fresh);
      const RunComparison c = compare_runs(base, fresh, gate);
      if (!c.not_comparable.empty()) {
        std::fprintf(stderr, "atlas-bench compare: %s and %s are not comparable:\n", a->base.c_str(), a->fresh.c_str());
        for (const std::string& w : c.not_comparable) std::fprintf(stderr, "  %s\n", w.c_str());
        return 2;
      }
      std::printf("%s\n", c.table.c_str());
      if (!c.flips.empty()) {
        std::printf("Rows whose verdict flipped for the worse:\n");
        for (const VerdictFlip& f : c.flips) std::printf("- %s/%s: %s\n", f.label.c_str(), f.id.c_str(), f.what.c_str());
      }
      if (c.regressions.empty()) {
        std::printf("within the gate: no regression\n");
        return 0;
      }
      std::printf("REGRESSION:\n");
      for (const std::string& r : c.regressions) std::printf("- %s\n", r.c_str());
      return 1;
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "atlas-bench compare: %s\n", e.what());
      return 2;
    }
  };
}

}  // namespace atlas
