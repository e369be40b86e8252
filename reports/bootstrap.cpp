#include "reports/bootstrap.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

#include "engine/random/counter_rng.h"

namespace atlas {

BootstrapDraws::BootstrapDraws(const std::string& key, uint64_t seed)
    : base_(splitmix64(fnv1a(key) ^ splitmix64(seed))) {}

std::vector<size_t> BootstrapDraws::resample(int b, size_t n) const {
  std::vector<size_t> picks(n);
  uint64_t state = splitmix64(base_ ^ static_cast<uint64_t>(b));
  for (size_t i = 0; i < n; ++i) {
    state = splitmix64(state);
    picks[i] = static_cast<size_t>(unit_interval(state) * static_cast<double>(n)) % n;
  }
  return picks;
}

std::pair<double, double> percentile_interval(std::vector<double> samples, double level) {
  if (samples.empty()) throw std::invalid_argument("percentile_interval: no samples");
  std::sort(samples.begin(), samples.end());
  const double tail = (1 - level) / 2;
  auto at = [&](double q) {
    const size_t k =
        std::min(samples.size() - 1, static_cast<size_t>(std::floor(q * static_cast<double>(samples.size()))));
    return samples[k];
  };
  return {at(tail), at(1 - tail)};
}

std::optional<Estimate> bootstrap_mean(const std::vector<double>& values, const std::string& key,
                                       const BootstrapSettings& s) {
  if (values.empty()) return std::nullopt;
  const size_t n = values.size();
  Estimate e;
  e.n = n;
  for (double v : values) e.mean += v / static_cast<double>(n);
  std::vector<double> means(static_cast<size_t>(s.resamples));
  const BootstrapDraws draws(key, s.seed);
  for (int b = 0; b < s.resamples; ++b) {
    double sum = 0;
    for (size_t i : draws.resample(b, n)) sum += values[i];
    means[static_cast<size_t>(b)] = sum / static_cast<double>(n);
  }
  std::tie(e.low, e.high) = percentile_interval(std::move(means), s.level);
  return e;
}

std::optional<Estimate> bootstrap_mean_difference(const std::vector<double>& a, const std::vector<double>& b,
                                                  const std::string& key, const BootstrapSettings& s) {
  if (a.size() != b.size()) throw std::invalid_argument("bootstrap_mean_difference: pairs of unequal length");
  std::vector<double> d(a.size());
  for (size_t i = 0; i < a.size(); ++i) d[i] = b[i] - a[i];
  return bootstrap_mean(d, key, s);
}

}  // namespace atlas
