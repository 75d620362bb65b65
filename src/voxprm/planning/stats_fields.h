#pragma once
// The statistics tables written into a keyed output: out[name] = value for every field of
// CheckCounters', PlanStats' and QueryStats' tables. The one writer of the CLI's JSON
// (nlohmann::json) and the Python module's dicts (py::dict), so that a quantity has one key in
// both. `Out` is anything with out[const char*] = number.
#include <cstdint>

#include "voxprm/collision/check_counters.h"
#include "voxprm/planning/planner.h"
#include "voxprm/planning/roadmap_planner.h"

namespace voxprm {

template <class Out>
void putFields(Out& out, const CheckCounters& c) {
  CheckCounters::forEachField(
      [&](const char* name, std::uint64_t CheckCounters::*m) { out[name] = c.*m; });
}

/// Every field but s.checks (put those with the CheckCounters the report means).
template <class Out>
void putFields(Out& out, const PlanStats& s) {
  PlanStats::forEachField(s, [&](const char* name, const auto& v) { out[name] = v; });
}

/// QueryStats' table and the query's own check counts (search.checks).
template <class Out>
void putFields(Out& out, const QueryStats& q) {
  QueryStats::forEachField(q, [&](const char* name, const auto& v) { out[name] = v; });
  putFields(out, q.search.checks);
}

/// A renamed key's old name beside the new one, with its value, for one release (README.md,
/// "Changes"). @pre out has `key`
template <class Out>
void putAlias(Out& out, const char* old_key, const char* key) {
  out[old_key] = out[key];
}

}  // namespace voxprm
