// PlanStats' field table (planner.h): every field is listed once, under a name no other field
// and no CheckCounters field has, so the writers that iterate the two tables (JSON, CSV, Python)
// give each quantity one name.
#include <gtest/gtest.h>

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "voxprm/planning/planner.h"

namespace voxprm {
namespace {

TEST(PlanStats, TheTableListsEveryFieldOnceUnderItsOwnName) {
  PlanStats s;
  std::vector<const void*> fields;
  std::set<std::string> names;
  std::size_t bytes = 0;
  PlanStats::forEachField(s, [&](const char* name, auto& value) {
    fields.push_back(&value);
    bytes += sizeof value;
    EXPECT_TRUE(names.insert(name).second) << name << " twice";
  });
  CheckCounters::forEachField([&](const char* name, auto) {
    EXPECT_TRUE(names.insert(name).second) << name << " is a CheckCounters name too";
  });
  // No field twice, and (every field being 8 bytes, so without padding) none left out.
  EXPECT_EQ(std::set<const void*>(fields.begin(), fields.end()).size(), fields.size());
  EXPECT_EQ(bytes + sizeof(CheckCounters), sizeof(PlanStats));
}

TEST(PlanStats, TheTableReadsAndWritesTheFields) {
  PlanStats s;
  double v = 1;
  PlanStats::forEachField(s, [&](const char*, auto& value) {
    value = static_cast<std::remove_reference_t<decltype(value)>>(v);
    v += 1;
  });
  EXPECT_EQ(s.roadmap_vertices, 1u);
  EXPECT_EQ(s.samples_drawn, 5u);
  EXPECT_EQ(s.sampler.validity_checks, 10u);
  EXPECT_EQ(s.path_states, v - 1);
  const PlanStats& c = s;
  double sum = 0;
  PlanStats::forEachField(
      c, [&](const char*, const auto& value) { sum += static_cast<double>(value); });
  EXPECT_EQ(sum, (v - 1) * v / 2);
}

}  // namespace
}  // namespace voxprm
