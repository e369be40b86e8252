// The human-readable table of an `evaluate` result document.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace atlas {

/// One fixed-width row per mesh record of `doc["meshes"]`: id, vertices, mass, static verdict and
/// margin, TRD, final tilt, DSO angle and verdict, or the error.
std::string evaluate_table(const nlohmann::json& doc);

}  // namespace atlas
