#include "reports/tally.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "engine/io/number_text.h"
#include "reports/table_text.h"

namespace atlas {
namespace {

const char* const kColumns[] = {"figure", "method", "trial", "success"};

std::string trimmed(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

std::string lowered(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The fields of one CSV line; a field may be double-quoted ("" inside is one quote).
std::vector<std::string> fields_of(const std::string& line, const std::string& where) {
  std::vector<std::string> out;
  size_t i = 0;
  while (true) {
    std::string field;
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i < line.size() && line[i] == '"') {
      ++i;
      bool closed = false;
      while (i < line.size()) {
        if (line[i] == '"' && i + 1 < line.size() && line[i + 1] == '"') {
          field += '"';
          i += 2;
        } else if (line[i] == '"') {
          closed = true;
          ++i;
          break;
        } else {
          field += line[i++];
        }
      }
      if (!closed) throw std::invalid_argument(where + ": a quoted field is not closed");
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      if (i < line.size() && line[i] != ',')
        throw std::invalid_argument(where + ": text after a quoted field (\"" + field + "\")");
    } else {
      const size_t comma = line.find(',', i);
      field = trimmed(line.substr(i, comma == std::string::npos ? std::string::npos : comma - i));
      i = comma == std::string::npos ? line.size() : comma;
    }
    out.push_back(field);
    if (i >= line.size()) break;
    ++i;  // the comma
  }
  return out;
}

// 1/0, true/false, yes/no, success/fail in any case; nothing else.
bool success_of(const std::string& value, const std::string& where) {
  const std::string v = lowered(value);
  if (v == "1" || v == "true" || v == "yes" || v == "success") return true;
  if (v == "0" || v == "false" || v == "no" || v == "fail") return false;
  throw std::invalid_argument(where + ": success value '" + value +
                              "' is not one of 1/0, true/false, yes/no, success/fail");
}

std::string cell_text(const SuccessCount& c) {
  return percent_text(c.rate) + " [" + fixed_text(100 * c.low, 1) + ", " + fixed_text(100 * c.high, 1) + "] (" +
         std::to_string(c.successes) + "/" + std::to_string(c.trials) + ")";
}

}  // namespace

SuccessCount wilson_interval(int successes, int trials, double z) {
  if (trials < 0 || successes < 0 || successes > trials)
    throw std::invalid_argument("wilson_interval: " + std::to_string(successes) + " successes of " +
                                std::to_string(trials) + " trials");
  SuccessCount c{successes, trials, 0, 0, 1};
  if (trials == 0) return c;
  const double n = trials, p = successes / n, z2 = z * z;
  const double scale = 1 + z2 / n;
  const double centre = (p + z2 / (2 * n)) / scale;
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / scale;
  c.rate = p;
  // At 0 or n successes one end is exactly 0 or 1; clamping keeps rounding from crossing it.
  c.low = successes == 0 ? 0.0 : std::max(0.0, centre - half);
  c.high = successes == trials ? 1.0 : std::min(1.0, centre + half);
  return c;
}

std::vector<Trial> parse_trials(const std::string& text, const std::string& file) {
  std::vector<Trial> trials;
  std::vector<int> column;  // kColumns[k] is field column[k]
  size_t width = 0;
  std::map<std::string, int> seen;  // "figure\nmethod\ntrial" -> line
  std::istringstream in(text);
  std::string raw;
  int line = 0;
  while (std::getline(in, raw)) {
    ++line;
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    if (line == 1 && raw.compare(0, 3, "\xEF\xBB\xBF") == 0) raw.erase(0, 3);  // a UTF-8 byte-order mark
    const std::string t = trimmed(raw);
    if (t.empty() || t[0] == '#') continue;
    const std::string where = file + ": line " + std::to_string(line);
    const std::vector<std::string> fields = fields_of(raw, where);
    if (column.empty()) {
      width = fields.size();
      for (const char* name : kColumns) {
        int found = -1;
        for (size_t k = 0; k < fields.size(); ++k) {
          if (lowered(fields[k]) != name) continue;
          if (found >= 0) throw std::invalid_argument(where + ": the header names column '" + name + "' twice");
          found = static_cast<int>(k);
        }
        if (found < 0)
          throw std::invalid_argument(where + ": the header has no '" + name +
                                      "' column (it must name figure, method, trial and success, in any order; got '" +
                                      t + "')");
        column.push_back(found);
      }
      continue;
    }
    if (fields.size() != width)
      throw std::invalid_argument(where + ": " + std::to_string(fields.size()) + " fields, but the header has " +
                                  std::to_string(width));
    Trial trial;
    trial.figure = fields[column[0]];
    trial.method = fields[column[1]];
    trial.trial = fields[column[2]];
    trial.line = line;
    for (int k = 0; k < 3; ++k)
      if (fields[column[k]].empty()) throw std::invalid_argument(where + ": empty " + kColumns[k]);
    trial.success = success_of(fields[column[3]], where);
    const std::string key = trial.figure + "\n" + trial.method + "\n" + trial.trial;
    if (const auto it = seen.find(key); it != seen.end())
      throw std::invalid_argument(where + ": trial '" + trial.trial + "' of " + trial.figure + " by " + trial.method +
                                  " was already given on line " + std::to_string(it->second));
    seen[key] = line;
    trials.push_back(trial);
  }
  if (column.empty())
    throw std::invalid_argument(file + ": no header row (expected one naming figure, method, trial, success)");
  if (trials.empty()) throw std::invalid_argument(file + ": no trials after the header");
  return trials;
}

TrialTally tally_trials(const std::vector<Trial>& trials) {
  TrialTally t;
  std::map<std::pair<std::string, std::string>, std::pair<int, int>> counts;  // (figure, method) -> (successes, trials)
  std::map<std::string, std::pair<int, int>> pooled;                          // method -> (successes, trials)
  for (const Trial& x : trials) {
    if (std::find(t.figures.begin(), t.figures.end(), x.figure) == t.figures.end()) t.figures.push_back(x.figure);
    if (std::find(t.methods.begin(), t.methods.end(), x.method) == t.methods.end()) t.methods.push_back(x.method);
    auto& c = counts[{x.figure, x.method}];
    auto& p = pooled[x.method];
    c.first += x.success;
    p.first += x.success;
    ++c.second;
    ++p.second;
  }
  for (const auto& [key, c] : counts) t.cells[key] = wilson_interval(c.first, c.second);
  for (const std::string& m : t.methods) t.overall.push_back(wilson_interval(pooled[m].first, pooled[m].second));
  return t;
}

std::string percent_text(double fraction) {
  const double pct = 100 * fraction;
  for (int digits = 1; digits <= 3; ++digits) {
    const std::string s = fixed_text(pct, digits);
    if (std::fabs(std::strtod(s.c_str(), nullptr) - pct) < 1e-9) return s;
  }
  return fixed_text(pct, 1);
}

TallyTable tally_table(const TrialTally& tally) {
  TallyTable table;
  table.header.push_back("Figure");
  for (const std::string& m : tally.methods) table.header.push_back(m);
  for (const std::string& f : tally.figures) {
    std::vector<std::string> row = {f};
    for (const std::string& m : tally.methods) {
      const auto it = tally.cells.find({f, m});
      row.push_back(it == tally.cells.end() ? "-" : cell_text(it->second));
    }
    table.rows.push_back(row);
  }
  std::vector<std::string> overall = {"Overall"};
  for (const SuccessCount& c : tally.overall) overall.push_back(cell_text(c));
  table.rows.push_back(overall);
  table.note =
      "Each cell: success rate in % [Wilson score 95 % interval, z = 1.959964] (successes/trials); "
      "Overall pools every trial of the method. Rates are exact when they have at most three decimals.";
  return table;
}

std::string tally_markdown(const TrialTally& tally, const std::string& title) {
  const TallyTable table = tally_table(tally);
  std::ostringstream out;
  out << "## " << title << "\n\n" << table.note << "\n\n|";
  for (const std::string& h : table.header) out << " " << markdown_cell(h) << " |";
  out << "\n|";
  for (size_t k = 0; k < table.header.size(); ++k) out << (k == 0 ? "---|" : "---:|");
  out << "\n";
  for (size_t r = 0; r < table.rows.size(); ++r) {
    const bool overall = r + 1 == table.rows.size();
    out << "|";
    for (size_t k = 0; k < table.rows[r].size(); ++k) {
      const std::string c = markdown_cell(table.rows[r][k]);
      out << " " << (overall && k == 0 ? "**" + c + "**" : c) << " |";
    }
    out << "\n";
  }
  return out.str();
}

std::string tally_latex(const TrialTally& tally, const std::string& title) {
  const TallyTable table = tally_table(tally);
  std::ostringstream out;
  out << "% atlas-bench tally; needs \\usepackage{booktabs}\n\\begin{table}[t]\n\\centering\n\\caption{"
      << latex_escape(title) << ". " << latex_escape(table.note) << "}\n\\begin{tabular}{l";
  for (size_t k = 1; k < table.header.size(); ++k) out << "r";
  out << "}\n\\toprule\n";
  for (size_t k = 0; k < table.header.size(); ++k) out << (k ? " & " : "") << latex_escape(table.header[k]);
  out << " \\\\\n\\midrule\n";
  for (size_t r = 0; r < table.rows.size(); ++r) {
    if (r + 1 == table.rows.size()) out << "\\midrule\n";
    for (size_t k = 0; k < table.rows[r].size(); ++k) out << (k ? " & " : "") << latex_escape(table.rows[r][k]);
    out << " \\\\\n";
  }
  out << "\\bottomrule\n\\end{tabular}\n\\end{table}\n";
  return out.str();
}

std::vector<Trial> check_trials_file(const std::string& path, const std::string& named_by) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(named_by + ": cannot open " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return parse_trials(text.str(), path);
}

}  // namespace atlas
