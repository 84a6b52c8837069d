// fowtccd sweep as a user runs it (on 60 s of each wind case, 241 nodes):
// the files and their agreement, reuse of a finished store, cost factors as
// post-processing, resumption after kill -9, bad input leaving the store
// intact; and the canonical settings text that keys the store.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <thread>
#include <nlohmann/json.hpp>

#include "core/config/canonical_settings.h"
#include "core/util/folder_lock.h"
#include "core/util/paths.h"
#include "tests/store_count.h"
#include "tests/test_util.h"

extern char** environ;

namespace fowtccd {
namespace {
namespace fs = std::filesystem;

using CliRun = testing::CommandRun;

// `prefix` runs the program under another command (e.g. setpriv).
CliRun Cli(const std::string& args, const std::string& prefix = "") {
  return testing::RunCommand(prefix + std::string(FOWTCCD_CLI_PATH) + " " + args);
}

using testing::Edited;

std::string ShortConfig(const std::string& dir,
                        const std::vector<std::pair<std::string, std::string>>& more = {}) {
  return testing::ShortSweepConfig(dir, more);
}

struct CsvRow {
  double cs, cd, theta;
  bool feasible;
  std::string lcoe;
};

std::vector<CsvRow> ReadRows(const std::string& path) {
  std::istringstream in(testing::ReadFile(path));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line,
            "cs_m,cd_m,theta_max_deg,feasible,aep_MWh,capex_per_kW,lcoe_per_MWh,"
            "n_infeasible_cases");
  std::vector<CsvRow> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string item; std::getline(ss, item, ',');) f.push_back(item);
    while (f.size() < 8) f.push_back("");
    rows.push_back({std::stod(f[0]), std::stod(f[1]), std::stod(f[2]), f[3] == "1", f[6]});
  }
  return rows;
}

double MinFiniteLcoe(const std::vector<CsvRow>& rows) {
  double best = std::numeric_limits<double>::infinity();
  for (const CsvRow& r : rows) {
    if (r.feasible && !r.lcoe.empty() && r.lcoe != "inf") best = std::min(best, std::stod(r.lcoe));
  }
  return best;
}

nlohmann::json Summary(const std::string& dir) {
  return nlohmann::json::parse(testing::ReadFile(dir + "/summary.json"));
}

using testing::StoreCount;

// The folder's files and their bytes; the lock file only by name (it holds
// the pid of the last run that took it).
std::map<std::string, std::string> FolderBytes(const std::string& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    m[name] = name == FolderLock::kFileName ? "" : testing::ReadFile(e.path().string());
  }
  return m;
}

