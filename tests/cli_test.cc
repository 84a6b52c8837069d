// The fowtccd commands as a user runs them: exit codes, files, messages.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <nlohmann/json.hpp>

#include "core/util/paths.h"
#include "tests/test_util.h"

namespace fowtccd {
namespace {
namespace fs = std::filesystem;

using CliRun = testing::CommandRun;

CliRun RunProgram(const std::string& program, const std::string& args) {
  return testing::RunCommand(program + " " + args);
}

CliRun Cli(const std::string& args) { return RunProgram(FOWTCCD_CLI_PATH, args); }

int CountFiles(const std::string& dir) {
  if (!fs::exists(dir)) return 0;
  int n = 0;
  for (auto& e : fs::directory_iterator(dir)) (void)e, ++n;
  return n;
}

// The flags each command takes (docs/cli.md).
const std::map<std::string, std::set<std::string>>& CommandFlags() {
  static const std::map<std::string, std::set<std::string>> m = {
      {"trim", {"--config", "--cs", "--cd", "--out"}},
      {"linearize", {"--config", "--threads", "--out"}},
      {"validate-lpv",
       {"--source", "--config", "--extrapolation", "--reduction", "--torque-feedback", "--out"}},
      {"lpv-eval",
       {"--source", "--config", "--wind", "--cs", "--cd", "--plant-interp", "--extrapolation",
        "--reduction", "--torque-feedback", "--out"}},
      {"wind", {"--config", "--case", "--out"}},
      {"solve",
       {"--config", "--source", "--case", "--wind-file", "--theta-max-deg", "--omega-max-radps",
        "--cs", "--cd", "--solver", "--nodes", "--output-constraints", "--trace",
        "--extrapolation", "--plant-interp", "--reduction", "--torque-feedback", "--out"}},
      {"evaluate",
       {"--config", "--cs", "--cd", "--theta-max-deg", "--omega-max-radps", "--plant-model",
        "--threads", "--out"}},
  };
  return m;
}

// A well-formed value of every flag of the CLI (and of two that only the
// libraries define: glog's --v and gflags' --helpfull).
const std::map<std::string, std::string>& FlagSamples() {
  static const std::map<std::string, std::string> m = {
      {"--config", "--config=" + DefaultConfigPath()},
      {"--cs", "--cs=50"},
      {"--cd", "--cd=12"},
      {"--threads", "--threads=1"},
      {"--source", "--source=rom"},
      {"--extrapolation", "--extrapolation=clamp"},
      {"--reduction", "--reduction=residualize"},
      {"--torque-feedback", "--torque-feedback=keep"},
      {"--plant-interp", "--plant-interp=cubic"},
      {"--wind", "--wind=13"},
      {"--case", "--case=3"},
      {"--wind-file", "--wind-file=w.wnd"},
      {"--theta-max-deg", "--theta-max-deg=5"},
      {"--omega-max-radps", "--omega-max-radps=0.8"},
      {"--solver", "--solver=ipopt"},
      {"--nodes", "--nodes=121"},
      {"--output-constraints", "--output-constraints=twr_bs_fxt_N"},
      {"--trace", "--trace"},
      {"--plant-model", "--plant-model=grid"},
      {"--grid", "--grid=2x2"},
      {"--cs-range", "--cs-range=40,50"},
      {"--cd-range", "--cd-range=10,12"},
      {"--cost-factors", "--cost-factors=1,1"},
      {"--plot", "--plot"},
      {"--v", "--v=1"},
      {"--helpfull", "--helpfull"},
  };
  return m;
}

TEST(Cli, HelpOfEveryCommandListsExactlyItsFlags) {
  for (const auto& [command, flags] : CommandFlags()) {
    const CliRun r = Cli(command + " --help");
    EXPECT_EQ(r.code, 0) << command;
    EXPECT_EQ(r.out.rfind("fowtccd " + command, 0), 0u) << r.out;
    const size_t at = r.out.find("\nflags:\n");
    ASSERT_NE(at, std::string::npos) << r.out;
    std::istringstream lines(r.out.substr(at + 8));
    std::set<std::string> listed;
    for (std::string line; std::getline(lines, line);) {
      ASSERT_EQ(line.rfind("  --", 0), 0u) << line;
      listed.insert(line.substr(2, line.find(' ', 2) - 2));
    }
    EXPECT_EQ(listed, flags) << command;
  }
  EXPECT_EQ(Cli("help").code, 0);
  EXPECT_NE(Cli("frobnicate").code, 0);
}

// fowtccd help, --help and no arguments: one line per command, what it
// answers, in the order a new user runs them, and how to get its flags.
TEST(Cli, OverviewHasOneLinePerCommandInOrder) {
  const std::vector<std::string> order = {"trim",  "linearize", "validate-lpv",
                                          "lpv-eval", "wind", "solve",
                                          "evaluate", "sweep", "optimize"};
  for (const std::string args : {"help", "--help", ""}) {
    const CliRun r = Cli(args);
    EXPECT_EQ(r.code, args.empty() ? 2 : 0) << "'" << args << "'";
    std::istringstream lines(r.out);
    std::vector<std::string> listed;
    for (std::string line; std::getline(lines, line);) {
      const size_t at = line.find_first_not_of(' ');
      if (at == std::string::npos) continue;
      const std::string word = line.substr(at, line.find(' ', at) - at);
      if (std::find(order.begin(), order.end(), word) == order.end()) continue;
      listed.push_back(word);
      EXPECT_GT(line.size(), word.size() + at + 10) << "no answer on the line: " << line;
    }
    EXPECT_EQ(listed, order) << "'" << args << "': " << r.out;
    EXPECT_NE(r.out.find("fowtccd <command> --help"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("default study: " + DefaultConfigPath()), std::string::npos) << r.out;
  }
}

// fowtccd --version and fowtccd version: "fowtccd <git describe --always
// --dirty of the source tree>", taken when the binary was built (the build
// regenerates it: after a cmake --build they agree; an edit or a commit
// since the last build makes them differ), or the project version when the
// source is not a git checkout.
TEST(Cli, VersionIsGitDescribeOfTheSourceTreeAtBuildTime) {
  const CliRun a = Cli("--version"), b = Cli("version");
  ASSERT_EQ(a.code, 0) << a.out;
  EXPECT_EQ(a.out, b.out);
  EXPECT_EQ(a.out, "fowtccd " + testing::CliVersion() + "\n");
  const std::string src = FOWTCCD_SOURCE_DIR;
  const CliRun top = testing::RunCommand("git -C '" + src + "' rev-parse --show-toplevel");
  std::error_code ec;
  if (top.code != 0 ||
      !fs::equivalent(top.out.substr(0, top.out.find('\n')), src, ec)) {
    EXPECT_EQ(testing::CliVersion(), FOWTCCD_PROJECT_VERSION);
    GTEST_SKIP() << src << " is not a git checkout: the project version, not git describe";
  }
  const CliRun git = testing::RunCommand("git -C '" + src + "' describe --always --dirty");
  ASSERT_EQ(git.code, 0) << git.out;
  EXPECT_EQ(a.out, "fowtccd " + git.out)
      << "(a tree edited or committed since the last build differs until it is rebuilt)";
}

// Every command runs with every flag it does not take (one at a time, with
// valid values otherwise): non-zero exit, one line naming the flag, before
// any work (no output folder).
TEST(Cli, EveryCommandRejectsEveryForeignFlag) {
  const std::string base = testing::TempDir("cli") + "/foreign";
  int runs = 0;
  for (const auto& [command, flags] : CommandFlags()) {
    for (const auto& [flag, sample] : FlagSamples()) {
      if (flags.count(flag)) continue;
      const std::string dir = base + "/" + command + std::to_string(runs++);
      const CliRun r = Cli(command + " " + sample + " --out=" + dir);
      EXPECT_NE(r.code, 0) << command << " " << sample;
      EXPECT_NE(r.out.find("fowtccd " + command + ": " + flag + " is not a flag of '" +
                           command + "'"),
                std::string::npos)
          << command << " " << sample << " -> " << r.out;
      EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
      EXPECT_FALSE(fs::exists(dir)) << dir;
    }
  }
  EXPECT_GT(runs, 60);
  // Several foreign flags are named together, in command-line order.
  const CliRun r = Cli("trim --solver=ipopt --wind=13 --out=" + base + "/several");
  EXPECT_NE(r.out.find("--solver, --wind are not flags of 'trim' (it takes --config, --cs, "
                       "--cd, --out)"),
            std::string::npos)
      << r.out;
}

TEST(Cli, BenchRejectsAnUnknownSuite) {
  const fs::path bench = fs::path(FOWTCCD_CLI_PATH).parent_path() / "fowtccd_bench";
  if (!fs::exists(bench)) GTEST_SKIP() << "fowtccd_bench not built";
  const CliRun r = RunProgram(bench.string(), "--suite=nope");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("--suite: expected database, lpv, ocp, warm, probe, ss2py, plant, replay or all, got 'nope'"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
}

// fowtccd_bench --help: its own usage (every suite, its flags), not gflags'
// list of every linked flag.
TEST(Cli, BenchHelpListsItsSuitesAndFlags) {
  const fs::path bench = fs::path(FOWTCCD_CLI_PATH).parent_path() / "fowtccd_bench";
  if (!fs::exists(bench)) GTEST_SKIP() << "fowtccd_bench not built";
  const CliRun r = RunProgram(bench.string(), "--help");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.rfind("fowtccd_bench ", 0), 0u) << r.out;
  for (const char* suite : {"database", "lpv", "ocp", "warm", "probe", "ss2py", "plant", "replay",
                            "all"}) {
    EXPECT_NE(r.out.find(std::string("\n  ") + suite + " "), std::string::npos) << suite;
  }
  for (const char* flag : {"--suite", "--config", "--repeats", "--plant_threads"}) {
    EXPECT_NE(r.out.find(std::string("\n  ") + flag + " "), std::string::npos) << flag;
  }
  EXPECT_EQ(r.out.find("logtostderr"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("Flags from"), std::string::npos) << r.out;
}

// Values out of range, and flags given in a combination where they would
// be ignored: a one-line error naming the flag, no output folder.
TEST(Cli, BadFlagValuesNameTheFlag) {
  const std::string base = testing::TempDir("cli") + "/range";
  fs::create_directories(base);
  testing::WriteFile(base + "/file", "x");
  struct Case {
    std::string args, needle;
  } cases[] = {
      {"solve --case=3 --nodes=-5", "--nodes: expected 3..100000 mesh points"},
      {"solve --case=3 --nodes=0", "--nodes: expected 3..100000 mesh points"},
      {"solve --case=3 --theta-max-deg=0", "--theta-max-deg: expected a bound in (0, 45]"},
      {"solve --case=3 --theta-max-deg=90", "--theta-max-deg: expected a bound in (0, 45]"},
      {"solve --case=3 --omega-max-radps=0", "--omega-max-radps: expected a positive"},
      {"solve --case=3 --omega-max-radps=-1", "--omega-max-radps: expected a positive"},
      {"solve --case=0", "--case: expected a wind case 1..11"},
      {"solve --case=12", "--case: expected a wind case 1..11"},
      {"solve --case=3 --wind-file=w.wnd", "--case and --wind-file exclude each other"},
      {"solve --case=3 --solver=ipopt --trace", "--trace: traces the Ceres backend only"},
      {"solve --case=3 --cs=50", "--cs and --cd go together"},
      {"solve --case=3 --cs=0 --cd=10", "--cs: expected a positive"},
      {"solve --case=3 --source=mat:/x.mat --cs=50 --cd=10", "--cs/--cd: source mat:/x.mat"},
      {"solve --case=3 --plant-interp=cubic", "--plant-interp: interpolates over the plant grid"},
      {"solve --case=3 --reduction=residualize", "--reduction: applies to lin:DIR"},
      {"solve --case=3 --source=rom5", "--source: "},
      {"solve --case=3 --extrapolation=spline", "--extrapolation: "},
      {"solve --case=3 --source=mat:/x.mat --torque-feedback=open", "--torque-feedback: "},
      {"solve --case=3 --torque-feedback=keep", "--torque-feedback: applies to lin:DIR and mat"},
      {"lpv-eval --wind=5 --torque-feedback=remove", "the ROM is open loop"},
      {"validate-lpv --torque-feedback=keep", "--torque-feedback: applies to lin:DIR"},
      {"linearize --threads=-1", "--threads: expected 0"},
      {"linearize --threads=5000", "--threads: expected 0"},
      {"lpv-eval --wind=0", "--wind: expected a speed in (0, 80] m/s"},
      {"lpv-eval --wind=-3", "--wind: expected a speed in (0, 80] m/s"},
      {"lpv-eval --wind=1e308", "--wind: expected a speed in (0, 80] m/s"},
      {"evaluate --cs=70 --cd=64",
       "plant design c_s=70 m, c_d=64 m is outside the capital cost model's box [36, 78] x [6, 24] m"},
      {"lpv-eval --wind=5 --cs=50 --cd=10 --plant-interp=quadratic", "--plant-interp: "},
      {"validate-lpv --source=mat:/x.mat --reduction=truncate", "--reduction: applies to lin:DIR"},
      {"wind --case=0", "--case: expected a wind case 1..11"},
      {"wind --case=12", "--case: expected a wind case 1..11"},
      {"trim --cs=50 --cd=-1", "--cd: expected a positive"},
      {"trim --config=", "--config: expected a study YAML file"},
  };
  int i = 0;
  for (const Case& c : cases) {
    const std::string dir = base + "/o" + std::to_string(i++);
    const CliRun r = Cli(c.args + " --out=" + dir);
    EXPECT_NE(r.code, 0) << c.args;
    EXPECT_NE(r.out.find(c.needle), std::string::npos) << c.args << " -> " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_FALSE(fs::exists(dir)) << c.args;
  }
  const CliRun r = Cli("trim --out=" + base + "/file");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("--out: " + base + "/file exists and is not a folder"), std::string::npos)
      << r.out;
}

TEST(Cli, TrimWritesOperatingPointsAndSummary) {
  const std::string dir = testing::TempDir("cli") + "/trim";
  const CliRun r = Cli("trim --out=" + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string csv = testing::ReadFile(dir + "/operating_points.csv");
  EXPECT_EQ(csv.rfind("wind_mps,rotor_speed_radps,gen_torque_Nm,blade_pitch_rad,"
                      "platform_pitch_rad,tower_defl_m,thrust_N,power_W,"
                      "twr_bs_fxt_N,twr_bs_myt_Nm",
                      0),
            0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 24);  // header + 23
  const auto s = nlohmann::json::parse(testing::ReadFile(dir + "/summary.json"));
  for (const char* k : {"rated_power_W", "rated_wind_mps", "platform_pitch_period_s",
                        "tower_fa_freq_hz", "statically_stable"}) {
    EXPECT_TRUE(s.contains(k)) << k;
  }
  EXPECT_NEAR(s["rated_power_W"].get<double>(), 15e6, 0.005 * 15e6);
  EXPECT_TRUE(s["statically_stable"].get<bool>());
  EXPECT_EQ(s["fowtccd_version"], testing::CliVersion());
}

TEST(Cli, UnstableDesignReportedNotLinearized) {
  const std::string dir = testing::TempDir("cli") + "/unstable";
  const CliRun r = Cli("trim --cs=36 --cd=6 --out=" + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("statically unstable"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir + "/operating_points.csv"));
  const auto s = nlohmann::json::parse(testing::ReadFile(dir + "/summary.json"));
  EXPECT_FALSE(s["statically_stable"].get<bool>());
}

TEST(Cli, FailuresExitNonZeroWithOneLineAndNoFiles) {
  const std::string base = testing::TempDir("cli");
  const std::string bad = base + "/bad.yaml";
  testing::WriteFile(bad, "schema_version: 1\nname: x\n");
  struct Case {
    std::string args, needle;
  } cases[] = {
      {"trim --config=" + bad + " --out=" + base + "/o1", "missing key"},
      {"trim --cs=40 --out=" + base + "/o2", "--cs and --cd go together"},
      {"trim --cs=-3 --cd=10 --out=" + base + "/o3", "--cs: expected a positive"},
      {"trim", "--out=DIR is required"},
      {"trim --cs=10 --cd=12.5 --out=" + base + "/o4", "pontoon length"},
      {"linearize --config=/nonexistent.yaml --out=" + base + "/o5", "cannot open"},
      {"trim --nonsense=1 --out=" + base + "/o6", "nonsense"},
  };
  for (const Case& c : cases) {
    const CliRun r = Cli(c.args);
    EXPECT_NE(r.code, 0) << c.args;
    EXPECT_NE(r.out.find(c.needle), std::string::npos) << c.args << " -> " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  }
  for (int i = 1; i <= 6; ++i) {
    EXPECT_EQ(CountFiles(base + "/o" + std::to_string(i)), 0) << i;
  }
}

TEST(Cli, LinearizeSmallGrid) {
  const std::string base = testing::TempDir("cli");
  std::string text = testing::ReadFile(DefaultConfigPath());
  auto replace = [&](const std::string& a, const std::string& b) {
    const size_t at = text.find(a);
    ASSERT_NE(at, std::string::npos) << a;
    text.replace(at, a.size(), b);
  };
  replace("column_spacing_m: {min: 36.0, max: 78.0, count: 7}",
          "column_spacing_m: {min: 36.0, max: 78.0, count: 2}");
  replace("column_diameter_m: {min: 6.0, max: 24.0, count: 7}",
          "column_diameter_m: {min: 6.0, max: 24.0, count: 3}");
  replace("performance_table: iea15_rotor_performance.txt",
          "performance_table: " + DataDir() + "/iea15_rotor_performance.txt");
  replace("peak_shaving_table: iea15_peak_shaving.txt",
          "peak_shaving_table: " + DataDir() + "/iea15_peak_shaving.txt");
  replace("capital_table: paper_capital_cost.txt",
          "capital_table: " + DataDir() + "/paper_capital_cost.txt");
  testing::WriteFile(base + "/small.yaml", text);
  const CliRun r = Cli("linearize --config=" + base + "/small.yaml --out=" + base + "/db");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto s = nlohmann::json::parse(testing::ReadFile(base + "/db/summary.json"));
  EXPECT_EQ(s["n_unstable"].get<int>(), 1);  // (36, 6)
  // (78, 6) is stable but too soft: its trim exceeds the validity limit.
  EXPECT_EQ(s["n_trim_failed"].get<int>(), 1);
  EXPECT_EQ(s["n_models"].get<int>(), 4 * 23);
  EXPECT_EQ(s["fowtccd_version"], testing::CliVersion());
  EXPECT_DOUBLE_EQ(s["unstable_designs"][0]["column_diameter_m"].get<double>(), 6.0);
  EXPECT_TRUE(s.contains("elapsed_s"));
  EXPECT_TRUE(fs::exists(base + "/db/linear_models.json"));
  EXPECT_NE(r.out.find("unstable: c_s=36"), std::string::npos);
}

TEST(Cli, ValidateLpvRomWritesEveryFile) {
  const std::string dir = testing::TempDir("cli") + "/val";
  const CliRun r = Cli("validate-lpv --source=rom --out=" + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"hinf.csv", "transfer_functions.csv", "alternate_points.csv", "time_domain.csv",
                        "plant_hinf.csv", "summary.json"}) {
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  }
  EXPECT_EQ(testing::ReadFile(dir + "/hinf.csv").rfind(
                "wind_mps,channel,hinf_err,hinf_err_db", 0), 0u);
  const auto s = nlohmann::json::parse(testing::ReadFile(dir + "/summary.json"));
  for (const char* k : {"max_hinf_err_db", "worst_wind_mps", "n_models",
                        "sparsity_mismatch"}) {
    EXPECT_TRUE(s.contains(k)) << k;
  }
  EXPECT_EQ(s["fowtccd_version"], testing::CliVersion());
  EXPECT_LT(s["time_domain"]["platform_pitch_rms_err_rad"]["lpv"].get<double>(),
            s["time_domain"]["platform_pitch_rms_err_rad"]["lti"].get<double>());
}

TEST(Cli, LpvEvalRomAtAPlantDesign) {
  const std::string dir = testing::TempDir("cli") + "/eval";
  const CliRun r =
      Cli("lpv-eval --source=rom --wind=13.5 --cs=60 --cd=15 --out=" + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(testing::ReadFile(dir + "/lpv_model.json"));
  EXPECT_EQ(j["A"].size(), 5u);
  EXPECT_EQ(j["B"][0].size(), 3u);
  EXPECT_DOUBLE_EQ(j["uop"][0].get<double>(), 13.5);
  EXPECT_EQ(j["dxop_dw"].size(), 5u);
  EXPECT_FALSE(j["extrapolated"].get<bool>());
}

TEST(Cli, WindCaseSeries) {
  const std::string dir = testing::TempDir("cli") + "/wind";
  const CliRun r = Cli("wind --case=5 --out=" + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string csv = testing::ReadFile(dir + "/wind.csv");
  EXPECT_EQ(csv.rfind("t_s,wind_mps\n0,", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 12002);
  const auto s = nlohmann::json::parse(testing::ReadFile(dir + "/summary.json"));
  EXPECT_DOUBLE_EQ(s["mean_speed_mps"].get<double>(), 12.0);
  EXPECT_NEAR(s["series_mean_mps"].get<double>(), 12.0, 0.01);
  EXPECT_EQ(s["fowtccd_version"], testing::CliVersion());
  const CliRun bad = Cli("wind --out=" + dir + "2");
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.out.find("--case=N is required"), std::string::npos);
}

TEST(Cli, SolveFlagsTheSs2pyOptimumAboveTheCeiling) {
  // The WEIS export's linear models as shipped (--torque-feedback=keep) book
  // more power in case 3 than the rotor can give (docs/ocp.md): the optimum
  // is above the ceiling, its replay on the nominal ROM is not consistent,
  // and stderr says so in one line.
  FOWTCCD_REQUIRE_SHARED(mat, "weis-lpv/SS2py.mat");
  const std::string dir = testing::TempDir("cli") + "/ss2py";
  const CliRun r = Cli("solve --source=mat:" + mat +
                       " --case=3 --theta-max-deg=6 --output-constraints= "
                       "--torque-feedback=keep --out=" + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto s = nlohmann::json::parse(testing::ReadFile(dir + "/summary.json"));
  ASSERT_EQ(s["status"].get<std::string>(), "optimal");
  EXPECT_TRUE(s["above_ceiling"].get<bool>());
  EXPECT_GT(s["avg_power_W"].get<double>(), s["power_ceiling_W"].get<double>());
  EXPECT_NE(s["replay"]["verdict"].get<std::string>(), "consistent");
  EXPECT_EQ(s["replay"]["model"].get<std::string>(), "the nominal plant's ROM");
  EXPECT_NE(r.out.find("warning: the optimum's mean power"), std::string::npos) << r.out;
}

// The paper-pipeline variant (a base: chain from another folder, here on a
// 60 s horizon): its solve has the authors' speed bound and no output
// bound; --output-constraints picks Table 1 bounds back when given.
TEST(Cli, SolveWithThePaperPipelineHasNoOutputBounds) {
  const std::string base = testing::TempDir("cli");
  const std::string config = base + "/short-paper.yaml";
  testing::WriteFile(config, "schema_version: 1\nbase: " + DataDir() +
                                 "/paper-pipeline.yaml\nwind_cases:\n  horizon_s: 60.0\n");
  const CliRun r = Cli("solve --config=" + config + " --case=3 --nodes=121 --out=" + base + "/o");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto s = nlohmann::json::parse(testing::ReadFile(base + "/o/summary.json"));
  EXPECT_EQ(s["disabled_constraints"],
            nlohmann::json::parse(R"(["twr_bs_fxt_N", "twr_bs_mxt_Nm"])"));
  EXPECT_DOUBLE_EQ(s["omega_max_radps"].get<double>(), 0.9424);
  const CliRun one = Cli("solve --config=" + config +
                         " --case=3 --nodes=121 --output-constraints=twr_bs_fxt_N --out=" + base +
                         "/one");
  ASSERT_EQ(one.code, 0) << one.out;
  const auto s1 = nlohmann::json::parse(testing::ReadFile(base + "/one/summary.json"));
  EXPECT_EQ(s1["disabled_constraints"], nlohmann::json::parse(R"(["twr_bs_mxt_Nm"])"));
}

TEST(Cli, SolveBelowTheRomsTrimIsNotReplayedButSaysWhy) {
  // A steady 1 m/s: the LPV model (extrapolated) has an optimum, the ROM no
  // power-producing trim to start a replay from. The solve is a result all
  // the same; the summary says why there is no replay and keeps the ceiling.
  const std::string base = testing::TempDir("cli");
  testing::WriteFile(base + "/calm.wnd", "! 1 m/s\n0 1\n60 1\n");
  const CliRun r = Cli("solve --wind-file=" + base + "/calm.wnd --nodes=121 --out=" + base + "/o");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto s = nlohmann::json::parse(testing::ReadFile(base + "/o/summary.json"));
  EXPECT_TRUE(s["replay"]["verdict"].is_null());
  EXPECT_EQ(s["replay"]["reason"].get<std::string>().rfind("not replayed: trim at 1 m/s", 0), 0u)
      << s["replay"].dump();
  EXPECT_TRUE(s["power_ceiling_W"].is_number());
  EXPECT_FALSE(fs::exists(base + "/o/replay.csv"));
  EXPECT_NE(r.out.find("fowtccd solve: not replayed: "), std::string::npos) << r.out;
}

TEST(Cli, SolveWritesTrajectoryAndSummary) {
  const std::string base = testing::TempDir("cli");
  std::string wnd = "! 60 s of 14 m/s with a ramp\n";
  for (int k = 0; k <= 60; ++k) {
    wnd += std::to_string(k) + " " + std::to_string(13.0 + 2.0 * k / 60) + "\n";
  }
  testing::WriteFile(base + "/w.wnd", wnd);
  // The bound flags are used when given; the config's bounds otherwise.
  for (const char* solver : {"ceres", "ipopt"}) {
    const bool ceres = std::string(solver) == "ceres";
    const std::string dir = base + "/" + solver;
    const CliRun r = Cli(std::string("solve --wind-file=") + base + "/w.wnd --nodes=121 " +
                         (ceres ? "" : "--theta-max-deg=7 --omega-max-radps=0.79 ") +
                         "--solver=" + solver + " --out=" + dir);
    ASSERT_EQ(r.code, 0) << r.out;
    const std::string csv = testing::ReadFile(dir + "/trajectory.csv");
    EXPECT_EQ(csv.rfind("t_s,wind_mps,platform_pitch_rate_radps,platform_pitch_rad,"
                        "tower_vel_mps,tower_defl_m,gen_speed_radps,gen_torque_Nm,"
                        "blade_pitch_rad,power_W,twr_bs_fxt_N,twr_bs_mxt_Nm\n", 0),
              0u);
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 122);
    const auto s = nlohmann::json::parse(testing::ReadFile(dir + "/summary.json"));
    EXPECT_EQ(s["status"].get<std::string>(), "optimal") << solver;
    EXPECT_EQ(s["backend"].get<std::string>(), solver);
    EXPECT_EQ(s["nodes"].get<int>(), 121);
    EXPECT_EQ(s["fowtccd_version"], testing::CliVersion());
    const StudyConfig& config = testing::DefaultConfig();
    EXPECT_DOUBLE_EQ(s["theta_max_deg"].get<double>(),
                     ceres ? config.constraints.platform_pitch_max_deg : 7.0);
    EXPECT_DOUBLE_EQ(s["omega_max_radps"].get<double>(),
                     ceres ? config.constraints.gen_speed_max_radps : 0.79);
    for (const char* k : {"avg_power_W", "objective", "max_defect", "max_violation",
                          "iterations", "solve_time_s", "active_constraints"}) {
      EXPECT_TRUE(s.contains(k)) << k;
    }
    // The nonlinear replay of the ROM's own optimum agrees with it, below the
    // rotor's power ceiling.
    const auto& rp = s["replay"];
    EXPECT_EQ(rp["verdict"].get<std::string>(), "consistent") << rp.dump();
    EXPECT_NEAR(rp["avg_power_W"].get<double>(), s["avg_power_W"].get<double>(),
                0.02 * s["avg_power_W"].get<double>());
    for (const char* k : {"max_platform_pitch_deg", "max_gen_speed_radps", "time_above_speed_s",
                          "time_above_pitch_s", "max_twr_bs_fxt_N", "max_twr_bs_myt_Nm"}) {
      EXPECT_TRUE(rp[k].is_number()) << k;
    }
    EXPECT_FALSE(s["above_ceiling"].get<bool>());
    EXPECT_GT(s["power_ceiling_W"].get<double>(), s["avg_power_W"].get<double>());
    const std::string replay = testing::ReadFile(dir + "/replay.csv");
    EXPECT_EQ(replay.rfind("t_s,wind_mps,optimum_gen_speed_radps,", 0), 0u);
    EXPECT_EQ(std::count(replay.begin(), replay.end(), '\n'), 122);
  }
  struct Case {
    std::string args, needle;
  } bad[] = {
      {"solve --theta-max-deg=6 --out=" + base + "/x1", "--case=N (1..11) or --wind-file=F"},
      {"solve --case=3 --solver=osqp --out=" + base + "/x2", "--solver: expected ceres or ipopt"},
      {"solve --case=3 --output-constraints=twr_bs_myt_Nm --out=" + base + "/x3",
       "unknown constraint 'twr_bs_myt_Nm'"},
      {"solve --wind-file=/nonexistent.wnd --out=" + base + "/x4", "cannot open"},
  };
  for (const Case& c : bad) {
    const CliRun r = Cli(c.args);
    EXPECT_NE(r.code, 0) << c.args;
    EXPECT_NE(r.out.find(c.needle), std::string::npos) << c.args << " -> " << r.out;
  }
}

// A plant evaluation on 60 s of each case (241 nodes): the files, their
// columns and the economics; an unstable design as a result; the flags'
// errors before any work.
TEST(Cli, EvaluateWritesCasesAndSummary) {
  const std::string base = testing::TempDir("cli");
  std::string text = testing::ReadFile(DefaultConfigPath());
  for (auto [a, b] : {std::pair<std::string, std::string>{"horizon_s: 600.0", "horizon_s: 60.0"},
                      {"nodes: 2500", "nodes: 241"},
                      {"performance_table: iea15_rotor_performance.txt",
                       "performance_table: " + DataDir() + "/iea15_rotor_performance.txt"},
                      {"peak_shaving_table: iea15_peak_shaving.txt",
                       "peak_shaving_table: " + DataDir() + "/iea15_peak_shaving.txt"},
                      {"capital_table: paper_capital_cost.txt",
                       "capital_table: " + DataDir() + "/paper_capital_cost.txt"}}) {
    const size_t at = text.find(a);
    ASSERT_NE(at, std::string::npos) << a;
    text.replace(at, a.size(), b);
  }
  const std::string config = base + "/short.yaml";
  testing::WriteFile(config, text);
  const std::string dir = base + "/evaluate";
  const CliRun r = Cli("evaluate --config=" + config + " --cs=51.75 --cd=12.5 --threads=2 --out=" +
                       dir);
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string csv = testing::ReadFile(dir + "/cases.csv");
  EXPECT_EQ(csv.rfind("case,wind_mean_mps,weibull_weight,status,avg_power_W,iterations,"
                      "solve_time_s,replay_verdict,replay_avg_power_W,power_ceiling_W,"
                      "above_ceiling\n1,4,",
                      0),
            0u)
      << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 12);
  // Each optimal case carries its replay's verdict and is below its ceiling;
  // the others are not replayed.
  std::istringstream rows(csv);
  std::string row;
  std::getline(rows, row);
  while (std::getline(rows, row)) {
    std::vector<std::string> f;
    std::stringstream fields(row);
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    if (row.back() == ',') f.push_back("");
    ASSERT_EQ(f.size(), 11u) << row;
    if (f[3] == "optimal") {
      EXPECT_TRUE(f[7] == "consistent" || f[7] == "drifted" || f[7] == "stalled" ||
                  f[7] == "diverged")
          << row;
      EXPECT_FALSE(f[8].empty()) << row;
      EXPECT_EQ(f[10], "false") << row;
    } else {
      EXPECT_EQ(f[7], "none") << row;
      EXPECT_TRUE(f[8].empty() && f[10].empty()) << row;
    }
    EXPECT_GT(std::stod(f[9]), 0.0) << row;
  }
  const auto s = nlohmann::json::parse(testing::ReadFile(dir + "/summary.json"));
  std::set<std::string> keys;
  for (auto it = s.begin(); it != s.end(); ++it) keys.insert(it.key());
  EXPECT_EQ(s["fowtccd_version"], testing::CliVersion());
  EXPECT_EQ(keys, (std::set<std::string>{"cs_m", "cd_m", "feasible", "reason", "aep_MWh",
                                         "capex_per_kW", "opex_per_kW_yr", "lcoe_per_MWh",
                                         "n_infeasible_cases", "n_replays_not_consistent",
                                         "n_cases_above_ceiling", "elapsed_s",
                                         "fowtccd_version"}));
  EXPECT_EQ(s["n_cases_above_ceiling"].get<int>(), 0);
  EXPECT_TRUE(s["feasible"].get<bool>());
  // LCOE = (fcr capex + opex) P_rated / AEP, P_rated in kW.
  const StudyConfig& c = testing::DefaultConfig();
  const double lcoe = (c.cost.fixed_charge_rate * s["capex_per_kW"].get<double>() +
                       s["opex_per_kW_yr"].get<double>()) *
                      c.schedule.rated_power_W / 1e3 / s["aep_MWh"].get<double>();
  EXPECT_NEAR(s["lcoe_per_MWh"].get<double>() / lcoe, 1, 1e-12);
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 12) << r.out;  // 11 cases + LCOE
  EXPECT_NE(r.out.find("LCOE "), std::string::npos) << r.out;

  const CliRun u =
      Cli("evaluate --config=" + config + " --cs=36 --cd=6 --out=" + base + "/unstable");
  ASSERT_EQ(u.code, 0) << u.out;
  const auto us = nlohmann::json::parse(testing::ReadFile(base + "/unstable/summary.json"));
  EXPECT_FALSE(us["feasible"].get<bool>());
  EXPECT_NE(us["reason"].get<std::string>().find("statically_unstable"), std::string::npos);
  EXPECT_TRUE(us["lcoe_per_MWh"].is_null());
  EXPECT_EQ(testing::ReadFile(base + "/unstable/cases.csv"),
            "case,wind_mean_mps,weibull_weight,status,avg_power_W,iterations,solve_time_s,"
            "replay_verdict,replay_avg_power_W,power_ceiling_W,above_ceiling\n");

  struct Case {
    std::string args, needle;
  } bad[] = {
      {"evaluate", "--cs=M --cd=M are required"},
      {"evaluate --cs=80 --cd=15 --plant-model=grid",
       "c_s=80 m, c_d=15 m is outside the plant grid [36, 78] x [6, 24] m"},
      {"evaluate --cs=50 --cd=15 --plant-model=spline", "--plant-model: plant model: expected direct or grid, got 'spline'"},
      {"evaluate --cs=50 --cd=15 --threads=-1", "--threads: expected 0"},
      {"evaluate --cs=50 --cd=15 --theta-max-deg=0", "--theta-max-deg: expected a bound"},
      {"evaluate --cs=50 --cd=15 --omega-max-radps=-1", "--omega-max-radps: expected a positive"},
      {"evaluate --cs=50 --cd=15 --source=mat:/x.mat", "--source is not a flag of 'evaluate'"},
  };
  int i = 0;
  for (const Case& b : bad) {
    const std::string out = base + "/bad" + std::to_string(i++);
    const CliRun e = Cli(b.args + " --out=" + out);
    EXPECT_NE(e.code, 0) << b.args;
    EXPECT_NE(e.out.find(b.needle), std::string::npos) << b.args << " -> " << e.out;
    EXPECT_EQ(std::count(e.out.begin(), e.out.end(), '\n'), 1) << e.out;
    EXPECT_FALSE(fs::exists(out)) << b.args;
  }
}

TEST(Cli, LpvCommandErrors) {
  const std::string base = testing::TempDir("cli");
  struct Case {
    std::string args, needle;
  } cases[] = {
      {"lpv-eval --source=rom --out=" + base + "/a", "--wind=W (m/s) is required"},
      {"lpv-eval --source=hdf5:x --wind=5 --out=" + base + "/b",
       "expected rom, lin:DIR or mat:FILE"},
      {"lpv-eval --source=mat:/nonexistent.mat --wind=5 --out=" + base + "/c",
       "cannot open"},
      {"lpv-eval --source=mat:/x.mat --wind=5 --cs=50 --cd=10 --out=" + base + "/d",
       "holds one design"},
      {"lpv-eval --source=rom --wind=30 --extrapolation=error --out=" + base + "/e",
       "outside the LPV model's range"},
      {"validate-lpv --source=lin:/nonexistent --out=" + base + "/f", "/nonexistent"},
  };
  for (const Case& c : cases) {
    const CliRun r = Cli(c.args);
    EXPECT_NE(r.code, 0) << c.args;
    EXPECT_NE(r.out.find(c.needle), std::string::npos) << c.args << " -> " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  }
  for (const char* d : {"a", "b", "c", "d", "e", "f"}) {
    EXPECT_EQ(CountFiles(base + "/" + d), 0) << d;
  }
}

// lin/mat models are opened (the generator-torque feedback ServoDyn's law
// left in A removed) by default and reported per wind; --torque-feedback=keep
// reads them as they are; a model without the aerodynamic torque is refused
// in one line naming the channel and the flag.
TEST(Cli, TorqueFeedbackOfOpenFastModels) {
  FOWTCCD_REQUIRE_SHARED(lin, "openfast-lin/iea15-umainesemi");
  const std::string base = testing::TempDir("cli-torque");
  auto eval = [&](const std::string& args, const std::string& dir) {
    const CliRun r = Cli("lpv-eval " + args + " --out=" + base + "/" + dir);
    EXPECT_EQ(r.code, 0) << args << " -> " << r.out;
    return nlohmann::json::parse(testing::ReadFile(base + "/" + dir + "/lpv_model.json"));
  };
  // At a training wind (5 m/s) the opened speed row is the drivetrain's
  // open loop: A[s, s] = c C_Q[s] with c = -B[s, tau] (direct drive).
  const auto open = eval("--source=lin:" + lin + " --wind=5", "open");
  const auto outputs = open["outputs"].get<std::vector<std::string>>();
  const int iq = static_cast<int>(std::find(outputs.begin(), outputs.end(), "rotor_torque_Nm") -
                                  outputs.begin());
  ASSERT_LT(iq, static_cast<int>(outputs.size()));
  const double a_ss = open["A"][4][4], b_s = open["B"][4][1], cq_s = open["C"][iq][4];
  EXPECT_NEAR(a_ss, -b_s * cq_s, 1e-3 * std::abs(a_ss));
  EXPECT_EQ(open["torque_feedback"]["mode"], "remove");
  ASSERT_EQ(open["torque_feedback"]["removed"].size(), 20u);
  EXPECT_EQ(open["torque_feedback"]["removed"][0]["wind_mps"], 5.0);
  const double k5 = open["torque_feedback"]["removed"][0]["gain_Nm_s_per_rad"];
  EXPECT_NEAR(a_ss + b_s * k5, eval("--source=lin:" + lin + " --wind=5 --torque-feedback=keep",
                                    "keep")["A"][4][4].get<double>(),
              1e-9 * std::abs(b_s * k5));
  const auto kept = nlohmann::json::parse(testing::ReadFile(base + "/keep/lpv_model.json"));
  EXPECT_EQ(kept["torque_feedback"], nlohmann::json({{"mode", "keep"}}));

  const CliRun v = Cli("validate-lpv --source=lin:" + lin + " --out=" + base + "/v");
  ASSERT_EQ(v.code, 0) << v.out;
  EXPECT_NE(v.out.find("torque feedback removed at 20 winds"), std::string::npos) << v.out;
  const std::string csv = testing::ReadFile(base + "/v/torque_feedback.csv");
  EXPECT_EQ(csv.rfind("wind_mps,gain_Nm_s_per_rad,drivetrain_mismatch\n5,", 0), 0u) << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 21);
  const CliRun vk = Cli("validate-lpv --torque-feedback=keep --source=lin:" + lin + " --out=" +
                        base + "/vk");
  ASSERT_EQ(vk.code, 0) << vk.out;
  EXPECT_FALSE(fs::exists(base + "/vk/torque_feedback.csv"));

  // Two files whose aerodynamic torque channel is renamed away.
  const std::string bare = base + "/bare";
  fs::create_directories(bare);
  for (const char* f : {"lin_00.1.lin", "lin_01.1.lin"}) {
    testing::WriteFile(bare + "/" + f,
                       testing::Edited(testing::ReadFile(lin + "/" + f),
                                       {{"AD RtAeroMxh, (N-m)", "AD RtAeroMxX, (N-m)"}}));
  }
  const CliRun missing =
      Cli("lpv-eval --source=lin:" + bare + " --wind=5.5 --out=" + base + "/m");
  EXPECT_EQ(missing.code, 1) << missing.out;  // InputError (usage errors exit 2)
  EXPECT_EQ(std::count(missing.out.begin(), missing.out.end(), '\n'), 1) << missing.out;
  EXPECT_NE(missing.out.find(bare + ": no aerodynamic rotor torque output 'AD RtAeroMxh'"),
            std::string::npos)
      << missing.out;
  EXPECT_NE(missing.out.find("--torque-feedback=keep"), std::string::npos) << missing.out;
  EXPECT_FALSE(fs::exists(base + "/m"));
  const auto as_is = eval("--source=lin:" + bare + " --wind=5.5 --torque-feedback=keep", "k");
  const auto as_is_outputs = as_is["outputs"].get<std::vector<std::string>>();
  EXPECT_EQ(std::count(as_is_outputs.begin(), as_is_outputs.end(), "rotor_torque_Nm"), 0);

  // The ROM is open loop: the report says so, and the flag, which would
  // have no effect, is refused (BadFlagValuesNameTheFlag).
  EXPECT_EQ(eval("--source=rom --wind=8", "rom")["torque_feedback"]["mode"],
            "not applicable (the ROM is open loop)");
}

}  // namespace
}  // namespace fowtccd
