#include "reports/bootstrap.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "random/counter_rng.h"

namespace atlas {

std::optional<Estimate> bootstrap_mean(const std::vector<double>& values, const std::string& key,
                                       const BootstrapSettings& s) {
  if (values.empty()) return std::nullopt;
  const size_t n = values.size();
  Estimate e;
  e.n = n;
  for (double v : values) e.mean += v / static_cast<double>(n);
  std::vector<double> means(static_cast<size_t>(s.resamples));
  const uint64_t base = splitmix64(fnv1a(key) ^ splitmix64(s.seed));
  for (int b = 0; b < s.resamples; ++b) {
    double sum = 0;
    uint64_t state = splitmix64(base ^ static_cast<uint64_t>(b));
    for (size_t i = 0; i < n; ++i) {
      state = splitmix64(state);
      sum += values[static_cast<size_t>(unit_interval(state) * static_cast<double>(n)) % n];
    }
    means[static_cast<size_t>(b)] = sum / static_cast<double>(n);
  }
  std::sort(means.begin(), means.end());
  const double tail = (1 - s.level) / 2;
  auto at = [&](double q) {
    const size_t k = std::min(means.size() - 1, static_cast<size_t>(std::floor(q * static_cast<double>(means.size()))));
    return means[k];
  };
  e.low = at(tail);
  e.high = at(1 - tail);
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
