// fowtccd optimize as a user runs it (on 60 s of each wind case, 241
// nodes): against a 12 x 12 sweep in the same folder (its store reused, its
// grid minimum matched within 0.1 % in <= 40 plant evaluations), a rerun
// that solves nothing, several pitch limits in one run (each as its own
// single-limit run), and bad input refused with one line naming the flag
// and nothing written.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <nlohmann/json.hpp>

#include "tests/store_count.h"
#include "tests/test_util.h"

namespace fowtccd {
namespace {
namespace fs = std::filesystem;

using testing::StoreCount;

testing::CommandRun Cli(const std::string& args) {
  return testing::RunCommand("nice -n 19 " + std::string(FOWTCCD_CLI_PATH) + " " + args);
}

std::vector<std::vector<std::string>> ReadCsv(const std::string& path, std::string* header) {
  std::istringstream in(testing::ReadFile(path));
  std::string line;
  std::getline(in, *header);
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string item; std::getline(ss, item, ',');) f.push_back(item);
    if (!line.empty() && line.back() == ',') f.push_back("");
    rows.push_back(f);
  }
  return rows;
}

nlohmann::json Summary(const std::string& dir) {
  return nlohmann::json::parse(testing::ReadFile(dir + "/summary.json"));
}

TEST(OptimizeCli, MatchesTheSweepMinimumReusesItsStoreAndRerunsWithoutSolving) {
  const std::string dir = testing::TempDir("optimize_cli") + "/run";
  const std::string config = testing::ShortSweepConfig(testing::TempDir("optimize_cli_cfg"));
  const std::string common = "--config=" + config + " --threads=2 --out=" + dir;
  const testing::CommandRun sweep = Cli("sweep --grid=12x12 " + common);
  ASSERT_EQ(sweep.code, 0) << sweep.out;
  std::string header;
  const auto grid = ReadCsv(dir + "/lcoe.csv", &header);
  double grid_min = std::numeric_limits<double>::infinity();
  std::set<std::pair<double, double>> swept;
  for (const auto& r : grid) {
    swept.insert({std::stod(r[0]), std::stod(r[1])});
    if (r[3] == "1" && !r[6].empty() && r[6] != "inf") grid_min = std::min(grid_min, std::stod(r[6]));
  }
  ASSERT_TRUE(std::isfinite(grid_min));

  const testing::CommandRun run = Cli("optimize " + common);
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_NE(run.out.find("fowtccd optimize: iteration 1,"), std::string::npos) << run.out;
  const nlohmann::json s = Summary(dir);
  const double lcoe = s["lcoe_per_MWh"].get<double>();
  RecordProperty("optimize_lcoe", std::to_string(lcoe));
  RecordProperty("grid_min_lcoe", std::to_string(grid_min));
  EXPECT_LE(lcoe, grid_min * (1 + 1e-3)) << run.out;
  EXPECT_LE(s["plant_evaluations"].get<int>(), 40);
  EXPECT_EQ(s["fowtccd_version"], testing::CliVersion());
  for (const char* key : {"cs_m", "cd_m", "aep_MWh", "capex_per_kW", "inner_solves", "reused",
                          "elapsed_s", "loo_rmse_per_MWh", "stop_reason"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  // The final model's fits: at least the case powers, each factorized with
  // a positive condition estimate, nugget raised at no more of them.
  const nlohmann::json& fits = s["final_fits"];
  EXPECT_GE(fits["surrogates"].get<int>(), 1);
  EXPECT_LE(fits["nugget_raised"].get<int>(), fits["surrogates"].get<int>());
  EXPECT_GT(fits["min_rcond"].get<double>(), 0);
  EXPECT_GE(fits["max_nugget"].get<double>(), 0);
  // history.csv: one row per plant evaluation; the optimum is its least
  // LCOE; plants the sweep stored are exactly the ones counted as reused.
  const auto hist = ReadCsv(dir + "/history.csv", &header);
  EXPECT_EQ(header,
            "iteration,cs_m,cd_m,lcoe_per_MWh,feasible,predicted_lcoe,predicted_sd,"
            "expected_improvement,n_infeasible_cases");
  ASSERT_EQ(int(hist.size()), s["plant_evaluations"].get<int>());
  double hist_min = std::numeric_limits<double>::infinity();
  int on_grid = 0;
  for (const auto& r : hist) {
    ASSERT_EQ(r.size(), 9u);
    if (r[4] == "1") hist_min = std::min(hist_min, std::stod(r[3]));
    // No energy (feasible 0) exactly when all 11 cases are infeasible.
    EXPECT_EQ(r[4] == "0", r[8] == "11") << r[1] << "," << r[2];
    on_grid += swept.count({std::stod(r[1]), std::stod(r[2])});
  }
  EXPECT_EQ(hist_min, lcoe);
  EXPECT_EQ(s["reused"].get<int>(), on_grid);
  EXPECT_GT(s["inner_solves"].get<int>(), 0);

  // A rerun asks for the same plants and finds every one stored.
  const std::string first_history = testing::ReadFile(dir + "/history.csv");
  const testing::CommandRun again = Cli("optimize " + common);
  ASSERT_EQ(again.code, 0) << again.out;
  const nlohmann::json s2 = Summary(dir);
  EXPECT_EQ(s2["reused"], s["plant_evaluations"]);
  EXPECT_EQ(s2["inner_solves"].get<int>(), 0);
  EXPECT_EQ(s2["lcoe_per_MWh"].get<double>(), lcoe);
  EXPECT_EQ(testing::ReadFile(dir + "/history.csv"), first_history);

  // --initial=store: every stable plant stored so far (the sweep's and the
  // runs') is the initial design, reused without a solve; up to three infill
  // plants follow (fewer only when the search stops on its tolerance or
  // finds no candidate, not on the budget), and the optimum cannot be worse
  // than the best stored.
  const std::string store = dir + "/results.sqlite";
  const long long stable =
      StoreCount(store, "SELECT count(*) FROM plants WHERE design_feasible = 1");
  const testing::CommandRun seeded = Cli("optimize --initial=store --budget=" +
                                         std::to_string(stable + 3) + " " + common);
  ASSERT_EQ(seeded.code, 0) << seeded.out;
  const nlohmann::json s3 = Summary(dir);
  const auto hist3 = ReadCsv(dir + "/history.csv", &header);
  EXPECT_EQ(std::count_if(hist3.begin(), hist3.end(),
                          [](const std::vector<std::string>& r) { return r[0] == "0"; }),
            stable);
  const long long infill = s3["plant_evaluations"].get<long long>() - stable;
  RecordProperty("seeded_infill", std::to_string(infill));
  RecordProperty("seeded_stop_reason", s3["stop_reason"].get<std::string>());
  EXPECT_GE(infill, 1) << seeded.out;
  EXPECT_LE(infill, 3) << seeded.out;
  if (infill < 3) {
    EXPECT_NE(s3["stop_reason"].get<std::string>(), "budget") << seeded.out;
  }
  EXPECT_GE(s3["reused"].get<long long>(), stable);
  EXPECT_EQ(s3["inner_solves"].get<long long>(),
            11 * (stable + infill - s3["reused"].get<long long>()));
  EXPECT_LE(s3["lcoe_per_MWh"].get<double>(), lcoe);
}

// history.csv's header of a single-limit run.
constexpr const char* kHistoryHeader =
    "iteration,cs_m,cd_m,lcoe_per_MWh,feasible,predicted_lcoe,predicted_sd,"
    "expected_improvement,n_infeasible_cases";

// A run's history.csv rows per pitch limit (its last field, dropped), in
// file order, each row joined back into its line.
std::map<double, std::vector<std::string>> RowsByLimit(const std::string& path) {
  std::string header;
  std::map<double, std::vector<std::string>> out;
  for (std::vector<std::string> r : ReadCsv(path, &header)) {
    const double theta = std::stod(r.back());
    r.pop_back();
    std::string line;
    for (std::size_t i = 0; i < r.size(); ++i) line += (i ? "," : "") + r[i];
    out[theta].push_back(line);
  }
  return out;
}

// --theta-max-deg=7,5 (a short budget, the default 4 x 4 initial design):
// one optimization per pitch limit over one store, reported in the order
// given; the single-limit runs at 7 and then 5 into the same folder
// afterwards reuse every plant and report the same optimum and history.
// Then --initial=store takes, per limit, the plants stored at that limit,
// and a limit without any, or a repeated limit, is refused before any work.
TEST(OptimizeCli, SeveralPitchLimitsEachAsItsOwnRun) {
  const std::string dir = testing::TempDir("optimize_cli") + "/limits";
  const std::string config = testing::ShortSweepConfig(testing::TempDir("optimize_cli_cfg4"));
  const std::string common = "--config=" + config + " --threads=2 --out=" + dir;
  const testing::CommandRun run = Cli("optimize --theta-max-deg=7,5 --budget=12 --plot " + common);
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_NE(run.out.find("fowtccd optimize: theta 7 deg (1/2): iteration 0,"), std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("fowtccd optimize: theta 5 deg (2/2): iteration 0,"), std::string::npos)
      << run.out;
  const nlohmann::json s = Summary(dir);
  ASSERT_EQ(s["optimum"].size(), 2u) << s.dump(2);
  // The top level: the run's totals, no one limit's optimum.
  EXPECT_FALSE(s.contains("theta_max_deg"));
  EXPECT_FALSE(s.contains("lcoe_per_MWh"));
  std::string header;
  ReadCsv(dir + "/history.csv", &header);
  EXPECT_EQ(header, std::string(kHistoryHeader) + ",theta_max_deg");
  const auto rows = RowsByLimit(dir + "/history.csv");
  ASSERT_EQ(rows.size(), 2u);
  const std::string store = dir + "/results.sqlite";
  const double thetas[] = {7, 5};
  const std::string names[] = {"7", "5"};
  long long evaluations = 0, solves = 0;
  for (int k = 0; k < 2; ++k) {
    const nlohmann::json& o = s["optimum"][k];
    const std::string& t = names[k];
    EXPECT_EQ(o["theta_max_deg"].get<double>(), thetas[k]);
    ASSERT_TRUE(o["lcoe_per_MWh"].is_number()) << o.dump(2);
    const std::vector<std::string>& hist = rows.at(thetas[k]);
    ASSERT_EQ(hist.size(), o["plant_evaluations"].get<std::size_t>()) << t;
    // Its plants: the distinct designs of its rows, stored at this limit.
    std::set<std::pair<std::string, std::string>> designs;
    double best = std::numeric_limits<double>::infinity();
    for (const std::string& line : hist) {
      std::vector<std::string> f;
      std::stringstream ss(line);
      for (std::string item; std::getline(ss, item, ',');) f.push_back(item);
      designs.insert({f[1], f[2]});
      if (f[4] == "1") best = std::min(best, std::stod(f[3]));
    }
    EXPECT_EQ(best, o["lcoe_per_MWh"].get<double>()) << t;
    const std::string at = "SELECT count(*) FROM plants WHERE theta_max_deg = " + t;
    EXPECT_EQ(StoreCount(store, at.c_str()), static_cast<long long>(designs.size())) << t;
    evaluations += o["plant_evaluations"].get<long long>();
    solves += o["inner_solves"].get<long long>();
    // --plot: one map per limit.
    const std::string png = testing::ReadFile(dir + "/optimize_map_theta" + t + ".png");
    ASSERT_GT(png.size(), 8u) << t;
    EXPECT_EQ(png.substr(1, 3), "PNG") << t;
  }
  EXPECT_EQ(s["plant_evaluations"].get<long long>(), evaluations);
  EXPECT_EQ(s["inner_solves"].get<long long>(), solves);
  EXPECT_EQ(StoreCount(store, "SELECT count(*) FROM solves"), solves);

  // One limit at a time: every plant is the run's, the optimum and the
  // history (without the limit column) the same.
  for (int k = 0; k < 2; ++k) {
    const std::string& t = names[k];
    const testing::CommandRun one = Cli("optimize --theta-max-deg=" + t + " --budget=12 " + common);
    ASSERT_EQ(one.code, 0) << one.out;
    const nlohmann::json s1 = Summary(dir);
    const nlohmann::json& o = s["optimum"][k];
    EXPECT_EQ(s1["inner_solves"].get<long long>(), 0) << t;
    EXPECT_EQ(s1["reused"], s1["plant_evaluations"]) << t;
    for (const char* key : {"theta_max_deg", "cs_m", "cd_m", "lcoe_per_MWh", "aep_MWh",
                            "capex_per_kW", "plant_evaluations", "stop_reason"}) {
      EXPECT_EQ(s1[key], o[key]) << t << " " << key;
    }
    ASSERT_EQ(s1["optimum"].size(), 1u);
    EXPECT_EQ(s1["optimum"][0]["lcoe_per_MWh"], o["lcoe_per_MWh"]) << t;
    std::string expected = std::string(kHistoryHeader) + "\n";
    for (const std::string& line : rows.at(thetas[k])) expected += line + "\n";
    EXPECT_EQ(testing::ReadFile(dir + "/history.csv"), expected) << t;
  }

  // --initial=store: per limit, every stable plant stored at that limit is
  // its initial design; the optimum cannot be worse than the first run's.
  long long most = 0;
  std::map<double, long long> stable;
  for (int k = 0; k < 2; ++k) {
    const std::string q =
        "SELECT count(*) FROM plants WHERE design_feasible = 1 AND theta_max_deg = " + names[k];
    stable[thetas[k]] = StoreCount(store, q.c_str());
    most = std::max(most, stable[thetas[k]]);
  }
  const int budget = static_cast<int>(most) + 2;
  const testing::CommandRun seeded = Cli("optimize --theta-max-deg=7,5 --initial=store --budget=" +
                                         std::to_string(budget) + " " + common);
  ASSERT_EQ(seeded.code, 0) << seeded.out;
  const nlohmann::json s3 = Summary(dir);
  ASSERT_EQ(s3["optimum"].size(), 2u);
  const auto rows3 = RowsByLimit(dir + "/history.csv");
  for (int k = 0; k < 2; ++k) {
    const nlohmann::json& o = s3["optimum"][k];
    const std::string& t = names[k];
    EXPECT_EQ(o["theta_max_deg"].get<double>(), thetas[k]);
    const std::vector<std::string>& hist = rows3.at(thetas[k]);
    EXPECT_EQ(std::count_if(hist.begin(), hist.end(),
                            [](const std::string& r) { return r.rfind("0,", 0) == 0; }),
              stable[thetas[k]])
        << t;
    EXPECT_LE(o["plant_evaluations"].get<int>(), budget) << t;
    EXPECT_GE(o["reused"].get<long long>(), stable[thetas[k]]) << t;
    EXPECT_LE(o["lcoe_per_MWh"].get<double>(), s["optimum"][k]["lcoe_per_MWh"].get<double>())
        << t;
  }

  // Refused, one line naming the flag (exit 2), the folder unchanged.
  const std::string summary = testing::ReadFile(dir + "/summary.json");
  const std::string history = testing::ReadFile(dir + "/history.csv");
  const long long plants = StoreCount(store, "SELECT count(*) FROM plants");
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"--theta-max-deg=7,9 --initial=store", "holds no plant at theta 9 deg"},
      {"--theta-max-deg=7,5,7", "bound 7 given twice"},
      {"--theta-max-deg=5,46", "expected a bound in (0, 45]"},
  };
  for (const auto& [flags, needle] : bad) {
    const testing::CommandRun r = Cli("optimize " + flags + " " + common);
    const std::string flag = flags.find("initial") != std::string::npos ? "--initial: "
                                                                         : "--theta-max-deg: ";
    EXPECT_EQ(r.code, 2) << flags << ": " << r.out;
    EXPECT_NE(r.out.find(flag), std::string::npos) << flags << ": " << r.out;
    EXPECT_NE(r.out.find(needle), std::string::npos) << flags << ": " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << flags << ": " << r.out;
  }
  EXPECT_EQ(testing::ReadFile(dir + "/summary.json"), summary);
  EXPECT_EQ(testing::ReadFile(dir + "/history.csv"), history);
  EXPECT_EQ(StoreCount(store, "SELECT count(*) FROM plants"), plants);
}

