// One threestudio trial folder, <experiment>/<prompt-slug>@<timestamp>/: its prompt (from
// configs/parsed.yaml) and its latest mesh export (save/it<N>-export/model.obj).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace atlas {

/// What a trial folder offers to a suite, or why it offers nothing.
struct ThreestudioTrial {
  std::string folder;          ///< the folder's name, "<prompt-slug>@<timestamp>"
  std::string timestamp;       ///< "YYYYMMDD-HHMMSS" after the name's last '@'; "" when there is none of that form
  std::string prompt;          ///< system.prompt_processor.prompt of configs/parsed.yaml
  std::string export_name;     ///< "it<N>-export" with the highest N that holds a model.obj
  uint64_t iteration = 0;      ///< that N
  std::filesystem::path mesh;  ///< <dir>/save/it<N>-export/model.obj
  std::string skip_reason;     ///< why the folder gives no mesh; empty when it gives one
};

/// The threestudio timestamp of a trial folder name: the text after its last '@' when it has the
/// form YYYYMMDD-HHMMSS (threestudio's "%Y%m%d-%H%M%S"), else "". Strings of that fixed-width form
/// sort in time order, so timestamps are compared as strings.
std::string trial_timestamp(const std::string& folder_name);

/// Reads the trial folder `dir`: its prompt and its export with the highest iteration. Never
/// throws for a bad folder; sets `skip_reason` (no configs/parsed.yaml, YAML that does not parse,
/// no string at system.prompt_processor.prompt, no save/it<N>-export/model.obj) instead.
ThreestudioTrial read_threestudio_trial(const std::filesystem::path& dir);

/// Whether trial `a` is more recent than `b`: the later timestamp (a folder without one is the
/// oldest), then the greater folder name, so that the choice never depends on directory order.
bool is_later_trial(const ThreestudioTrial& a, const ThreestudioTrial& b);

}  // namespace atlas