TEST(CanonicalSettings, IgnoresLayoutAndCostButNotValuesOrTheTable) {
  const std::string dir = testing::TempDir("sweep_cli") + "/canonical";
  fs::create_directories(dir);
  const std::string base = testing::ReadFile(DefaultConfigPath());
  const auto text_of = [&](const std::string& name, const std::string& yaml) {
    const std::string path = dir + "/" + name + ".yaml";
    testing::WriteFile(path, yaml);
    return CanonicalSettingsText(path);
  };
  const std::string table = testing::ReadFile(DataDir() + "/iea15_rotor_performance.txt");
  testing::WriteFile(dir + "/iea15_rotor_performance.txt", table);
  const std::string schedule = testing::ReadFile(DataDir() + "/iea15_peak_shaving.txt");
  testing::WriteFile(dir + "/iea15_peak_shaving.txt", schedule);
  const std::string ref = text_of("ref", base);
  EXPECT_EQ(text_of("layout", "# another comment\n" +
                                  Edited(base, {{"{min: 36.0, max: 78.0, count: 7}",
                                                 "{count: 7,   max: 78.0, min: 36.0}"}})),
            ref);
  EXPECT_EQ(text_of("cost", Edited(base, {{"spacing_cost_factor: 1.0",
                                           "spacing_cost_factor: 0.8"}})),
            ref);
  EXPECT_NE(text_of("value", Edited(base, {{"horizon_s: 600.0", "horizon_s: 60.0"}})), ref);
  // Numbers compare as numbers; the name, the thread count and the tables'
  // paths (their contents are hashed) cannot change a result.
  EXPECT_EQ(text_of("digits", Edited(base, {{"horizon_s: 600.0", "horizon_s: 6.0e2"},
                                            {"gen_speed_max_radps: 0.7850",
                                             "gen_speed_max_radps: 0.785"}})),
            ref);
  EXPECT_EQ(text_of("name", Edited(base, {{"name: IEA-15MW on VolturnUS-S (fowtccd default)",
                                           "name: another study"},
                                          {"threads: 0", "threads: 2"}})),
            ref);
  fs::create_directories(dir + "/tables");
  testing::WriteFile(dir + "/tables/rotor.txt", table);
  EXPECT_EQ(text_of("moved", Edited(base, {{"performance_table: iea15_rotor_performance.txt",
                                            "performance_table: tables/rotor.txt"}})),
            ref);
  testing::WriteFile(dir + "/iea15_rotor_performance.txt", table + "\n");
  EXPECT_NE(text_of("table", base), ref);
  testing::WriteFile(dir + "/iea15_rotor_performance.txt", table);
  EXPECT_EQ(text_of("table_back", base), ref);
  testing::WriteFile(dir + "/iea15_peak_shaving.txt", schedule + "\n");
  EXPECT_NE(text_of("schedule", base), ref);
  EXPECT_THROW(CanonicalSettingsText(dir + "/missing.yaml"), InputError);
}

