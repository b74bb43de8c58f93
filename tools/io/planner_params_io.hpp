// Reading a "planner" block onto PlannerParams: a scenario's (docs/FORMATS.md)
// or a robot file's defaults (its own "planner" block, which a scenario's
// block overrides key by key). Host only; throws LoadError naming the key.
#pragma once

#include "handplan/planner/params.hpp"
#include "json_reader.hpp"

namespace handplan::io {

// Reads the keys present in `block` onto `params`; absent keys keep their
// values. `seed` is accepted only when seed_given is not null (a seed belongs
// to a query, not to a robot); *seed_given is set when it was read.
void read_planner_block(JsonObject& block, PlannerParams& params, bool* seed_given);

}  // namespace handplan::io
