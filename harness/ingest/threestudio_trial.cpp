#include "harness/ingest/threestudio_trial.h"

#include <charconv>
#include <system_error>

#include <yaml-cpp/yaml.h>

#include "engine/io/file_error.h"
#include "engine/io/read_json.h"
#include "engine/io/regular_file.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

/// The path of the prompt in threestudio's resolved config.
constexpr const char* kPromptKeys[] = {"system", "prompt_processor", "prompt"};

/// Whether `s` has the form of threestudio's "%Y%m%d-%H%M%S": 8 digits, '-', 6 digits.
bool has_timestamp_form(const std::string& s) {
  if (s.size() != 15 || s[8] != '-') return false;
  for (size_t i = 0; i < s.size(); ++i)
    if (i != 8 && (s[i] < '0' || s[i] > '9')) return false;
  return true;
}

/// N of an export folder named "it<N>-export", or -1 when `name` is not one.
int64_t export_iteration(const std::string& name) {
  const std::string prefix = "it", suffix = "-export";
  if (name.size() <= prefix.size() + suffix.size() || name.compare(0, prefix.size(), prefix) != 0 ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
    return -1;
  const char* first = name.data() + prefix.size();
  const char* last = name.data() + name.size() - suffix.size();
  int64_t n = -1;
  const auto [end, ec] = std::from_chars(first, last, n);
  return ec == std::errc() && end == last && n >= 0 ? n : -1;
}

/// Reads the prompt from `yaml_path` into `trial`, or sets its skip reason.
void read_prompt(const fs::path& yaml_path, ThreestudioTrial& trial) {
  YAML::Node node;
  try {
    node = YAML::Load(read_regular_file(yaml_path.string(), kLargestPromptFile, "threestudio config"));
  } catch (const FileError& e) {
    trial.skip_reason = "configs/parsed.yaml " + e.problem();
    return;
  } catch (const YAML::Exception& e) {
    trial.skip_reason = "configs/parsed.yaml is not valid YAML: " + std::string(e.what());
    return;
  }
  std::string walked;
  for (const char* key : kPromptKeys) {
    walked += walked.empty() ? key : std::string(".") + key;
    // Read through a const Node: the non-const operator[] inserts keys, and Node's operator=
    // rewrites the node it is bound to, so the walk steps along with reset() instead.
    const YAML::Node& parent = node;
    if (!parent.IsMap() || !parent[key].IsDefined()) {
      trial.skip_reason = "configs/parsed.yaml has no key " + walked;
      return;
    }
    node.reset(parent[key]);
  }
  if (!node.IsScalar() || node.Scalar().empty()) {
    trial.skip_reason = "configs/parsed.yaml: " + walked + " is not a non-empty string";
    return;
  }
  trial.prompt = node.Scalar();
}

/// Finds the export with the highest iteration that holds a model.obj, or sets the skip reason.
void find_latest_export(const fs::path& dir, ThreestudioTrial& trial) {
  std::error_code ec;
  const fs::path save = dir / "save";
  int64_t best = -1;
  for (fs::directory_iterator it(save, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const int64_t n = export_iteration(name);
    if (n <= best || !fs::is_regular_file(it->path() / "model.obj", ec)) continue;
    best = n;
    trial.export_name = name;
    trial.iteration = static_cast<uint64_t>(n);
    trial.mesh = it->path() / "model.obj";
  }
  if (best < 0) trial.skip_reason = "no export with a mesh (save/it<N>-export/model.obj)";
}

}  // namespace

std::string trial_timestamp(const std::string& folder_name) {
  const size_t at = folder_name.rfind('@');
  if (at == std::string::npos) return "";
  const std::string tail = folder_name.substr(at + 1);
  return has_timestamp_form(tail) ? tail : "";
}

ThreestudioTrial read_threestudio_trial(const std::filesystem::path& dir) {
  ThreestudioTrial trial;
  trial.folder = dir.filename().string();
  trial.timestamp = trial_timestamp(trial.folder);
  const fs::path yaml_path = dir / "configs" / "parsed.yaml";
  std::error_code ec;
  if (fs::symlink_status(yaml_path, ec).type() == fs::file_type::not_found) {
    trial.skip_reason = "no configs/parsed.yaml";
    return trial;
  }
  read_prompt(yaml_path, trial);
  if (trial.skip_reason.empty()) find_latest_export(dir, trial);
  return trial;
}

bool is_later_trial(const ThreestudioTrial& a, const ThreestudioTrial& b) {
  if (a.timestamp != b.timestamp) return a.timestamp > b.timestamp;
  return a.folder > b.folder;
}

}  // namespace atlas
