// The readers' shared text helpers.
#include "core/util/text.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fowtccd {
namespace {

TEST(Text, TrimBlanksAndIsBlank) {
  EXPECT_EQ(TrimBlanks(" \t a b \r"), "a b");
  EXPECT_EQ(TrimBlanks(""), "");
  EXPECT_EQ(TrimBlanks(" \t\r"), "");
  EXPECT_TRUE(IsBlank(" \t\r"));
  EXPECT_TRUE(IsBlank(""));
  EXPECT_FALSE(IsBlank(" x "));
}

TEST(Text, ParseDoubleTakesWholeTokensOnly) {
  double v = -1;
  EXPECT_TRUE(ParseDouble("1.5e3", &v));
  EXPECT_EQ(v, 1500);
  EXPECT_TRUE(ParseDouble("-2", &v));
  EXPECT_EQ(v, -2);
  v = 7;
  for (const char* bad : {"", "1.5x", "abc", "1,5", " 1"}) {
    EXPECT_FALSE(ParseDouble(bad, &v)) << bad;
    EXPECT_EQ(v, 7) << bad;  // untouched
  }
  // Non-finite values parse: the readers report them with their own message.
  EXPECT_TRUE(ParseDouble("nan", &v));
  EXPECT_TRUE(std::isnan(v));
  EXPECT_TRUE(ParseDouble("inf", &v));
  EXPECT_TRUE(std::isinf(v));
}

}  // namespace
}  // namespace fowtccd
