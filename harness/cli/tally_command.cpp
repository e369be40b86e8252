#include "harness/cli/tally_command.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "engine/io/write_atomic.h"
#include "harness/cli/exit_status.h"
#include "reports/tally.h"

namespace atlas {

std::function<int()> add_tally_command(CLI::App& app) {
  struct Args {
    std::string trials, out_md, out_tex;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "tally",
      "Tally real-world trials (the paper's user study and robot-arm appendix): a CSV whose header names figure, "
      "method, trial and success (1/0, true/false, yes/no, success/fail), one row per trial. Prints the success rate "
      "per figure and method and pooled over figures, in percent with Wilson score 95 % intervals, as a Markdown "
      "table and then a LaTeX (booktabs) table. Exit status: 0 ok, 2 bad arguments or a bad file (named, with the "
      "line).");
  cmd->add_option("trials", a->trials, "CSV of trials (figure,method,trial,success in any column order)")->required();
  cmd->add_option("--out-md", a->out_md, "also write the Markdown table to this file");
  cmd->add_option("--out-tex", a->out_tex, "also write the LaTeX table to this file");
  return when_parsed(cmd, "tally", [=] {
    std::error_code ec;
    std::ifstream in(a->trials, std::ios::binary);
    if (!in || !std::filesystem::is_regular_file(a->trials, ec))
      throw std::invalid_argument(a->trials + ": cannot open the trials file");
    std::ostringstream text;
    text << in.rdbuf();
    const TrialTally tally = tally_trials(parse_trials(text.str(), a->trials));
    const std::string title = "Real-world trials: " + std::filesystem::path(a->trials).filename().string();
    const std::string md = tally_markdown(tally, title), tex = tally_latex(tally, title);
    std::printf("%s\n%s", md.c_str(), tex.c_str());
    if (!a->out_md.empty()) write_file_atomic(a->out_md, md);
    if (!a->out_tex.empty()) write_file_atomic(a->out_tex, tex);
  });
}

}  // namespace atlas
