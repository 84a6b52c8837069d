#include "core/util/staged_output.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "tests/test_util.h"

namespace fowtccd {
namespace {
namespace fs = std::filesystem;

TEST(StagedOutput, NothingWrittenBeforeCommit) {
  const std::string dir = testing::TempDir("staged") + "/out";
  {
    StagedOutput out(dir);
    out.Add("a.txt", "alpha");
    EXPECT_FALSE(fs::exists(dir));
  }
  EXPECT_FALSE(fs::exists(dir));  // abandoned: nothing left behind
}

TEST(StagedOutput, CommitWritesEveryFileAndNoTemporaries) {
  const std::string dir = testing::TempDir("staged") + "/out/nested";
  StagedOutput out(dir);
  out.Add("a.txt", "alpha");
  out.Add("b.json", "{}\n");
  out.Commit();
  EXPECT_EQ(testing::ReadFile(dir + "/a.txt"), "alpha");
  EXPECT_EQ(testing::ReadFile(dir + "/b.json"), "{}\n");
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++n;
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos);
  }
  EXPECT_EQ(n, 2);
}

TEST(StagedOutput, OutPathThatIsAFileIsAnError) {
  const std::string base = testing::TempDir("staged");
  testing::WriteFile(base + "/file", "x");
  StagedOutput out(base + "/file");
  out.Add("a.txt", "alpha");
  EXPECT_TRUE(testing::ThrowsWith([&] { out.Commit(); },
                                  "exists and is not a folder"));
}

}  // namespace
}  // namespace fowtccd
