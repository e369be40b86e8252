#include "harness/cli/prompts_command.h"

#include <charconv>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "harness/cli/exit_status.h"
#include "harness/ingest/prompt_selection.h"

namespace atlas {
namespace {

struct SelectArgs {
  std::string library, key, exclude, out, seed;
  int64_t count = 0;
  bool quiet = false;
};

/// The seed as written: decimal digits that fit 64 bits. CLI11's own unsigned conversion wraps
/// "-1" and saturates 2^64, which would record a seed the user never typed.
uint64_t parse_seed(const std::string& text) {
  uint64_t seed = 0;
  const char* last = text.data() + text.size();
  const auto [end, ec] = std::from_chars(text.data(), last, seed);
  if (text.empty() || text[0] < '0' || text[0] > '9' || ec != std::errc() || end != last)
    throw std::invalid_argument("--seed '" + text + "' is not a decimal integer from 0 to 18446744073709551615");
  return seed;
}

void run_prompts_select(const SelectArgs& a) {
  PromptSelectionRequest request;
  request.library_path = a.library;
  request.key = a.key;
  request.count = a.count;
  request.seed = parse_seed(a.seed);
  request.exclude_path = a.exclude;
  request.set_name = std::filesystem::path(a.out).stem().string();
  const PromptSelection selection = write_prompt_selection(request, a.out);
  for (const std::string& w : selection.warnings) std::cerr << "atlas-bench prompts select: warning: " << w << "\n";
  if (a.quiet) return;
  std::cerr << "atlas-bench prompts select: drew " << selection.drawn << ", excluded " << selection.excluded
            << ", kept " << selection.drawn - selection.excluded << "; wrote " << a.out << "\n";
}

}  // namespace

std::function<int()> add_prompts_command(CLI::App& app) {
  auto a = std::make_shared<SelectArgs>();
  CLI::App* prompts = app.add_subcommand("prompts", "Make and inspect prompt sets.");
  prompts->require_subcommand(1);
  CLI::App* cmd = prompts->add_subcommand(
      "select",
      "Draw COUNT prompts from LIBRARY's list under KEY with a seeded partial Fisher-Yates shuffle (SplitMix64, the "
      "same on every platform), remove the excluded ones and write a prompt set in library order. Atlas3D's recipe: "
      "threestudio's load/prompt_library.json, --key dreamfusion --count 150, 43 removed by hand.");
  cmd->add_option("library", a->library, "prompt library JSON (an object of prompt string arrays)")->required();
  cmd->add_option("--key", a->key, "which list of the library, e.g. dreamfusion")->required();
  cmd->add_option("--count", a->count, "how many prompts to draw")->required();
  cmd->add_option("--seed", a->seed, "seed of the draw, 0 to 2^64-1")->required()->type_name("UINT");
  cmd->add_option("--exclude", a->exclude,
                  "prompts to remove: .json (array of strings, or a prompt set) or text (one a line, # comments)");
  cmd->add_option("--out", a->out, "prompt set JSON to write (its name is the file's stem)")->required();
  cmd->add_flag("-q,--quiet", a->quiet, "no summary line (warnings are still printed)");
  return when_parsed(cmd, "prompts select", [=] { run_prompts_select(*a); });
}

}  // namespace atlas
