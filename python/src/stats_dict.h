#pragma once
// The statistics tables as Python dict keys: every dict of counters is written through these, so
// that a quantity has the same key in every dict, and in the CLI's JSON
// (CheckCounters::forEachField, PlanStats::forEachField, QueryStats::forEachField).
#include <pybind11/pybind11.h>

#include <cstdint>

#include "voxprm/collision/check_counters.h"
#include "voxprm/planning/planner.h"
#include "voxprm/planning/roadmap_planner.h"

namespace voxprm::python {

namespace py = pybind11;

/// d[name] = value for every field of the table.
inline void putFields(py::dict& d, const CheckCounters& c) {
  CheckCounters::forEachField(
      [&](const char* name, std::uint64_t CheckCounters::*m) { d[name] = c.*m; });
}
inline void putFields(py::dict& d, const PlanStats& s) {
  PlanStats::forEachField(s, [&](const char* name, const auto& v) { d[name] = v; });
}
/// QueryStats' fields and its search's check counters.
inline void putFields(py::dict& d, const QueryStats& q) {
  QueryStats::forEachField(q, [&](const char* name, const auto& v) { d[name] = v; });
  putFields(d, q.search.checks);
}

/// A renamed key's old name beside the new one, for one release (README.md, "Changes").
inline void putAlias(py::dict& d, const char* old_key, const char* key) { d[old_key] = d[key]; }

}  // namespace voxprm::python
