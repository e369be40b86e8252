#include "metrics/image/render_metric.h"

#include <filesystem>
#include <fstream>
#include <system_error>

#include "engine/image/write_image.h"
#include "engine/io/json_text.h"
#include "engine/io/sha256.h"
#include "engine/io/write_atomic.h"
#include "engine/sim/step_loop.h"

namespace atlas {
namespace {

template <class M>
void append_bytes(std::string& out, const M& m) {
  out.append(reinterpret_cast<const char*>(m.data()), sizeof(typename M::Scalar) * size_t(m.size()));
}

}  // namespace

ViewSettings RenderMetric::gallery_views() {
  ViewSettings v;
  v.rig.views = 4;
  v.rig.distance = 1.4;  // nearer than the CLIP cameras' 2.0: a 1 m object fills half the frame
  v.size = 256;
  v.passes = {"rgb", "normal"};
  v.sheet_every = 1;
  return v;
}

nlohmann::json RenderMetric::parameters() const {
  std::string passes;
  for (const std::string& p : views_.passes) passes += (passes.empty() ? "" : ",") + p;
  return {{"views", views_.rig.views},
          {"size", views_.size},
          {"elevation", views_.rig.elevation_deg},
          {"distance", views_.rig.distance},
          {"fovy", views_.rig.fovy_deg},
          {"spp", views_.shade.spp},
          {"passes", passes},
          {"fall", fall_},
          {"center", "bbox"},
          {"fall_dt", "auto"}};
}

std::vector<std::string> RenderMetric::keys() const {
  return {"render_dir", "render_sheets", "render_fall", "render_albedo", "render_warnings"};
}

nlohmann::json RenderMetric::evaluate(const MetricInput& in) const {
  nlohmann::json out = {{"render_dir", nullptr},
                        {"render_sheets", nullptr},
                        {"render_fall", nullptr},
                        {"render_albedo", nullptr},
                        {"render_warnings", nlohmann::json::array()}};
  if (in.files_root.empty()) {
    out["render_warnings"].push_back(
        "no results store to write renders into (the render metric runs in atlas-bench run)");
    return out;
  }
  const Mesh& m = in.upright;
  std::string bytes = in.id + '\0' + m.texture + '\0' + json_text(parameters(), -1) + '\0' + in.profile.name + '\0' +
                      in.platform.name + '\0';
  append_bytes(bytes, m.V);
  append_bytes(bytes, m.F);
  append_bytes(bytes, m.UV);
  append_bytes(bytes, m.C);
  const std::string name = "renders/" + in.id + "-" + sha256_hex(bytes).substr(0, 12);
  const std::filesystem::path dir = std::filesystem::path(in.files_root) / name;
  const std::filesystem::path summary = dir / "render.json";
  nlohmann::json made;
  if (std::filesystem::is_regular_file(summary)) {
    made = nlohmann::json::parse(std::ifstream(summary), nullptr, false);
  }
  if (!made.is_object()) {
    const std::string tmp = temporary_name_for(dir.string());
    std::error_code ec;
    std::filesystem::remove_all(tmp, ec);
    try {
      const RenderedViews r = render_views(m, views_, tmp);
      made = {{"albedo", r.albedo_source},
              {"warnings", r.warnings},
              {"fall", nullptr},
              {"sheets", nlohmann::json::object()}};
      for (const std::string& p : views_.passes) made["sheets"][p] = "sheet_" + p + ".png";
      if (fall_) {
        SimSettings sim;
        sim.dt = 0;  // the body's stable step
        std::vector<std::string> warnings;
        try {
          write_image(tmp + "/fall.png", fall_strip(m, in.mass, in.profile, in.platform, in.contacts, sim,
                                                    FallStripSettings{}, &warnings));
          made["fall"] = "fall.png";
        } catch (const IntegrationUnstable& e) {
          made["warnings"].push_back(std::string("no filmstrip: ") + e.what());
        }
      }
      write_file_atomic(tmp + "/render.json", json_text(made) + "\n");
      std::filesystem::rename(tmp, dir, ec);
      if (ec) {  // another process finished the same folder first: theirs is the same
        std::filesystem::remove_all(tmp, ec);
        if (!std::filesystem::is_regular_file(summary))
          throw std::runtime_error(dir.string() + ": cannot be put in place");
      }
    } catch (...) {
      std::filesystem::remove_all(tmp, ec);
      throw;
    }
  }
  out["render_dir"] = name;
  out["render_albedo"] = made["albedo"];
  out["render_warnings"] = made["warnings"];
  nlohmann::json sheets = nlohmann::json::object();
  for (const auto& [pass, file] : made["sheets"].items()) sheets[pass] = name + "/" + file.get<std::string>();
  out["render_sheets"] = sheets;
  if (made["fall"].is_string()) out["render_fall"] = name + "/" + made["fall"].get<std::string>();
  return out;
}

}  // namespace atlas
