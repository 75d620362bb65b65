// Deadline's end time: a budget too large for the clock saturates (never expires) instead of
// overflowing into the past, and a non-positive or NaN budget is already expired.
#include <gtest/gtest.h>

#include <limits>

#include "voxprm/core/timer.h"

namespace voxprm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(Deadline, ABudgetPastTheClocksRangeNeverExpires) {
  // steady_clock counts nanoseconds in 64 bits: about 292 years from its epoch.
  for (const double s : {1e308, kInf, 1e10, 9.3e9, std::numeric_limits<double>::max()}) {
    const Deadline d(s);
    EXPECT_FALSE(d.expired()) << s;
    EXPECT_GT(d.remaining(), 1e9) << s;
  }
}

TEST(Deadline, ALongBudgetWithinTheClocksRangeIsKept) {
  const Deadline d(1e6);
  EXPECT_FALSE(d.expired());
  EXPECT_GT(d.remaining(), 1e6 - 60);
  EXPECT_LE(d.remaining(), 1e6);
}

TEST(Deadline, ANonPositiveOrNaNBudgetIsExpired) {
  for (const double s : {0.0, -1.0, -1e308, -kInf, kNaN}) {
    const Deadline d(s);
    EXPECT_TRUE(d.expired()) << s;
    EXPECT_LE(d.remaining(), 0.0) << s;
  }
}

}  // namespace
}  // namespace voxprm
