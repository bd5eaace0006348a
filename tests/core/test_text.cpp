// gText: the one %g formatter of the messages (worlds' start/goal checks, the run's preflight);
// counted: a count with its noun in the right number.
#include <gtest/gtest.h>

#include <limits>

#include "rmpbench/core/counted.h"
#include "rmpbench/core/text.h"

namespace rmpbench {

TEST(Text, GTextIsPrintfPercentG) {
  EXPECT_EQ(gText(0.2), "0.2");
  EXPECT_EQ(gText(10.4), "10.4");
  EXPECT_EQ(gText(2.6), "2.6");
  EXPECT_EQ(gText(4), "4");
  EXPECT_EQ(gText(1e-5), "1e-05");
  EXPECT_EQ(gText(123456789.0), "1.23457e+08");
  EXPECT_EQ(gText(-0.25), "-0.25");
}

// The %g style, exact: the generator's messages (once %.17g: "got -0.10000000000000001").
TEST(Text, GTextExactIsTheShortestPercentGThatReadsBack) {
  EXPECT_EQ(gTextExact(0.2), "0.2");
  EXPECT_EQ(gTextExact(-0.1), "-0.1");
  EXPECT_EQ(gTextExact(1e300), "1e+300");
  EXPECT_EQ(gTextExact(4), "4");
  EXPECT_EQ(gTextExact(1000000.5), "1000000.5");  // gText: "1e+06", which reads as the bound
  EXPECT_EQ(gText(1000000.5), "1e+06");
  EXPECT_EQ(gTextExact(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(gTextExact(std::numeric_limits<double>::infinity()), "inf");
}

// Once hand-rolled "line(s)", "cell(s)" and "1 boxes" (rmpbench world).
TEST(Text, CountedGivesTheNounInTheRightNumber) {
  EXPECT_EQ(counted(1, "trial"), "1 trial");
  EXPECT_EQ(counted(0, "trial"), "0 trials");
  EXPECT_EQ(counted(size_t{2}, "unreadable line"), "2 unreadable lines");
  EXPECT_EQ(counted(1, "box", "boxes"), "1 box");
  EXPECT_EQ(counted(3LL, "box", "boxes"), "3 boxes");
  EXPECT_EQ(counted(0, "box", "boxes"), "0 boxes");
}

}  // namespace rmpbench
