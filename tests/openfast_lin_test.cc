// Placeholder until the .lin reader lands (issue #3).
#include <gtest/gtest.h>
TEST(OpenFastLin, Pending) { GTEST_SKIP() << "reader not written yet"; }
