#include "harness/cli/compare_command.h"

#include <cstdio>
#include <memory>

#include "harness/cli/exit_status.h"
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
  cmd->add_option("--gate", a->gate,
                  "tolerances (JSON; default: the built-in values, documented in reports/gate.json)");
  auto status = std::make_shared<int>(0);  // 1 on a regression: a result, not an error
  auto run = when_parsed(cmd, "compare", [a, status] {
    const Gate gate = a->gate.empty() ? Gate{} : load_gate(a->gate);
    const RunComparison c = compare_runs(read_store(a->base), read_store(a->fresh), gate);
    if (!c.not_comparable.empty()) {
      std::string why = a->base + " and " + a->fresh + " are not comparable:";
      for (const std::string& w : c.not_comparable) why += "\n  " + w;
      throw std::invalid_argument(why);
    }
    std::printf("%s\n", c.table.c_str());
    if (!c.flips.empty()) {
      std::printf("Rows whose verdict flipped for the worse:\n");
      for (const VerdictFlip& f : c.flips) std::printf("- %s/%s: %s\n", f.label.c_str(), f.id.c_str(), f.what.c_str());
    }
    if (c.regressions.empty()) {
      std::printf("within the gate: no regression\n");
      return;
    }
    std::printf("REGRESSION:\n");
    for (const std::string& r : c.regressions) std::printf("- %s\n", r.c_str());
    *status = 1;
  });
  return [run, status] {
    const int bad = run();
    return bad != 0 ? bad : *status;
  };
}

}  // namespace atlas
