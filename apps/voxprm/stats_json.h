#pragma once
// The statistics tables as JSON keys: every command's report writes its counters through these,
// so that a quantity has the same key in every command (CheckCounters::forEachField,
// PlanStats::forEachField, QueryStats::forEachField).
#include <cstdint>
#include <nlohmann/json.hpp>

#include "voxprm/collision/check_counters.h"
#include "voxprm/planning/planner.h"
#include "voxprm/planning/roadmap_planner.h"

namespace voxprm::cli {

/// j[name] = value for every field of the table.
inline void putFields(nlohmann::json& j, const CheckCounters& c) {
  CheckCounters::forEachField(
      [&](const char* name, std::uint64_t CheckCounters::*m) { j[name] = c.*m; });
}
inline void putFields(nlohmann::json& j, const PlanStats& s) {
  PlanStats::forEachField(s, [&](const char* name, const auto& v) { j[name] = v; });
}
/// QueryStats' fields and its search's check counters.
inline void putFields(nlohmann::json& j, const QueryStats& q) {
  QueryStats::forEachField(q, [&](const char* name, const auto& v) { j[name] = v; });
  putFields(j, q.search.checks);
}

/// A renamed key's old name beside the new one, for one release (README.md, "Changes").
inline void putAlias(nlohmann::json& j, const char* old_key, const char* key) {
  j[old_key] = j.at(key);
}

}  // namespace voxprm::cli
