// gText: the one %g formatter of the messages (worlds' start/goal checks, the run's preflight).
#include <gtest/gtest.h>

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

}  // namespace rmpbench
