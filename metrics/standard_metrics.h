// The benchmark's four simulator metrics as Metric objects (docs/protocol.md §3): static stability, TRD over
// the 2 s run, the DSO protocol, and success under perturbation.
#pragma once

#include "engine/sim/simulate.h"
#include "metrics/dso_protocol.h"
#include "metrics/metric.h"
#include "metrics/perturbation_success.h"

namespace atlas {

/// Support polygon, standability and stability margin, without simulation.
class StaticMetric : public Metric {
 public:
  /// `support_tolerance`: the support band as a fraction of the mesh height (0.5 %).
  explicit StaticMetric(double support_tolerance = 0.005) : tolerance_(support_tolerance) {}
  std::string name() const override { return "static"; }
  nlohmann::json parameters() const override;
  std::vector<std::string> keys() const override;
  nlohmann::json evaluate(const MetricInput& in) const override;

 private:
  double tolerance_;
};

/// The contact-sink warning's threshold: a settled sink above 0.5 % of the body's height.
constexpr double kSinkWarningFraction = 0.005;

/// TRD (Atlas3D eq. 8), final up axis and tilt of the run from rest on the platform (the φ = (0, 0)
/// trial's start). A dt of 0 is "auto": the body's stable step (PlacedBody::stable_dt), recorded as "dt".
class TrdMetric : public Metric {
 public:
  /// `sim`: dt, T and TRD's quadrature step.
  explicit TrdMetric(const SimSettings& sim = SimSettings{}) : sim_(sim) {}
  std::string name() const override { return "trd"; }
  nlohmann::json parameters() const override;
  std::vector<std::string> keys() const override;
  nlohmann::json evaluate(const MetricInput& in) const override;

 private:
  SimSettings sim_;
};

/// DSO's stability protocol angle and verdict; a run that blows up is recorded in dso_error.
class DsoMetric : public Metric {
 public:
  /// `settings`: 10 s at 1 ms, unstable above 20 degrees.
  explicit DsoMetric(const DsoSettings& settings = DsoSettings{}) : settings_(settings) {}
  std::string name() const override { return "dso"; }
  nlohmann::json parameters() const override;
  std::vector<std::string> keys() const override;
  nlohmann::json evaluate(const MetricInput& in) const override;

 private:
  DsoSettings settings_;
};

/// Success rate under random tilts, one per phi_max (paper §5, Table 2).
class PerturbationMetric : public Metric {
 public:
  /// `settings`: phi_max values, trials, seed, run length and the 3 % rule.
  explicit PerturbationMetric(const PerturbationSettings& settings = PerturbationSettings{}) : settings_(settings) {}
  std::string name() const override { return "perturbation"; }
  nlohmann::json parameters() const override;
  std::vector<std::string> keys() const override;
  nlohmann::json evaluate(const MetricInput& in) const override;

 private:
  PerturbationSettings settings_;
};

}  // namespace atlas
