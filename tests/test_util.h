// Helpers shared by the tests.
#ifndef FOWTCCD_TESTS_TEST_UTIL_H_
#define FOWTCCD_TESTS_TEST_UTIL_H_

#include <gtest/gtest.h>

#include <exception>
#include <string>
#include <typeinfo>
#include <utility>
#include <vector>

#include "core/config/study_config.h"
#include "core/util/error.h"

namespace fowtccd {
class LpvModel;
}  // namespace fowtccd

namespace fowtccd::testing {

// The shipped default study, loaded once.
const StudyConfig& DefaultConfig();

// The ROM LPV model of the default study's nominal plant, built once.
const LpvModel& NominalRomLpv();

// A fresh empty folder under the system temp dir.
std::string TempDir(const std::string& tag);

// Writes `text` to `path`.
void WriteFile(const std::string& path, const std::string& text);
std::string ReadFile(const std::string& path);

// Runs `command` through the shell; its exit code (-1 if it did not exit)
// and its stdout and stderr together.
struct CommandRun {
  int code;
  std::string out;
};
CommandRun RunCommand(const std::string& command);

// The version `fowtccd --version` prints (FOWTCCD_CLI_PATH's), without
// "fowtccd " and the newline; every summary.json carries it.
std::string CliVersion();

// `text` with each pair's first string replaced by its second (each must
// occur: a missing one is a test failure).
std::string Edited(std::string text,
                   const std::vector<std::pair<std::string, std::string>>& edits);

// The default config on a 60 s horizon with 241 nodes (a plant evaluation
// in ~0.2 s), with `more` edits, as dir/short.yaml; returns its path.
std::string ShortSweepConfig(const std::string& dir,
                             const std::vector<std::pair<std::string, std::string>>& more = {});

// Path of a file in ../shared/data, or "" when the shared data is absent
// (callers GTEST_SKIP with a message).
std::string SharedData(const std::string& relative);

#define FOWTCCD_REQUIRE_SHARED(var, rel)                                   \
  const std::string var = ::fowtccd::testing::SharedData(rel);            \
  if (var.empty()) {                                                       \
    GTEST_SKIP() << "shared data " << rel                                  \
                 << " not found (expected ../shared/data beside the "      \
                    "project, or FOWTCCD_SHARED_DATA): skipping";          \
  }

// Checks that `fn` throws InputError (not merely some std::exception) whose
// message contains `needle`.
template <class Fn>
::testing::AssertionResult ThrowsWith(Fn&& fn, const std::string& needle) {
  try {
    fn();
  } catch (const InputError& e) {
    if (std::string(e.what()).find(needle) != std::string::npos) {
      return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure()
           << "message '" << e.what() << "' lacks '" << needle << "'";
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure()
           << "threw " << typeid(e).name() << " '" << e.what()
           << "', not InputError (wanted '" << needle << "')";
  }
  return ::testing::AssertionFailure() << "no exception (wanted '" << needle
                                       << "')";
}

}  // namespace fowtccd::testing

#endif  // FOWTCCD_TESTS_TEST_UTIL_H_
