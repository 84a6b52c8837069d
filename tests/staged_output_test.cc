// StagedOutput: a run's files replace the output folder as one unit.
#include "core/util/staged_output.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "tests/test_util.h"

namespace fowtccd {
namespace {
namespace fs = std::filesystem;

// Every entry of `dir` (name -> content); folders as "<dir>".
std::map<std::string, std::string> Snapshot(const std::string& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::directory_iterator(dir)) {
    m[e.path().filename().string()] =
        e.is_directory() ? "<dir>" : testing::ReadFile(e.path().string());
  }
  return m;
}

// Names in `base` other than the output folders `keep`: temporaries left.
std::vector<std::string> Leftovers(const std::string& base,
                                   const std::set<std::string>& keep) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(base)) {
    const std::string n = e.path().filename().string();
    if (!keep.count(n)) out.push_back(n);
  }
  return out;
}

TEST(StagedOutput, NothingWrittenBeforeCommit) {
  const std::string base = testing::TempDir("staged");
  const std::string dir = base + "/out";
  {
    StagedOutput out(dir);
    out.Add("a.txt", "alpha");
    EXPECT_FALSE(fs::exists(dir));
  }
  EXPECT_FALSE(fs::exists(dir));  // abandoned: nothing left behind
  EXPECT_TRUE(fs::is_empty(base));
}

TEST(StagedOutput, CommitWritesEveryFileTheManifestAndNoTemporaries) {
  const std::string base = testing::TempDir("staged");
  const std::string dir = base + "/out/nested";
  StagedOutput out(dir);
  out.Add("a.txt", "alpha");
  out.Add("b.json", "{}\n");
  out.Commit();
  const auto files = Snapshot(dir);
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files.at("a.txt"), "alpha");
  EXPECT_EQ(files.at("b.json"), "{}\n");
  EXPECT_EQ(files.at(StagedOutput::kManifest), "fowtccd output 1\na.txt\nb.json\n");
  EXPECT_EQ(Leftovers(base + "/out", {"nested"}), std::vector<std::string>{});
}

TEST(StagedOutput, SecondRunReplacesEveryFileOfTheFirst) {
  const std::string base = testing::TempDir("staged");
  const std::string dir = base + "/out";
  StagedOutput first(dir);
  first.Add("operating_points.csv", "old rows\n");
  first.Add("summary.json", "{\"old\": 1}\n");
  first.Commit();
  // e.g. an unstable `trim` writes summary.json only: the old CSV must go.
  StagedOutput second(dir + "/");
  second.Add("summary.json", "{\"new\": 2}\n");
  second.Commit();
  const auto files = Snapshot(dir);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files.at("summary.json"), "{\"new\": 2}\n");
  EXPECT_EQ(files.at(StagedOutput::kManifest), "fowtccd output 1\nsummary.json\n");
  EXPECT_EQ(Leftovers(base, {"out"}), std::vector<std::string>{});
}

TEST(StagedOutput, ReplacesAnEmptyFolderAndKeepsAUsableMode) {
  const std::string base = testing::TempDir("staged");
  const std::string dir = base + "/out";
  fs::create_directory(dir);
  StagedOutput out(dir);
  out.Add("a.txt", "alpha");
  out.Commit();
  EXPECT_EQ(testing::ReadFile(dir + "/a.txt"), "alpha");
  // Not mkdtemp's 0700: the mode mkdir gives under the same umask.
  fs::create_directory(base + "/ref");
  EXPECT_EQ(fs::status(dir).permissions(), fs::status(base + "/ref").permissions());
  fs::remove(base + "/ref");
  EXPECT_EQ(Leftovers(base, {"out"}), std::vector<std::string>{});
}

