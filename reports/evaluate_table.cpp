#include "reports/evaluate_table.h"

#include <cmath>
#include <cstdio>

namespace atlas {
namespace {

std::string num(const nlohmann::json& v, const char* fmt) {
  if (!v.is_number()) return "-";
  char b[48];
  std::snprintf(b, sizeof b, fmt, v.get<double>());
  return b;
}

}  // namespace

std::string evaluate_table(const nlohmann::json& doc) {
  std::string out;
  char line[512];
  const nlohmann::json& params = doc.contains("parameters") ? doc["parameters"] : nlohmann::json::object();
  if (params.contains("platform") && params["platform"] != "plane") {
    out +=
        "# platform " + params["platform"].get<std::string>() + " (trd, tilt); static margin and dso on flat ground\n";
  }
  std::snprintf(line, sizeof line, "%-22s %8s %10s %6s %10s %8s %9s %9s %8s\n", "mesh", "verts", "mass_kg", "stands",
                "margin_deg", "trd", "tilt_deg", "dso_deg", "dso");
  out += line;
  size_t fell_back = 0;
  for (const auto& r : doc.at("meshes")) {
    const std::string id = r.value("id", std::string("?"));
    if (!r["error"].is_null()) {
      std::snprintf(line, sizeof line, "%-22s ERROR %s\n", id.c_str(), r["error"].get<std::string>().c_str());
      out += line;
      continue;
    }
    const nlohmann::json& val = r["validation"];
    const std::string verts = val.is_object() ? std::to_string(val["vertices"].get<int>()) : "-";
    const nlohmann::json margin_deg = r["stability_margin_rad"].is_number()
                                          ? nlohmann::json(r["stability_margin_rad"].get<double>() * 180.0 / M_PI)
                                          : nlohmann::json(nullptr);
    const std::string dso = r.contains("dso_error") && !r["dso_error"].is_null() ? "diverged"
                            : r["dso_unstable"].is_boolean() ? (r["dso_unstable"].get<bool>() ? "unstable" : "stable")
                                                             : "-";
    // A record whose runs needed the stable-step fallback is marked at its TRD (docs/protocol.md §2.9).
    const bool stable_step = r.contains("authors_dt_unstable") && r["authors_dt_unstable"].is_boolean() &&
                             r["authors_dt_unstable"].get<bool>();
    fell_back += stable_step ? 1 : 0;
    const std::string trd = num(r["trd"], "%.4f") + (stable_step ? "*" : "");
    std::snprintf(line, sizeof line, "%-22s %8s %10s %6s %10s %8s %9s %9s %8s\n", id.substr(0, 22).c_str(),
                  verts.c_str(), num(r["mass"], "%.4g").c_str(),
                  r["standable_static"].is_boolean() ? (r["standable_static"].get<bool>() ? "yes" : "no") : "-",
                  num(margin_deg, "%.2f").c_str(), trd.c_str(),
                  num(r["final_tilt_deg"], "%.2f").c_str(), num(r["dso_angle_deg"], "%.2f").c_str(), dso.c_str());
    out += line;
  }
  if (fell_back > 0)
    out += "* " + std::to_string(fell_back) +
           (fell_back == 1 ? " mesh" : " meshes") +
           " ran at the body's stable step: the fixed step was flagged integration_unstable (record: dt, "
           "authors_dt_unstable; --no-dt-fallback keeps the flag)\n";
  return out;
}

}  // namespace atlas