// --plot: the plot data (the surrogate on a 61 x 61 lattice, the stored
// plants) and scripts/plot_optimize.py's PNG; a short budget (the initial
// grid and one infill plant).
TEST(OptimizeCli, PlotDrawsTheSurrogateMap) {
  const std::string dir = testing::TempDir("optimize_cli") + "/plot";
  const std::string config = testing::ShortSweepConfig(testing::TempDir("optimize_cli_cfg3"));
  const testing::CommandRun r = Cli("optimize --config=" + config +
                                    " --budget=12 --threads=2 --plot --out=" + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  std::string header;
  const auto map = ReadCsv(dir + "/surrogate_map.csv", &header);
  EXPECT_EQ(header, "cs_m,cd_m,predicted_lcoe,admissible");
  EXPECT_EQ(map.size(), 61u * 61u);
  int admissible = 0;
  for (const auto& row : map) admissible += row[3] == "1";
  EXPECT_GT(admissible, 0);
  EXPECT_LT(admissible, int(map.size()));  // the unstable corner is outside
  const auto plants = ReadCsv(dir + "/stored_plants.csv", &header);
  EXPECT_EQ(plants.size(), std::size_t(Summary(dir)["plant_evaluations"].get<int>()));
  const std::string png = testing::ReadFile(dir + "/optimize_map.png");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_FALSE(fs::exists(dir + "/optimize_map.png.tmp"));
}

TEST(OptimizeCli, BadInputNamesTheFlagAndWritesNothing) {
  const std::string base = testing::TempDir("optimize_cli") + "/bad";
  const std::string config = testing::ShortSweepConfig(testing::TempDir("optimize_cli_cfg2"));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--surrogate=gp", "--surrogate"},
      {"--model=both", "--model"},
      {"--initial=5", "--initial"},
      {"--initial=lhs:1", "--initial"},
      {"--initial=0x4", "--initial"},
      {"--initial=store", "--initial"},  // no store in the folder
      {"--initial=8x8", "--budget"},     // more admissible plants than 40
      {"--budget=0", "--budget"},
      {"--budget=100000", "--budget: expected 1..2000 plant evaluations"},
      {"--initial=9999x9999", "--initial: '9999x9999' has 99980001 points, more than the largest budget"},
      {"--initial=lhs:5000", "--initial: 'lhs:5000' has 5000 points"},
      {"--batch=0", "--batch"},
      {"--tolerance=0", "--tolerance"},
      {"--tolerance=2", "--tolerance"},
      {"--cost-factors=1", "--cost-factors"},
      {"--theta-max-deg=100", "--theta-max-deg"},
      {"--theta-max-deg=6,6", "--theta-max-deg: bound 6 given twice"},
      {"--theta-max-deg=4,100", "--theta-max-deg: expected a bound in (0, 45]"},
      {"--omega-max-radps=-1", "--omega-max-radps"},
      {"--threads=-3", "--threads"},
  };
  int i = 0;
  for (const auto& [flag, name] : cases) {
    const std::string dir = base + std::to_string(i++);
    const testing::CommandRun r =
        Cli("optimize --config=" + config + " " + flag + " --out=" + dir);
    EXPECT_EQ(r.code, 2) << flag << ": " << r.out;  // usage errors exit 2
    EXPECT_NE(r.out.find(name), std::string::npos) << flag << ": " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << flag << ": " << r.out;
    EXPECT_FALSE(fs::exists(dir)) << flag;
  }
  // A folder holding another command's files is refused before anything.
  const std::string other = base + "_other";
  fs::create_directories(other);
  testing::WriteFile(other + "/notes.txt", "x");
  const testing::CommandRun r = Cli("optimize --config=" + config + " --out=" + other);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--out"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(other + "/results.sqlite"));
  // A sweep-only flag is foreign to optimize.
  const testing::CommandRun f = Cli("optimize --grid=3x3 --out=" + base + "_f");
  EXPECT_EQ(f.code, 2) << f.out;
  EXPECT_NE(f.out.find("--grid"), std::string::npos) << f.out;
}

}  // namespace
}  // namespace fowtccd