// A 2 x 2 sweep: the three files agree; a rerun reuses every plant and
// writes the same lcoe.csv; other cost factors change the LCOE without a
// solve; --plot adds maps that a rerun accepts; the thread count does not
// change the results; bad input leaves the store byte-identical.
TEST(SweepCli, WritesReusesRecostsAndRefusesBadInput) {
  const std::string base = testing::TempDir("sweep_cli") + "/grid2";
  const std::string config = ShortConfig(base);
  const std::string dir = base + "/a";
  const std::string args = "sweep --config=" + config + " --grid=2x2 --theta-max-deg=6 ";
  const CliRun r = Cli(args + "--threads=2 --out=" + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(dir + "/results.sqlite"));
  const std::vector<CsvRow> rows = ReadRows(dir + "/lcoe.csv");
  ASSERT_EQ(rows.size(), 4u);
  for (size_t i = 1; i < rows.size(); ++i) {
    EXPECT_LT(std::make_pair(rows[i - 1].cs, rows[i - 1].cd),
              std::make_pair(rows[i].cs, rows[i].cd));
  }
  const nlohmann::json s = Summary(dir);
  EXPECT_EQ(s["plants"], 4);
  EXPECT_EQ(s["evaluated"], 4);
  EXPECT_EQ(s["reused"], 0);
  EXPECT_EQ(s["fowtccd_version"], testing::CliVersion());
  const double best = MinFiniteLcoe(rows);
  ASSERT_TRUE(std::isfinite(best)) << testing::ReadFile(dir + "/lcoe.csv");
  EXPECT_EQ(s["optimum"].size(), 1u);
  EXPECT_EQ(s["optimum"][0]["theta_max_deg"].get<double>(), 6.0);
  EXPECT_NEAR(s["optimum"][0]["lcoe_per_MWh"].get<double>(), best, 1e-9 * best);
  const std::string csv = testing::ReadFile(dir + "/lcoe.csv");
  const long long solves = StoreCount(dir + "/results.sqlite", "SELECT count(*) FROM solves");
  EXPECT_EQ(s["solves"].get<long long>(), solves);

  const CliRun again = Cli(args + "--out=" + dir);
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_EQ(Summary(dir)["reused"], 4);
  EXPECT_EQ(Summary(dir)["solves"], 0);
  EXPECT_EQ(testing::ReadFile(dir + "/lcoe.csv"), csv);

  const CliRun recost = Cli(args + "--cost-factors=0.8,0.8 --out=" + dir);
  ASSERT_EQ(recost.code, 0) << recost.out;
  EXPECT_EQ(Summary(dir)["solves"], 0);
  EXPECT_EQ(StoreCount(dir + "/results.sqlite", "SELECT count(*) FROM solves"), solves);
  EXPECT_LT(MinFiniteLcoe(ReadRows(dir + "/lcoe.csv")), best);
  ASSERT_EQ(Cli(args + "--out=" + dir).code, 0);  // back to the config's factors
  EXPECT_EQ(testing::ReadFile(dir + "/lcoe.csv"), csv);

  // --plot on the finished store; the maps it adds do not block a rerun.
  if (std::system("/usr/bin/python3 -c 'import matplotlib, numpy' 2>/dev/null") == 0) {
    const CliRun plot = Cli(args + "--plot --out=" + dir);
    ASSERT_EQ(plot.code, 0) << plot.out;
    EXPECT_TRUE(fs::exists(dir + "/lcoe_theta6.png")) << plot.out;
    ASSERT_EQ(Cli(args + "--out=" + dir).code, 0);
    EXPECT_EQ(testing::ReadFile(dir + "/lcoe.csv"), csv);
  }

  const CliRun one = Cli(args + "--threads=1 --out=" + base + "/one_thread");
  ASSERT_EQ(one.code, 0) << one.out;
  EXPECT_EQ(testing::ReadFile(base + "/one_thread/lcoe.csv"), csv);

  // Bad input against the finished store: nothing in the folder changes.
  const std::string other = ShortConfig(base + "/other", {{"nodes: 241", "nodes: 201"}});
  const std::string foreign = base + "/foreign";
  fs::create_directories(foreign);
  testing::WriteFile(foreign + "/notes.txt", "mine");
  const auto before = FolderBytes(dir);
  struct Case {
    std::string args, needle;
  } bad[] = {
      {args + "--cs-range=50,40", "--cs-range: expected MIN < MAX"},
      {args + "--cd-range=10,10", "--cd-range: expected MIN < MAX"},
      {args + "--cs-range=40", "--cs-range: expected MIN,MAX"},
      // Beyond the plant grid the capital cost would be extrapolated (and
      // c_d = 80 m has no geometry at c_s = 40 m): refused before any plant.
      {args + "--cs-range=40,200", "--cs-range: expected a range inside the config's plant grid"},
      {"sweep --config=" + config + " --grid=1x3 --cs-range=40,40 --cd-range=6,80 --theta-max-deg=6",
       "--cd-range: expected a range inside the config's plant grid [6, 24] m"},
      {"sweep --config=" + config + " --grid=0x2", "--grid: expected NSxND"},
      {"sweep --config=" + config + " --grid=2", "--grid: expected NSxND"},
      {"sweep --config=" + config + " --grid=2x2 --theta-max-deg=0", "--theta-max-deg: expected"},
      {"sweep --config=" + config + " --grid=2x2 --theta-max-deg=6,-1",
       "--theta-max-deg: expected"},
      {args + "--cost-factors=0,1", "--cost-factors: expected FS,FD"},
      {args + "--cost-factors=1e308,1", "--cost-factors: expected FS,FD in (0, 100]"},
      {"sweep --config=" + config + " --grid=10000x10000 --theta-max-deg=6",
       "--grid: a sweep holds at most 1e+06 plant evaluations"},
      {args + "--omega-max-radps=0", "--omega-max-radps: expected a positive"},
      {"sweep --config=" + other + " --grid=2x2 --theta-max-deg=6", "results.sqlite"},
  };
  for (const Case& b : bad) {
    const CliRun e = Cli(b.args + " --out=" + dir);
    // Flag errors are usage errors (exit 2), the store's other input errors 1.
    EXPECT_EQ(e.code, b.needle.rfind("--", 0) == 0 ? 2 : 1) << b.args;
    EXPECT_NE(e.out.find(b.needle), std::string::npos) << b.args << " -> " << e.out;
    EXPECT_EQ(std::count(e.out.begin(), e.out.end(), '\n'), 1) << e.out;
    EXPECT_EQ(FolderBytes(dir), before) << b.args;
  }
  const CliRun f = Cli(args + "--out=" + foreign);
  EXPECT_EQ(f.code, 2);
  EXPECT_NE(f.out.find("--out: " + foreign + " holds notes.txt"), std::string::npos) << f.out;
  EXPECT_EQ(FolderBytes(foreign).size(), 1u);

  // A read-only folder holding the finished store (root writes anywhere, so
  // as root the sweep runs as nobody).
  const std::string ro = base + "/readonly";
  fs::create_directories(ro);
  for (const auto& e : fs::directory_iterator(dir)) fs::copy(e.path(), ro / e.path().filename());
  fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                          fs::perms::group_exec | fs::perms::others_read |
                          fs::perms::others_exec);
  const bool root = geteuid() == 0;
  if (root && !fs::exists("/usr/bin/setpriv")) {
    GTEST_SKIP() << "read-only folder: running as root without /usr/bin/setpriv";
  }
  const std::string as_nobody = "/usr/bin/setpriv --reuid=65534 --regid=65534 --clear-groups ";
  if (root) {
    // nobody must reach the program and the study's files (a checkout in a
    // private folder, e.g. one made by mktemp -d, is out of its reach).
    const std::string table = DataDir() + "/iea15_rotor_performance.txt";
    const CliRun can = testing::RunCommand(as_nobody + "/bin/sh -c 'test -x " +
                                           std::string(FOWTCCD_CLI_PATH) + " && test -r " +
                                           table + " && test -r " + config + "'");
    if (can.code != 0) {
      fs::permissions(ro, fs::perms::owner_write, std::filesystem::perm_options::add);
      GTEST_SKIP() << "read-only folder: user nobody cannot run " << FOWTCCD_CLI_PATH
                   << " or read the study files (the checkout is not world-readable)";
    }
  }
  const auto ro_before = FolderBytes(ro);
  const CliRun w = Cli(args + "--out=" + ro, root ? as_nobody : "");
  // Refused at the folder's lock, before SQLite touches the store (so no
  // -wal or -shm file is left behind).
  EXPECT_EQ(w.code, 2) << w.out;
  EXPECT_NE(w.out.find(ro + "/.fowtccd.lock: cannot create the folder's lock"), std::string::npos)
      << w.out;
  EXPECT_EQ(std::count(w.out.begin(), w.out.end(), '\n'), 1) << w.out;
  EXPECT_EQ(FolderBytes(ro), ro_before);
  fs::permissions(ro, fs::perms::owner_write, std::filesystem::perm_options::add);
}

