// Bootstrap confidence intervals over prompts (seeded, reproducible on every platform).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace atlas {

/// A mean with its percentile bootstrap interval.
struct Estimate {
  double mean = 0;
  double low = 0, high = 0;  ///< the 2.5 % and 97.5 % percentiles of the resampled means
  size_t n = 0;              ///< values behind it
};

/// Bootstrap settings: 1000 resamples, 95 % interval, seed 0.
struct BootstrapSettings {
  int resamples = 1000;
  double level = 0.95;
  uint64_t seed = 0;
};

/// The mean of `values` and its bootstrap interval: `resamples` draws of n values with replacement
/// from a counter-based generator keyed by (seed, `key`, resample, draw), so the same inputs give
/// the same interval. Empty input gives nullopt.
std::optional<Estimate> bootstrap_mean(const std::vector<double>& values, const std::string& key,
                                       const BootstrapSettings& settings);

/// The mean of b_i - a_i over paired values and its interval, the pairs resampled together.
std::optional<Estimate> bootstrap_mean_difference(const std::vector<double>& a, const std::vector<double>& b,
                                                  const std::string& key, const BootstrapSettings& settings);

}  // namespace atlas