// A failure at every step of a commit over an earlier run: the earlier
// folder stays byte for byte, and no temporary folder is left beside it.
TEST(StagedOutput, FailureInTheMiddleOfACommitLeavesThePreviousRunIntact) {
  const std::string base = testing::TempDir("staged");
  const std::string dir = base + "/out";
  StagedOutput first(dir);
  first.Add("a.txt", "first a");
  first.Add("b.txt", "first b");
  first.Commit();
  const auto before = Snapshot(dir);
  for (int k = 0; k <= 4; ++k) {  // files 0..2, the manifest (3), the swap (4)
    StagedOutput second(dir);
    second.Add("a.txt", "second a");
    second.Add("c.txt", "second c");
    second.Add("d.txt", "second d");
    second.FailAtStepForTesting(k);
    EXPECT_TRUE(testing::ThrowsWith([&] { second.Commit(); }, "out")) << k;
    EXPECT_EQ(Snapshot(dir), before) << "step " << k;
    EXPECT_EQ(Leftovers(base, {"out"}), std::vector<std::string>{}) << k;
  }
  // The same failure with no earlier run: no folder at all.
  StagedOutput fresh(base + "/fresh");
  fresh.Add("a.txt", "x");
  fresh.FailAtStepForTesting(0);
  EXPECT_TRUE(testing::ThrowsWith([&] { fresh.Commit(); }, "fresh/a.txt: cannot write"));
  EXPECT_FALSE(fs::exists(base + "/fresh"));
  EXPECT_EQ(Leftovers(base, {"out"}), std::vector<std::string>{});
}

TEST(StagedOutput, RefusesToReplaceAFolderItDidNotWrite) {
  const std::string base = testing::TempDir("staged");
  const std::string dir = base + "/mine";
  fs::create_directory(dir);
  testing::WriteFile(dir + "/thesis.tex", "precious");
  StagedOutput out(dir);
  out.Add("summary.json", "{}");
  EXPECT_TRUE(testing::ThrowsWith([&] { out.Commit(); },
                                  "mine: not replacing a folder fowtccd did not write"));
  EXPECT_EQ(Snapshot(dir), (std::map<std::string, std::string>{{"thesis.tex", "precious"}}));
  // Our folder with a foreign file added later is refused too.
  const std::string ours = base + "/ours";
  StagedOutput first(ours);
  first.Add("summary.json", "{}");
  first.Commit();
  testing::WriteFile(ours + "/notes.txt", "mine");
  const auto before = Snapshot(ours);
  StagedOutput second(ours);
  second.Add("summary.json", "{\"x\": 1}");
  EXPECT_TRUE(testing::ThrowsWith([&] { second.Commit(); }, "holds 'notes.txt'"));
  EXPECT_EQ(Snapshot(ours), before);
  EXPECT_EQ(Leftovers(base, {"mine", "ours"}), std::vector<std::string>{});
}

TEST(StagedOutput, OutPathThatIsAFileIsAnError) {
  const std::string base = testing::TempDir("staged");
  testing::WriteFile(base + "/file", "x");
  StagedOutput out(base + "/file");
  out.Add("a.txt", "alpha");
  EXPECT_TRUE(testing::ThrowsWith([&] { out.Commit(); },
                                  "exists and is not a folder"));
  EXPECT_EQ(testing::ReadFile(base + "/file"), "x");
}

TEST(StagedOutput, BadNamesAreProgrammerErrors) {
  StagedOutput out("x");
  EXPECT_THROW(out.Add("a/b", ""), std::logic_error);
  EXPECT_THROW(out.Add("..", ""), std::logic_error);
  EXPECT_THROW(out.Add(StagedOutput::kManifest, ""), std::logic_error);
  out.Add("a", "");
  EXPECT_THROW(out.Add("a", ""), std::logic_error);
}

// ReplaceFileDurably: the new text replaces the old, the other files stay,
// no temporary is left (not even a stale one from a killed run), and a
// folder that does not exist is an error naming the path.
TEST(ReplaceFileDurably, ReplacesOneFileAndLeavesNoTemporary) {
  const std::string dir = testing::TempDir("replace_file");
  testing::WriteFile(dir + "/results.sqlite", "store");
  // A killed run's temporary is not this call's to remove (the folder's
  // owner does, under its lock: PrepareOuterLoopFolder); its own is gone.
  testing::WriteFile(dir + "/.summary.json.tmp", "stale");
  ReplaceFileDurably(dir, "summary.json", "one");
  ReplaceFileDurably(dir, "summary.json", "two");
  const std::map<std::string, std::string> want = {{".summary.json.tmp", "stale"},
                                                   {"results.sqlite", "store"},
                                                   {"summary.json", "two"}};
  EXPECT_EQ(Snapshot(dir), want);
  EXPECT_TRUE(testing::ThrowsWith([&] { ReplaceFileDurably(dir + "/missing", "a.csv", "x"); },
                                  dir + "/missing/a.csv: cannot write"));
}

}  // namespace
}  // namespace fowtccd
