// The registry of metrics: a name and its parameters in, a Metric out.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "metrics/metric.h"

namespace atlas {

/// The metric called `name` with `params` (a JSON object; missing keys take the paper's
/// defaults). Throws std::invalid_argument naming `source` and the key for an unknown name, an
/// unknown key or a bad value.
std::unique_ptr<Metric> make_metric(const std::string& name, const nlohmann::json& params = nlohmann::json::object(),
                                    const std::string& source = "(default parameters)");

/// The names make_metric accepts, in the order a record is assembled.
std::vector<std::string> metric_names();

}  // namespace atlas