// kill -9 in the middle of a 3 x 3 sweep, then a rerun: the same lcoe.csv as
// an uninterrupted sweep, and every solve stored exactly once.
// Two runs in one folder at once (both only reusing a finished store): one
// writer per folder. Each pair leaves lcoe.csv and summary.json of one
// complete run (never a mix), the loser exits non-zero naming the folder and
// the other run, and every exit 0 wrote its files.
TEST(SweepCli, ConcurrentRunsInOneFolderNeverMix) {
  const std::string base = testing::TempDir("sweep_cli") + "/concurrent";
  const std::string config = ShortConfig(base);
  const std::string dir = base + "/a";
  const std::string args = "sweep --config=" + config + " --theta-max-deg=6 --out=" + dir;
  ASSERT_EQ(Cli(args + " --grid=3x3 --threads=2").code, 0);
  std::map<std::string, std::string> reference;  // grid -> its lcoe.csv
  for (const std::string g : {"2x2", "3x3"}) {
    const CliRun r = Cli(args + " --grid=" + g);
    ASSERT_EQ(r.code, 0) << r.out;
    reference[g] = testing::ReadFile(dir + "/lcoe.csv");
  }
  ASSERT_NE(reference["2x2"], reference["3x3"]);
  const std::string bin = FOWTCCD_CLI_PATH;
  int lost = 0;
  for (int pair = 0; pair < 25; ++pair) {
    const std::string cmd = "(" + bin + " " + args + " --grid=2x2 > " + base + "/a.out 2>&1; echo $? > " +
                            base + "/a.rc) & (" + bin + " " + args + " --grid=3x3 > " + base +
                            "/b.out 2>&1; echo $? > " + base + "/b.rc) & wait";
    ASSERT_EQ(testing::RunCommand(cmd).code, 0);
    const std::string csv = testing::ReadFile(dir + "/lcoe.csv");
    const bool is2 = csv == reference["2x2"], is3 = csv == reference["3x3"];
    ASSERT_TRUE(is2 || is3) << "pair " << pair << ": lcoe.csv is neither run's:\n" << csv;
    const nlohmann::json j = Summary(dir);
    EXPECT_EQ(j["plants"].get<int>(), is2 ? 4 : 9) << "pair " << pair << ": summary.json of the other run";
    for (const char* who : {"a", "b"}) {
      const int rc = std::stoi(testing::ReadFile(base + "/" + who + ".rc"));
      const std::string out = testing::ReadFile(base + "/" + who + ".out");
      if (rc != 0) {
        ++lost;
        EXPECT_NE(out.find(dir + " is in use by another fowtccd run (pid "), std::string::npos)
            << out;
      }
    }
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      EXPECT_EQ(name.find(".tmp"), std::string::npos) << "pair " << pair << ": " << name << " left";
    }
  }
  RecordProperty("runs_refused", lost);
}

