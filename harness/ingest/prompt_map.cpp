#include "harness/ingest/prompt_map.h"

#include <csv.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/io/regular_file.h"

namespace atlas {
namespace {

/// The rows of CSV text, each a list of fields, by libcsv.
std::vector<std::vector<std::string>> csv_rows(const std::string& text, const std::string& path) {
  struct Rows {
    std::vector<std::vector<std::string>> rows{{}};
  } out;
  csv_parser parser;
  if (csv_init(&parser, CSV_STRICT | CSV_STRICT_FINI | CSV_APPEND_NULL) != 0)
    throw std::runtime_error(path + ": cannot start a CSV parser");
  auto field = [](void* s, size_t n, void* data) {
    static_cast<Rows*>(data)->rows.back().emplace_back(static_cast<const char*>(s), n);
  };
  auto row_end = [](int, void* data) { static_cast<Rows*>(data)->rows.emplace_back(); };
  const bool parsed = csv_parse(&parser, text.data(), text.size(), field, row_end, &out) == text.size() &&
                      csv_fini(&parser, field, row_end, &out) == 0;
  const std::string why = parsed ? "" : csv_strerror(csv_error(&parser));
  csv_free(&parser);
  if (!parsed) throw std::runtime_error(path + ": not valid CSV (" + why + ")");
  out.rows.pop_back();  // the row the last row's end opened
  return out.rows;
}

/// The map of a CSV file with a header row naming `name` and `prompt`.
std::map<std::string, std::string> from_csv(const std::string& text, const std::string& path) {
  const std::vector<std::vector<std::string>> rows = csv_rows(text, path);
  if (rows.empty()) throw std::runtime_error(path + ": empty CSV (expected a header row: name,prompt)");
  const std::vector<std::string>& header = rows[0];
  const auto column = [&](const char* want) {
    const auto it = std::find(header.begin(), header.end(), want);
    if (it == header.end()) throw std::runtime_error(path + ": the header row has no '" + want + "' column");
    return static_cast<size_t>(it - header.begin());
  };
  const size_t name = column("name"), prompt = column("prompt");
  std::map<std::string, std::string> out;
  for (size_t r = 1; r < rows.size(); ++r) {
    const std::string where = path + ": row " + std::to_string(r + 1);
    if (rows[r].size() == 1 && rows[r][0].empty()) continue;  // a blank line
    if (rows[r].size() <= std::max(name, prompt)) throw std::runtime_error(where + ": too few fields");
    const std::string& key = rows[r][name];
    if (key.empty()) throw std::runtime_error(where + ": empty name");
    if (!out.emplace(key, rows[r][prompt]).second) throw std::runtime_error(where + ": name '" + key + "' repeated");
  }
  return out;
}

/// The map of a JSON object of strings.
std::map<std::string, std::string> from_json(const std::string& text, const std::string& path) {
  const nlohmann::json doc = nlohmann::json::parse(text, nullptr, false);
  if (!doc.is_object()) throw std::runtime_error(path + ": expected a JSON object {name: prompt}");
  std::map<std::string, std::string> out;
  for (const auto& [key, value] : doc.items()) {
    if (key.empty()) throw std::runtime_error(path + ": an empty name");
    if (!value.is_string()) throw std::runtime_error(path + ": '" + key + "': the prompt is not a string");
    out.emplace(key, value.get<std::string>());
  }
  return out;
}

}  // namespace

std::map<std::string, std::string> load_prompt_map(const std::string& path) {
  const std::string text = read_regular_file(path, 64 * kMegabyte, "prompt map");
  const std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : "";
  if (ext == ".csv" || ext == ".CSV") return from_csv(text, path);
  if (path.size() >= 5 && (path.substr(path.size() - 5) == ".json" || path.substr(path.size() - 5) == ".JSON"))
    return from_json(text, path);
  throw std::runtime_error(path + ": a prompt map is a .json or a .csv file");
}

}  // namespace atlas
