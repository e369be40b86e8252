// Numbers as the tables, logs and messages write them.
#pragma once

#include <optional>
#include <string>

namespace atlas {

/// `value` with `digits` digits after the point, as printf's %.*f writes it ("0.026" for 0.0257, 3).
std::string fixed_text(double value, int digits);

/// fixed_text of `value`, or `missing` when there is none.
std::string fixed_text(const std::optional<double>& value, int digits, const std::string& missing = "-");

}  // namespace atlas
