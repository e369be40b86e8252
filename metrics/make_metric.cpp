#include "metrics/make_metric.h"

#include "metrics/mujoco_dso.h"

#include <stdexcept>

#include "metrics/metric_params.h"
#include "metrics/standard_metrics.h"
#include "sim/step_loop.h"

namespace atlas {

std::vector<std::string> metric_names() { return {"static", "trd", "perturbation", "dso"}; }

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
    if (s.dt > 0) loop_shape(s);  // dt, sample step and T must fit together ("auto" always does)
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
      throw std::invalid_argument(source + ": dso.engine mujoco: this build has no MuJoCo (run scripts/setup.sh, "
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
  } else {
    std::string known;
    for (const std::string& n : metric_names()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown metric '" + name + "' (known: " + known + ")");
  }
  p.reject_unknown();
  return metric;
}

}  // namespace atlas
