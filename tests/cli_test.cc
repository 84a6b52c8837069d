// The fowtccd commands as a user runs them: exit codes, files, messages.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/util/paths.h"
#include "tests/test_util.h"

namespace fowtccd {
namespace {
namespace fs = std::filesystem;

struct CliRun {
  int code;
  std::string out;  // stdout and stderr together
};

CliRun Cli(const std::string& args) {
  const std::string cmd = std::string(FOWTCCD_CLI_PATH) + " " + args + " 2>&1";
  CliRun r{0, ""};
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

int CountFiles(const std::string& dir) {
  if (!fs::exists(dir)) return 0;
  int n = 0;
  for (auto& e : fs::directory_iterator(dir)) (void)e, ++n;
  return n;
}

TEST(Cli, HelpForEveryCommandExitsZero) {
  for (const char* c : {"trim", "linearize", "validate-lpv", "lpv-eval", "wind", "solve"}) {
    const CliRun r = Cli(std::string(c) + " --help");
    EXPECT_EQ(r.code, 0) << c;
    EXPECT_NE(r.out.find(std::string("fowtccd ") + c), std::string::npos) << r.out;
  }
  EXPECT_EQ(Cli("help").code, 0);
  EXPECT_NE(Cli("frobnicate").code, 0);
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
  testing::WriteFile(base + "/small.yaml", text);
  const CliRun r = Cli("linearize --config=" + base + "/small.yaml --out=" + base + "/db");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto s = nlohmann::json::parse(testing::ReadFile(base + "/db/summary.json"));
  EXPECT_EQ(s["n_unstable"].get<int>(), 1);  // (36, 6)
  // (78, 6) is stable but too soft: its trim exceeds the validity limit.
  EXPECT_EQ(s["n_trim_failed"].get<int>(), 1);
  EXPECT_EQ(s["n_models"].get<int>(), 4 * 23);
  EXPECT_DOUBLE_EQ(s["unstable_designs"][0]["column_diameter_m"].get<double>(), 6.0);
  EXPECT_TRUE(s.contains("elapsed_s"));
  EXPECT_TRUE(fs::exists(base + "/db/linear_models.json"));
  EXPECT_NE(r.out.find("unstable: c_s=36"), std::string::npos);
}

TEST(Cli, ValidateLpvRomWritesEveryFile) {
  const std::string dir = testing::TempDir("cli") + "/val";
  const CliRun r = Cli("validate-lpv --source=rom --out=" + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"hinf.csv", "alternate_points.csv", "time_domain.csv",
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
  const CliRun bad = Cli("wind --case=0 --out=" + dir + "2");
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.out.find("--case=N is required"), std::string::npos);
}

TEST(Cli, SolveWritesTrajectoryAndSummary) {
  const std::string base = testing::TempDir("cli");
  std::string wnd = "! 60 s of 14 m/s with a ramp\n";
  for (int k = 0; k <= 60; ++k) {
    wnd += std::to_string(k) + " " + std::to_string(13.0 + 2.0 * k / 60) + "\n";
  }
  testing::WriteFile(base + "/w.wnd", wnd);
  for (const char* solver : {"ceres", "ipopt"}) {
    const std::string dir = base + "/" + solver;
    const CliRun r = Cli(std::string("solve --wind-file=") + base + "/w.wnd --nodes=121 "
                         "--theta-max-deg=6 --solver=" + solver + " --out=" + dir);
    ASSERT_EQ(r.code, 0) << r.out;
    const std::string csv = testing::ReadFile(dir + "/trajectory.csv");
    EXPECT_EQ(csv.rfind("t_s,wind_mps,platform_pitch_rate_radps,platform_pitch_rad,"
                        "tower_vel_mps,tower_defl_m,gen_speed_radps,gen_torque_Nm,"
                        "blade_pitch_rad,power_W,twr_bs_fxt_N,twr_bs_mxt_Nm\n", 0),
              0u);
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 122);
    const auto s = nlohmann::json::parse(testing::ReadFile(dir + "/summary.json"));
    EXPECT_EQ(s["status"].get<std::string>(), "optimal") << solver;
    for (const char* k : {"avg_power_W", "objective", "max_defect", "max_violation",
                          "iterations", "solve_time_s", "active_constraints"}) {
      EXPECT_TRUE(s.contains(k)) << k;
    }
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

}  // namespace
}  // namespace fowtccd
