// The shared range checks: the exact message of each kind, and the edges each one accepts.
#include "voxprm/core/checks.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <string>
#include <thread>

#include "../support/input_error.h"

namespace voxprm {
namespace {

using testing::messageOf;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kNone = "<no InputError>";

TEST(Checks, InRange) {
  EXPECT_EQ(messageOf([] { requireInRange("relaxation", 27, kRelaxationRange); }),
            "relaxation: must be in 0..26, got 27");
  EXPECT_EQ(messageOf([] { requireInRange("--resolution", 1, kResolutionRange); }),
            "--resolution: must be in 2..2048, got 1");
  EXPECT_EQ(messageOf([] { requireInRange("r", 0, kRelaxationRange); }), kNone);
  EXPECT_EQ(messageOf([] { requireInRange("r", 26, kRelaxationRange); }), kNone);
  EXPECT_TRUE(kResolutionRange.contains(2048));
  EXPECT_FALSE(kResolutionRange.contains(2049));
}

TEST(Checks, WholeInRangeGivesInRangesMessage) {
  EXPECT_EQ(messageOf([] { requireWholeInRange("k", 30, kRelaxationRange); }),
            "k: must be in 0..26, got 30");
  EXPECT_EQ(messageOf([] { requireWholeInRange("k", 2.5, kRelaxationRange); }),
            "k: must be in 0..26, got 2.5");
  EXPECT_EQ(messageOf([] { requireWholeInRange("k", 1e300, kRelaxationRange); }),
            "k: must be in 0..26, got 1e+300");
  EXPECT_EQ(messageOf([] { requireWholeInRange("k", kNaN, kRelaxationRange); }),
            "k: must be in 0..26, got nan");
  EXPECT_EQ(messageOf([] { requireWholeInRange("k", 26, kRelaxationRange); }), kNone);
}

TEST(Checks, AtLeast) {
  EXPECT_EQ(messageOf([] { requireAtLeast("threads", 0, 1); }),
            "threads: must be at least 1, got 0");
  EXPECT_EQ(messageOf([] { requireAtLeast("threads", 1, 1); }), kNone);
}

TEST(Checks, PositiveSeconds) {
  EXPECT_EQ(messageOf([] { requirePositiveSeconds("--time-limit", 0); }),
            "--time-limit: must be a positive number of seconds, got 0");
  EXPECT_EQ(messageOf([] { requirePositiveSeconds("t", kInf); }),
            "t: must be a positive number of seconds, got inf");
  EXPECT_EQ(messageOf([] { requirePositiveSeconds("t", 1e-9); }), kNone);
}

TEST(Checks, NonNegative) {
  EXPECT_EQ(messageOf([] { requireNonNegative("band", -1); }),
            "band: must be a finite number >= 0, got -1");
  EXPECT_EQ(messageOf([] { requireNonNegative("band", kInf); }),
            "band: must be a finite number >= 0, got inf");
  EXPECT_EQ(messageOf([] { requireNonNegative("band", 0); }), kNone);
}

TEST(Checks, Intervals) {
  EXPECT_EQ(messageOf([] { requireInInterval("share", 1.5, 0, 1); }),
            "share: must be in [0, 1], got 1.5");
  EXPECT_EQ(messageOf([] { requireInInterval("share", kNaN, 0, 1); }),
            "share: must be in [0, 1], got nan");
  EXPECT_EQ(messageOf([] { requireInInterval("share", 1, 0, 1); }), kNone);
  EXPECT_EQ(messageOf([] { requireInHalfOpenInterval("scale", 0, 0, 1); }),
            "scale: must be in (0, 1], got 0");
  EXPECT_EQ(messageOf([] { requireInHalfOpenInterval("scale", 1, 0, 1); }), kNone);
}

TEST(Checks, TimeLimitTakesInfinityAsNoLimit) {
  EXPECT_EQ(messageOf([] { requireTimeLimit("--time-limit", 0); }),
            "--time-limit: must be a positive number of seconds, got 0");
  EXPECT_EQ(messageOf([] { requireTimeLimit("t", -kInf); }),
            "t: must be a positive number of seconds, got -inf");
  EXPECT_EQ(messageOf([] { requireTimeLimit("t", kNaN); }),
            "t: must be a positive number of seconds, got nan");
  EXPECT_EQ(messageOf([] { requireTimeLimit("t", kInf); }), kNone);
  EXPECT_EQ(messageOf([] { requireTimeLimit("t", 1e308); }), kNone);
  EXPECT_EQ(messageOf([] { requireTimeLimit("t", 1e-9); }), kNone);
}

// The bound and its reason in the message, computed here as the brief for users states it.
TEST(Checks, ThreadCountUpToEightPerHardwareThread) {
  const unsigned n = std::thread::hardware_concurrency();
  const std::int64_t hw = n == 0 ? 1 : n;
  EXPECT_EQ(hardwareThreads(), hw);
  EXPECT_EQ(maxThreads(), 8 * hw);
  const std::string range = std::to_string(8 * hw) + " (8 x the " + std::to_string(hw) +
                            (hw == 1 ? " hardware thread)" : " hardware threads)");
  EXPECT_EQ(messageOf([] { requireThreadCount("--threads", 1000000000); }),
            "--threads: must be in 1.." + range + ", got 1000000000");
  EXPECT_EQ(messageOf([] { requireThreadCount("threads", 0); }),
            "threads: must be in 1.." + range + ", got 0");
  EXPECT_EQ(messageOf([] { requireThreadCount("--threads", -1, 0); }),
            "--threads: must be in 0.." + range + ", got -1");
  EXPECT_EQ(messageOf([&] { requireThreadCount("t", 8 * hw + 1); }),
            "t: must be in 1.." + range + ", got " + std::to_string(8 * hw + 1));
  EXPECT_EQ(messageOf([&] { requireThreadCount("t", 8 * hw); }), kNone);
  EXPECT_EQ(messageOf([] { requireThreadCount("t", 1); }), kNone);
  EXPECT_EQ(messageOf([] { requireThreadCount("t", 0, 0); }), kNone);
}

TEST(Checks, SeedsAreDecimalAndTake64Bits) {
  EXPECT_EQ(parseSeed("--seed", "0"), 0u);
  EXPECT_EQ(parseSeed("--seed", "18446744073709551615"), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(parseSeed("--seed", "0010"), 10u);  // decimal, not octal
  for (const char* bad : {"-5", "18446744073709551616", "99999999999999999999999", "", "+1", " 1",
                          "1 ", "1.5", "1e3", "0x10", "abc", "-0"})
    EXPECT_EQ(messageOf([&] { (void)parseSeed("--seed", bad); }),
              std::string("--seed: must be a non-negative integer below 2^64, got ") + bad)
        << bad;
}

}  // namespace
}  // namespace voxprm
