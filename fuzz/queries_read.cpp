// Fuzz target: text -> readQueries (the `voxprm query --queries` file), with a round-trip
// oracle.
//
// A refusal must be one InputError line naming the file (reader_fuzz.h); anything else thrown, a
// sanitizer report, or a broken property aborts. Properties of an accepted file: at least one
// query, line numbers increasing and within the file, finite positions, unit quaternions (to
// 1e-12). Round trip: the queries printed at 17 significant digits, one a line between comment
// and blank lines, and read again give the same queries on the lines they were printed on,
// positions bit for bit and quaternions to 1e-15 (the reader normalizes again).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "reader_fuzz.h"
#include "voxprm/problem/queries_file.h"

namespace {

using voxprm::fuzz::fail;

void checkPose(const voxprm::Pose& x, std::size_t line) {
  if (!x.p.allFinite() || !x.q.coeffs().allFinite())
    fail("line " + std::to_string(line) + ": accepted a non-finite pose");
  if (!(std::abs(x.q.norm() - 1.0) <= 1e-12))
    fail("line " + std::to_string(line) + ": accepted a quaternion of norm " +
         std::to_string(x.q.norm()));
}

void printPose(std::ostream& out, const voxprm::Pose& x) {
  out << x.p.x() << ' ' << x.p.y() << ' ' << x.p.z() << ' ' << x.q.x() << ' ' << x.q.y() << ' '
      << x.q.z() << ' ' << x.q.w();
}

bool samePose(const voxprm::Pose& a, const voxprm::Pose& b) {
  return a.p == b.p && (a.q.coeffs() - b.q.coeffs()).norm() <= 1e-15;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  voxprm::fuzz::initScratch("queries_read");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto file = voxprm::fuzz::writeInput("input.txt", text);
  std::vector<voxprm::PoseQuery> queries;
  if (!voxprm::fuzz::readsOrRefuses(file, [&] { queries = voxprm::readQueries(file); })) return 0;
  if (queries.empty()) fail("accepted a file of no queries");
  const auto lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1;
  std::size_t previous = 0;
  for (const voxprm::PoseQuery& q : queries) {
    if (!(q.line > previous && q.line <= lines))
      fail("line " + std::to_string(q.line) + " after line " + std::to_string(previous) + " of " +
           std::to_string(lines));
    previous = q.line;
    checkPose(q.start, q.line);
    checkPose(q.goal, q.line);
  }

  // Query i on line 3 i + 2 (1-based i from 0): "# query i", the query, a blank line.
  std::ostringstream out;
  out << std::setprecision(17);
  for (std::size_t i = 0; i < queries.size(); ++i) {
    out << "# query " << i << "\n";
    printPose(out, queries[i].start);
    out << "  ";
    printPose(out, queries[i].goal);
    out << "  # start, goal\n\n";
  }
  const auto again = voxprm::fuzz::writeInput("again.txt", out.str());
  std::vector<voxprm::PoseQuery> back;
  if (!voxprm::fuzz::readsOrRefuses(again, [&] { back = voxprm::readQueries(again); }))
    fail("refused the queries printed back");
  if (back.size() != queries.size())
    fail("read back " + std::to_string(back.size()) + " queries of " +
         std::to_string(queries.size()));
  for (std::size_t i = 0; i < back.size(); ++i) {
    if (back[i].line != 3 * i + 2)
      fail("query " + std::to_string(i) + " read back on line " + std::to_string(back[i].line));
    if (!samePose(back[i].start, queries[i].start) || !samePose(back[i].goal, queries[i].goal))
      fail("query " + std::to_string(i) + " changed in the round trip");
  }
  return 0;
}
