// The statistics tables (PlanStats in planner.h, QueryStats in roadmap_planner.h): every field
// is listed once, under a name no other field and no CheckCounters field has, so the writers
// that iterate the tables (JSON, CSV, Python) give each quantity one name.
#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "voxprm/planning/planner.h"
#include "voxprm/planning/roadmap_planner.h"
#include "voxprm/planning/stats_fields.h"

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
  EXPECT_EQ(s.path_states, v - 2);
  EXPECT_EQ(s.roadmap_path_length, v - 1);
  const PlanStats& c = s;
  double sum = 0;
  PlanStats::forEachField(
      c, [&](const char*, const auto& value) { sum += static_cast<double>(value); });
  EXPECT_EQ(sum, (v - 1) * v / 2);
}

TEST(QueryStats, TheTableListsItsFieldsThenItsSearchsUnderNamesOfTheirOwn) {
  QueryStats q;
  q.connect_s = 1.0;
  q.search.connect_s = 2.0;  // the search's: not listed, the query's connect_s is
  q.search.batches = 3;
  std::set<std::string> names;
  std::set<const void*> fields;
  QueryStats::forEachField(q, [&](const char* name, auto& value) {
    EXPECT_TRUE(names.insert(name).second) << name << " twice";
    fields.insert(&value);
  });
  CheckCounters::forEachField([&](const char* name, auto) {
    EXPECT_TRUE(names.insert(name).second) << name << " is a CheckCounters name too";
  });
  EXPECT_TRUE(fields.count(&q.connect_s) && !fields.count(&q.search.connect_s));
  EXPECT_TRUE(fields.count(&q.path_length) && !fields.count(&q.search.path_length));
  EXPECT_TRUE(fields.count(&q.total_s) && !fields.count(&q.search.solve_s));
  EXPECT_TRUE(fields.count(&q.search.batches) && fields.count(&q.search.roadmap_vertices));
  // Ten of its own, PlanStats' but three.
  std::size_t plan_fields = 0;
  PlanStats::forEachField(q.search, [&](const char*, auto&) { ++plan_fields; });
  EXPECT_EQ(fields.size(), 10 + plan_fields - 3);
}

TEST(StatsFields, PutFieldsWritesEveryFieldOfTheTablesUnderItsName) {
  QueryStats q;
  q.total_s = 0.5;
  q.search.checks.fcl_calls = 7;
  q.search.roadmap_vertices = 40;
  q.search.solve_s = 9.0;  // the query's total_s is listed instead
  std::map<std::string, double> out;
  putFields(out, q);
  std::size_t expected = 0;
  QueryStats::forEachField(q, [&](const char*, const auto&) { ++expected; });
  CheckCounters::forEachField([&](const char*, auto) { ++expected; });
  EXPECT_EQ(out.size(), expected);
  EXPECT_EQ(out.at("total_s"), 0.5);
  EXPECT_EQ(out.at("fcl_calls"), 7);
  EXPECT_EQ(out.at("roadmap_vertices"), 40);
  EXPECT_EQ(out.count("solve_s"), 0u);
  putAlias(out, "time_s", "total_s");
  EXPECT_EQ(out.at("time_s"), 0.5);
}

}  // namespace
}  // namespace voxprm
