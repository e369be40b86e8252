// The failures that leave a run without a verdict, and the record's name for each. Such a record
// keeps what needs no simulation (the static verdict) and nulls the rest, with the reason.
#pragma once

#include <exception>
#include <stdexcept>
#include <string>

namespace atlas {

/// Thrown when a run was flagged integration_unstable: the explicit step gained energy no force
/// supplies (docs/protocol.md §2.9).
struct IntegrationUnstable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Thrown when a body is off the contact model's scale, so that no simulated verdict means anything:
/// smaller than kSmallestSide, or sinking at rest more than kLargestSinkFraction of its height into
/// the absolute contact springs (docs/protocol.md §2.10).
struct ScaleError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The smallest largest side of a body the simulator steps, m (the contact constants are set for
/// bodies about 1 m tall; at 10 µm the stable step is below a nanosecond).
inline constexpr double kSmallestSide = 1e-5;

/// The smallest volume, as a fraction of the bounding box's, of a body the simulator steps.
inline constexpr double kSmallestVolumeFraction = 1e-6;

/// The largest settled sink, as a fraction of the body's height, that still gives a verdict.
inline constexpr double kLargestSinkFraction = 0.5;

/// A record's "error_kind" for a failure: "integration_unstable", "scale_error" or "error".
inline const char* error_kind_of(const std::exception& e) {
  if (dynamic_cast<const IntegrationUnstable*>(&e) != nullptr) return "integration_unstable";
  if (dynamic_cast<const ScaleError*>(&e) != nullptr) return "scale_error";
  return "error";
}

}  // namespace atlas