TEST(SweepCli, ResumesAfterKill9) {
  const std::string base = testing::TempDir("sweep_cli") + "/kill";
  const std::string config = ShortConfig(base);
  const std::string args = "sweep --config=" + config + " --grid=3x3 --theta-max-deg=6 --threads=2";
  const CliRun ref = Cli(args + " --out=" + base + "/ref");
  ASSERT_EQ(ref.code, 0) << ref.out;

  const std::string dir = base + "/killed";
  const std::string store = dir + "/results.sqlite";
  const std::string cli = FOWTCCD_CLI_PATH;
  const std::string out_flag = "--out=" + dir, config_flag = "--config=" + config;
  std::vector<std::string> argv_s = {cli,           "sweep",    config_flag, "--grid=3x3",
                                     "--theta-max-deg=6", "--threads=2", out_flag};
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, cli.c_str(), &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline &&
         StoreCount(store, "SELECT count(*) FROM plants") < 1) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the sweep finished before the kill";
  const long long stored = StoreCount(store, "SELECT count(*) FROM plants");
  EXPECT_GE(stored, 1);
  EXPECT_LT(stored, 9);

  const CliRun rerun = Cli(args + " --out=" + dir);
  ASSERT_EQ(rerun.code, 0) << rerun.out;
  EXPECT_EQ(Summary(dir)["reused"].get<long long>(), stored);
  EXPECT_EQ(testing::ReadFile(dir + "/lcoe.csv"), testing::ReadFile(base + "/ref/lcoe.csv"));
  EXPECT_EQ(StoreCount(store, "SELECT count(*) FROM plants"), 9);
  EXPECT_EQ(StoreCount(store, "SELECT count(*) FROM solves"),
            11 * StoreCount(store, "SELECT count(*) FROM plants WHERE design_feasible = 1"));
}

}  // namespace
}  // namespace fowtccd
