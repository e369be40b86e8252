// Every item record a report reads is checked before any number of it is used: its fields' types
// and ranges against results/schema/item.schema.json (and record.schema.json, whose fields it
// shares), every number finite, and its configuration the one run.json records. A store that
// fails is refused: a report that dropped an item, or counted a TRD of -5 as standing, would state
// a result the store does not hold.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace atlas {

/// The first problem of `item`, an item record of a store whose run.json is `run`: "<field>: <what
/// is wrong>", or "" when there is none.
std::string item_problem(const nlohmann::json& item, const nlohmann::json& run);

}  // namespace atlas
