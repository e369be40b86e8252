// Bootstrap confidence intervals over prompts (seeded, reproducible on every platform).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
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

/// The resamples of one bootstrap: resample b draws n indices of [0, n) with replacement from a
/// counter-based generator keyed by (seed, key, b, draw), the same on every platform.
class BootstrapDraws {
 public:
  /// The draws of the bootstrap named `key` under `seed`.
  BootstrapDraws(const std::string& key, uint64_t seed);
  /// The n indices of resample `b`.
  std::vector<size_t> resample(int b, size_t n) const;

 private:
  uint64_t base_;
};

/// The percentile interval of `samples` at `level`: the floor(q m)-th smallest of the m samples
/// for q = (1 - level)/2 and 1 - q. `samples` must not be empty.
std::pair<double, double> percentile_interval(std::vector<double> samples, double level);

/// The mean of `values` and its bootstrap interval: `resamples` draws of n values with replacement
/// from a counter-based generator keyed by (seed, `key`, resample, draw), so the same inputs give
/// the same interval. Empty input gives nullopt.
std::optional<Estimate> bootstrap_mean(const std::vector<double>& values, const std::string& key,
                                       const BootstrapSettings& settings);

/// The mean of b_i - a_i over paired values and its interval, the pairs resampled together.
std::optional<Estimate> bootstrap_mean_difference(const std::vector<double>& a, const std::vector<double>& b,
                                                  const std::string& key, const BootstrapSettings& settings);

}  // namespace atlas
