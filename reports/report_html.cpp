#include "reports/report_html.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <sstream>

#include "engine/io/json_text.h"
#include "reports/report_tables.h"

namespace atlas {
namespace {

std::string text_of(const nlohmann::json& j) { return j.is_string() ? j.get<std::string>() : json_text(j, -1); }

const char kStyle[] = R"(body{font-family:sans-serif;margin:2em;max-width:1200px;color:#222}
table{border-collapse:collapse;margin:0.5em 0 1.5em}caption{text-align:left;font-weight:bold;padding:0.3em 0}
th,td{border-bottom:1px solid #ccc;padding:0.25em 0.6em;text-align:right;font-size:0.9em}
th:first-child,td:first-child{text-align:left}th{background:#f3f3f3}
.figures img{max-width:48%;margin:0.5em 1%;border:1px solid #ddd}.note{color:#555;font-size:0.85em}
.provenance td,td.text{text-align:left}
.gallery{display:flex;flex-wrap:wrap;gap:1em}.card{border:1px solid #ccc;border-radius:6px;padding:0.6em;width:100%}
.card h3{margin:0 0 0.3em;font-size:1em}.card .rows{display:flex;flex-wrap:wrap;gap:0.8em}
.card .row{flex:1 1 45%;min-width:420px}.card img{width:100%;display:block;margin:0.2em 0;border:1px solid #eee}
.verdict{font-size:0.85em;color:#444})";

/// The report's gallery: one card per prompt, each of its rows (source/method) with the rgb and
/// normal contact sheets and the fall filmstrip the render metric wrote (paths relative to the
/// store; the page sits in <store>/report/).
void write_gallery(std::ostringstream& o, const ReportData& d) {
  std::vector<std::string> ids;
  for (const ReportRow& r : d.store.rows)
    if ((!r.render_sheets.empty() || !r.render_fall.empty()) && std::find(ids.begin(), ids.end(), r.id) == ids.end())
      ids.push_back(r.id);
  if (ids.empty()) return;
  std::sort(ids.begin(), ids.end());
  o << "<h2>Gallery</h2>\n<p class=\"note\">Each row's views (rgb, then normals) and its 2 s TRD run at t = 0, 0.25, "
       "0.5, 1 and 2 s, as the render metric drew them.</p>\n<div class=\"gallery\" id=\"gallery\">\n";
  auto img = [&](const std::string& file, const std::string& alt) {
    o << "<a href=\"../" << html_escape(file) << "\"><img src=\"../" << html_escape(file) << "\" alt=\""
      << html_escape(alt) << "\" loading=\"eager\"></a>\n";
  };
  for (const std::string& id : ids) {
    std::string prompt;
    for (const ReportRow& r : d.store.rows)
      if (r.id == id && !r.prompt.empty()) prompt = r.prompt;
    o << "<div class=\"card\" id=\"card-" << html_escape(id) << "\"><h3>" << html_escape(id) << ": "
      << html_escape(prompt) << "</h3>\n<div class=\"rows\">\n";
    for (const ReportRow& r : d.store.rows) {
      if (r.id != id) continue;
      char trd[64] = "TRD n/a";
      if (r.trd) std::snprintf(trd, sizeof trd, "TRD %.4f", *r.trd);
      const std::optional<bool> up = stands(r);
      const std::optional<double> success = success_at(r, d.phi_table1);
      char succ[64] = "";
      if (success) std::snprintf(succ, sizeof succ, ", success %.2f at phi_max %.2g", *success, d.phi_table1);
      o << "<div class=\"row\"><b>" << html_escape(row_label(r)) << "</b> <span class=\"verdict\">" << trd << " ("
        << (up ? (*up ? "stands" : "falls") : "no verdict") << ")" << succ;
      if (!r.error.empty()) o << ", error: " << html_escape(r.error);
      o << " <a href=\"../" << html_escape(r.record) << "\">record</a></span>\n";
      for (const char* pass : {"rgb", "normal"}) {
        const auto it = r.render_sheets.find(pass);
        if (it != r.render_sheets.end()) img(it->second, row_label(r) + " " + pass + " views");
      }
      if (!r.render_fall.empty()) img(r.render_fall, row_label(r) + " fall filmstrip");
      o << "</div>\n";
    }
    o << "</div></div>\n";
  }
  o << "</div>\n";
}

}  // namespace

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string report_html(const ReportData& d, const std::vector<std::string>& figures) {
  const nlohmann::json& run = d.store.run;
  const nlohmann::json suite = run.value("suite", nlohmann::json::object());
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>atlas-bench report: "
    << html_escape(text_of(suite.value("name", nlohmann::json("run")))) << "</title>\n<style>" << kStyle
    << "</style></head>\n<body>\n<h1>atlas-bench report: "
    << html_escape(text_of(suite.value("name", nlohmann::json("run")))) << "</h1>\n";
  o << "<table class=\"provenance\" id=\"provenance\"><caption>Provenance</caption>\n";
  const std::vector<std::pair<std::string, std::string>> facts = {
      {"tool", text_of(run.value("tool", nlohmann::json("")))},
      {"version", text_of(run.value("version", nlohmann::json("")))},
      {"git commit", text_of(run.value("git_commit", nlohmann::json("")))},
      {"suite", text_of(suite.value("path", nlohmann::json("")))},
      {"suite sha256", text_of(suite.value("sha256", nlohmann::json("")))},
      {"rows", text_of(run.value("rows", nlohmann::json(0)))},
      {"methods", text_of(run.value("method_order", nlohmann::json::array()))},
      {"metrics", text_of(run.value("metrics", nlohmann::json::array()))},
      {"physics", text_of(run.value("physics", nlohmann::json::object()))},
      {"metric parameters", text_of(run.value("metric_parameters", nlohmann::json::object()))},
      {"run.json", "../run.json"}};
  for (const auto& [k, v] : facts) {
    o << "<tr><th>" << html_escape(k) << "</th><td>";
    if (k == "run.json")
      o << "<a href=\"../run.json\">run.json</a>";
    else
      o << html_escape(v);
    o << "</td></tr>\n";
  }
  o << "</table>\n";
  if (!figures.empty()) {
    o << "<div class=\"figures\" id=\"figures\">\n";
    for (const std::string& f : figures)
      o << "<a href=\"" << html_escape(f) << "\"><img src=\"" << html_escape(f) << "\" alt=\"" << html_escape(f)
        << "\"></a>\n";
    o << "</div>\n";
  }
  for (const ReportTable& t : report_tables(d)) {
    o << "<table class=\"report\"><caption>" << html_escape(t.title) << "</caption>\n<tr>";
    for (const std::string& h : t.header) o << "<th>" << html_escape(h) << "</th>";
    o << "</tr>\n";
    for (size_t r = 0; r < t.rows.size(); ++r) {
      o << "<tr>";
      for (size_t c = 0; c < t.rows[r].size(); ++c) {
        const std::string& cell = t.rows[r][c];
        const bool text =
            c > 0 && !cell.empty() && std::isalpha(static_cast<unsigned char>(cell[0])) && cell != "error";
        o << (text ? "<td class=\"text\">" : "<td>");
        if (c == 0 && r < t.links.size() && !t.links[r].empty())
          o << "<a href=\"../" << html_escape(t.links[r]) << "\">" << html_escape(t.rows[r][c]) << "</a>";
        else
          o << html_escape(t.rows[r][c]);
        o << "</td>";
      }
      o << "</tr>\n";
    }
    o << "</table>\n";
    if (!t.note.empty()) o << "<p class=\"note\">" << html_escape(t.note) << "</p>\n";
  }
  write_gallery(o, d);
  o << "<script>window.addEventListener('load',()=>{for(const i of "
       "document.images)i.dataset.naturalWidth=i.naturalWidth;})"
       "</script>\n</body></html>\n";
  return o.str();
}

}  // namespace atlas
