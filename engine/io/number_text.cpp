#include "engine/io/number_text.h"

#include <cstdio>

namespace atlas {

std::string fixed_text(double value, int digits) {
  const int n = std::snprintf(nullptr, 0, "%.*f", digits, value);
  std::string out(static_cast<size_t>(n > 0 ? n : 0), '\0');
  std::snprintf(out.data(), out.size() + 1, "%.*f", digits, value);
  return out;
}

std::string fixed_text(const std::optional<double>& value, int digits, const std::string& missing) {
  return value ? fixed_text(*value, digits) : missing;
}

}  // namespace atlas
