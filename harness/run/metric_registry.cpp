#include "harness/run/metric_registry.h"

#include <stdexcept>

#include "engine/sim/step_loop.h"
#include "metrics/image/clip_metric.h"
#include "metrics/image/render_metric.h"
#include "metrics/metric_params.h"
#include "metrics/mujoco_dso.h"
#include "metrics/standard_metrics.h"

namespace atlas {

namespace {

/// The camera circle, image side and samples per pixel of a metric that renders (render, clip).
void read_views(MetricParams& p, OrbitRig& rig, int& size, int& spp) {
  rig.views = static_cast<int>(p.whole("views", rig.views));
  size = static_cast<int>(p.whole("size", size));
  rig.elevation_deg = p.number("elevation", rig.elevation_deg);
  rig.distance = p.number("distance", rig.distance);
  rig.fovy_deg = p.number("fovy", rig.fovy_deg);
  spp = static_cast<int>(p.whole("spp", spp));
}

}  // namespace

std::vector<std::string> metric_names() { return {"static", "trd", "perturbation", "dso", "render", "clip"}; }

std::unique_ptr<Metric> make_metric(const std::string& name, const nlohmann::json& params, const std::string& source) {
  MetricParams p(params, source + ": " + name);
  std::unique_ptr<Metric> metric;
  if (name == "static") {
    metric = std::make_unique<StaticMetric>(p.number("support_tolerance_fraction_of_height", 0.005));
  } else if (name == "trd") {
    SimSettings s;
    s.dt = p.step("dt", s.dt);
    s.T = p.number("T", s.T);
    s.sample_dt = p.number("trd_sample_dt", s.sample_dt);
    // dt, sample step and T must fit together ("auto" always does); the message names where they came from.
    if (s.dt > 0) {
      try {
        loop_shape(s);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(source + ": trd.dt / trd.T: " + e.what());
      }
    }
    metric = std::make_unique<TrdMetric>(s);
  } else if (name == "dso") {
    DsoSettings s;
    s.T = p.number("T", s.T);
    s.dt = p.number("dt", s.dt);
    s.threshold_deg = p.number("threshold_deg", s.threshold_deg);
    const std::string engine = p.text("engine", "mujoco");
    try {
      s.engine = parse_dso_engine(engine);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(source + ": dso.engine: " + e.what());
    }
    if (s.engine == DsoEngine::kMujoco && !mujoco_available())
      throw std::invalid_argument(source +
                                  ": dso.engine mujoco: this build has no MuJoCo (run scripts/setup.sh, "
                                  "then scripts/build.sh) or use engine native");
    metric = std::make_unique<DsoMetric>(s);
  } else if (name == "perturbation") {
    PerturbationSettings s;
    s.phi_max = p.numbers("phi_max", s.phi_max);
    s.trials = static_cast<int>(p.whole("trials", s.trials));
    if (s.trials < 1) throw std::invalid_argument(source + ": perturbation.trials must be at least 1");
    s.seed = static_cast<uint64_t>(p.whole("seed", static_cast<long>(s.seed)));
    s.sim.T = p.number("T", s.sim.T);
    s.sim.dt = p.step("dt", s.sim.dt);
    s.height_tolerance = p.number("height_tolerance", s.height_tolerance);
    s.early_exit = p.flag("early_exit", s.early_exit);
    try {
      s.rule = parse_success_rule(p.text("success_rule", success_rule_name(s.rule)));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(source + ": perturbation.success_rule: " + e.what());
    }
    s.end_window = p.number("end_window", s.end_window);
    if (!(s.end_window > 0) || s.end_window > s.sim.T)
      throw std::invalid_argument(source + ": perturbation.end_window must be in (0, T]");
    metric = std::make_unique<PerturbationMetric>(s);
  } else if (name == "render") {
    ViewSettings v = RenderMetric::gallery_views();
    read_views(p, v.rig, v.size, v.shade.spp);
    if (v.rig.views < 1 || v.size < 1 || v.shade.spp < 1)
      throw std::invalid_argument(source + ": render.views, render.size and render.spp must be at least 1");
    try {
      v.passes = parse_passes(p.text("passes", "rgb,normal"));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(source + ": render.passes: " + e.what());
    }
    const bool fall = p.flag("fall", true);
    // Recorded for the reader; the gallery always looks at the bounding-box centre and the
    // filmstrip runs at the body's stable step.
    if (p.text("center", "bbox") != "bbox") throw std::invalid_argument(source + ": render.center: only bbox in a run");
    if (p.text("fall_dt", "auto") != "auto") throw std::invalid_argument(source + ": render.fall_dt: only auto");
    metric = std::make_unique<RenderMetric>(v, fall);
  } else if (name == "clip") {
    ClipSettings c;
    c.files.combined = p.text("model", "");
    c.files.image = p.text("image_model", "");
    c.files.text = p.text("text_model", "");
    if (!c.files.combined.empty() && (!c.files.image.empty() || !c.files.text.empty()))
      throw std::invalid_argument(source + ": clip: give model (combined) or image_model and text_model, not both");
    if (c.files.combined.empty() && c.files.image.empty() != c.files.text.empty())
      throw std::invalid_argument(source + ": clip: image_model and text_model go together");
    c.vocabulary = p.text("vocab", "");
    c.threads = static_cast<int>(p.whole("threads", c.threads));
    c.batch = static_cast<int>(p.whole("batch", c.batch));
    read_views(p, c.rig, c.size, c.shade.spp);
    const std::string background = p.text("background", "white");
    if (background == "white")
      c.shade.background = Eigen::Vector3d::Ones();
    else if (background == "black")
      c.shade.background = Eigen::Vector3d::Zero();
    else
      throw std::invalid_argument(source + ": clip.background: white or black");
    if (p.text("center", "bbox") != "bbox") throw std::invalid_argument(source + ": clip.center: only bbox in a run");
    try {
      metric = std::make_unique<ClipMetric>(c);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(source + ": " + e.what());
    }
  } else {
    std::string known;
    for (const std::string& n : metric_names()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown metric '" + name + "' (known: " + known + ")");
  }
  p.reject_unknown();
  return metric;
}

}  // namespace atlas
