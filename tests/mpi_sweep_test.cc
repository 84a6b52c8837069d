// fowtccd sweep and optimize under mpirun (2 ranks, OpenMPI) on 60 s of
// each wind case: the same table (sweep) and history (optimize) as one
// process, bit for bit with cold starts; a failing evaluation aborts the
// job with one line; a rank killed by SIGKILL ends the job within a bounded
// time, and a rerun in one process finishes the store with each plant once
// and the uninterrupted table.
#include <gtest/gtest.h>
#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <thread>
#include <nlohmann/json.hpp>

#include "tests/store_count.h"
#include "tests/test_util.h"

extern char** environ;

namespace fowtccd {
namespace {
namespace fs = std::filesystem;

const std::string kMpirun =
    std::string(FOWTCCD_MPIRUN_PATH) + " --allow-run-as-root --oversubscribe -np 2 ";

testing::CommandRun Sweep(const std::string& args, bool mpi) {
  return testing::RunCommand((mpi ? kMpirun : "") + FOWTCCD_CLI_PATH + " sweep " + args);
}

using testing::StoreCount;

// Every plant of the grid stored once, with its 11 solves if feasible.
void ExpectEachPlantOnce(const std::string& dir, int plants) {
  const std::string store = dir + "/results.sqlite";
  EXPECT_EQ(StoreCount(store, "SELECT count(*) FROM plants"), plants);
  EXPECT_EQ(StoreCount(store, "SELECT count(*) FROM (SELECT DISTINCT cs_m, cd_m, "
                              "theta_max_deg, omega_max_radps FROM plants)"),
            plants);
  EXPECT_EQ(StoreCount(store, "SELECT count(*) FROM solves"),
            11 * StoreCount(store, "SELECT count(*) FROM plants WHERE design_feasible = 1"));
}

struct Row {
  std::string key, lcoe;  // "cs,cd,theta,feasible" and the LCOE field
};

std::vector<Row> Rows(const std::string& dir) {
  std::istringstream in(testing::ReadFile(dir + "/lcoe.csv"));
  std::vector<Row> rows;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string item; std::getline(ss, item, ',');) f.push_back(item);
    while (f.size() < 8) f.push_back("");
    rows.push_back({f[0] + "," + f[1] + "," + f[2] + "," + f[3], f[6]});
  }
  return rows;
}

// Same designs and verdicts, LCOE within `rel` (infinite ones equal).
void ExpectSameTable(const std::string& a, const std::string& b, double rel) {
  const std::vector<Row> x = Rows(a), y = Rows(b);
  ASSERT_EQ(x.size(), y.size());
  for (size_t i = 0; i < x.size(); ++i) {
    EXPECT_EQ(x[i].key, y[i].key);
    if (x[i].lcoe.empty() || x[i].lcoe == "inf" || y[i].lcoe.empty() || y[i].lcoe == "inf") {
      EXPECT_EQ(x[i].lcoe, y[i].lcoe) << x[i].key;
      continue;
    }
    const double u = std::stod(x[i].lcoe), v = std::stod(y[i].lcoe);
    EXPECT_LE(std::abs(u - v), rel * std::abs(u)) << x[i].key << ": " << u << " vs " << v;
  }
}

// A 3 x 3 grid at 6 deg: mpirun -np 2 against one process with 1 and with
// 2 threads; warm starts on (LCOE within 1e-6) and off (lcoe.csv equal).
TEST(MpiSweep, SameTableAsOneProcess) {
  const std::string base = testing::TempDir("mpi_sweep") + "/same";
  const std::string config = testing::ShortSweepConfig(base);
  const std::string args = "--config=" + config + " --grid=3x3 --theta-max-deg=6 ";
  for (const std::string warm : {"true", "false"}) {
    const std::string w = "--warm-start=" + warm + " ";
    const std::string one = base + "/one_" + warm, two = base + "/two_" + warm,
                      mpi = base + "/mpi_" + warm;
    for (const auto& [dir, flags, use_mpi] :
         {std::make_tuple(one, std::string("--threads=1 "), false),
          std::make_tuple(two, std::string("--threads=2 "), false),
          std::make_tuple(mpi, std::string("--threads=1 "), true)}) {
      const testing::CommandRun r = Sweep(args + w + flags + "--out=" + dir, use_mpi);
      ASSERT_EQ(r.code, 0) << r.out;
      ExpectEachPlantOnce(dir, 9);
      const nlohmann::json s = nlohmann::json::parse(testing::ReadFile(dir + "/summary.json"));
      EXPECT_EQ(s["evaluated"], 9) << dir;
      if (use_mpi) {
        // The queue reached both ranks (rank 1 asks at once, a plant takes
        // ~0.1 s).
        ASSERT_EQ(s["evaluated_by_rank"].size(), 2u);
        EXPECT_GE(s["evaluated_by_rank"][0].get<int>(), 1);
        EXPECT_GE(s["evaluated_by_rank"][1].get<int>(), 1);
      }
      EXPECT_EQ(s["solves"].get<long long>(),
                StoreCount(dir + "/results.sqlite", "SELECT count(*) FROM solves"));
    }
    if (warm == "false") {
      const std::string ref = testing::ReadFile(one + "/lcoe.csv");
      EXPECT_EQ(testing::ReadFile(two + "/lcoe.csv"), ref);
      EXPECT_EQ(testing::ReadFile(mpi + "/lcoe.csv"), ref);
    } else {
      ExpectSameTable(one, two, 1e-6);
      ExpectSameTable(one, mpi, 1e-6);
    }
  }
}

// optimize with batches of 2: mpirun -np 2 (the batch defaults to the
// process count) proposes and evaluates exactly what one process does with
// --batch=2 (cold starts: a plant's result does not depend on the process);
// each plant is stored once.
TEST(MpiOptimize, SameHistoryAsOneProcess) {
  const std::string base = testing::TempDir("mpi_sweep") + "/optimize";
  const std::string config = testing::ShortSweepConfig(base);
  const std::string args = std::string(FOWTCCD_CLI_PATH) + " optimize --config=" + config +
                           " --initial=3x3 --budget=13 --warm-start=false --threads=1 ";
  const testing::CommandRun one =
      testing::RunCommand(args + "--batch=2 --out=" + base + "/one");
  ASSERT_EQ(one.code, 0) << one.out;
  const testing::CommandRun mpi = testing::RunCommand(kMpirun + args + "--out=" + base + "/mpi");
  ASSERT_EQ(mpi.code, 0) << mpi.out;
  EXPECT_EQ(testing::ReadFile(base + "/mpi/history.csv"),
            testing::ReadFile(base + "/one/history.csv"));
  const nlohmann::json a = nlohmann::json::parse(testing::ReadFile(base + "/one/summary.json"));
  const nlohmann::json b = nlohmann::json::parse(testing::ReadFile(base + "/mpi/summary.json"));
  EXPECT_EQ(b["ranks"], 2);
  EXPECT_EQ(b["batch"], 2);
  for (const char* k : {"cs_m", "cd_m", "lcoe_per_MWh", "plant_evaluations", "inner_solves"}) {
    EXPECT_EQ(a[k], b[k]) << k;
  }
  const std::string store = base + "/mpi/results.sqlite";
  const long long plants = StoreCount(store, "SELECT count(*) FROM plants");
  EXPECT_EQ(plants, b["plant_evaluations"].get<long long>());
  EXPECT_EQ(StoreCount(store, "SELECT count(*) FROM (SELECT DISTINCT cs_m, cd_m FROM plants)"),
            plants);
  EXPECT_EQ(StoreCount(store, "SELECT count(*) FROM solves"), b["inner_solves"].get<long long>());
}

// optimize over two pitch limits under mpirun -np 2: the same history (both
// limits, in turn) as one process with --batch=2, so the ranks evaluate
// each plant at its own limit, also once the limit changes; each limit's
// plants stored once.
TEST(MpiOptimize, SeveralPitchLimitsSameHistoryAsOneProcess) {
  const std::string base = testing::TempDir("mpi_sweep") + "/optimize_limits";
  const std::string config = testing::ShortSweepConfig(base);
  const std::string args = std::string(FOWTCCD_CLI_PATH) + " optimize --config=" + config +
                           " --theta-max-deg=7,5 --initial=3x3 --budget=9 --warm-start=false"
                           " --threads=1 ";
  const testing::CommandRun one =
      testing::RunCommand(args + "--batch=2 --out=" + base + "/one");
  ASSERT_EQ(one.code, 0) << one.out;
  const testing::CommandRun mpi = testing::RunCommand(kMpirun + args + "--out=" + base + "/mpi");
  ASSERT_EQ(mpi.code, 0) << mpi.out;
  EXPECT_EQ(testing::ReadFile(base + "/mpi/history.csv"),
            testing::ReadFile(base + "/one/history.csv"));
  const nlohmann::json a = nlohmann::json::parse(testing::ReadFile(base + "/one/summary.json"));
  const nlohmann::json b = nlohmann::json::parse(testing::ReadFile(base + "/mpi/summary.json"));
  EXPECT_EQ(b["ranks"], 2);
  ASSERT_EQ(b["optimum"].size(), 2u);
  for (int k = 0; k < 2; ++k) {
    for (const char* key : {"theta_max_deg", "cs_m", "cd_m", "lcoe_per_MWh",
                            "plant_evaluations", "inner_solves"}) {
      EXPECT_EQ(a["optimum"][k][key], b["optimum"][k][key]) << k << " " << key;
    }
  }
  const std::string store = base + "/mpi/results.sqlite";
  EXPECT_EQ(StoreCount(store, "SELECT count(*) FROM plants"),
            b["plant_evaluations"].get<long long>());
  EXPECT_EQ(StoreCount(store, "SELECT count(*) FROM (SELECT DISTINCT cs_m, cd_m, theta_max_deg "
                              "FROM plants)"),
            b["plant_evaluations"].get<long long>());
  EXPECT_EQ(StoreCount(store, "SELECT count(*) FROM solves"), b["inner_solves"].get<long long>());
}

// optimize: an evaluation that throws on either rank (solver.backend ipopt
// is refused when the evaluator is built) ends the job with one rank's
// line, not a hang.
TEST(MpiOptimize, AnExceptionInARankAbortsTheJob) {
  const std::string base = testing::TempDir("mpi_sweep") + "/optimize_throw";
  const std::string config =
      testing::ShortSweepConfig(base, {{"backend: ceres", "backend: ipopt"}});
  const auto t0 = std::chrono::steady_clock::now();
  const testing::CommandRun r =
      testing::RunCommand(kMpirun + FOWTCCD_CLI_PATH + " optimize --config=" + config +
                          " --initial=2x2 --budget=6 --threads=1 --out=" + base + "/out");
  EXPECT_NE(r.code, 0) << r.out;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(60));
  EXPECT_NE(r.out.find("fowtccd optimize: rank "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("solver.backend"), std::string::npos) << r.out;
  EXPECT_EQ(StoreCount(base + "/out/results.sqlite", "SELECT count(*) FROM plants"), 0);
}

// An evaluation that throws (the plant evaluator refuses solver.backend
// ipopt when it is first built, on either rank) aborts the job: non-zero
// exit, the rank's one-line message, nothing stored.
TEST(MpiSweep, AnExceptionInARankAbortsTheJob) {
  const std::string base = testing::TempDir("mpi_sweep") + "/throw";
  const std::string config =
      testing::ShortSweepConfig(base, {{"backend: ceres", "backend: ipopt"}});
  const auto t0 = std::chrono::steady_clock::now();
  const testing::CommandRun r =
      Sweep("--config=" + config + " --grid=2x2 --theta-max-deg=6 --threads=1 --out=" + base +
                "/out",
            true);
  EXPECT_NE(r.code, 0) << r.out;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(60));
  EXPECT_NE(r.out.find("fowtccd sweep: rank "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("solver.backend"), std::string::npos) << r.out;
  EXPECT_EQ(StoreCount(base + "/out/results.sqlite", "SELECT count(*) FROM plants"), 0);
}

// The pids of processes whose command line mentions `needle` and whose
// environment holds `env` exactly.
std::vector<pid_t> Processes(const std::string& needle, const std::string& env) {
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmd, environ_text;
    try {
      cmd = testing::ReadFile(e.path().string() + "/cmdline");
      environ_text = testing::ReadFile(e.path().string() + "/environ");
    } catch (...) {
      continue;
    }
    if (cmd.find(needle) == std::string::npos) continue;
    if (('\0' + environ_text).find('\0' + env + '\0') == std::string::npos) continue;
    out.push_back(std::stoi(name));
  }
  return out;
}

// SIGKILL to rank 1 once a plant is stored: mpirun ends the job (non-zero)
// within 30 s; a rerun in one process stores the rest, each plant once,
// and writes the lcoe.csv of an uninterrupted run (cold starts, so the
// table does not depend on which process evaluated what).
TEST(MpiSweep, KilledRankAbortsTheJobAndARerunResumes) {
  const std::string base = testing::TempDir("mpi_sweep") + "/kill";
  const std::string config = testing::ShortSweepConfig(base);
  const std::string args =
      "--config=" + config + " --grid=4x4 --theta-max-deg=6 --warm-start=false ";
  const testing::CommandRun ref = Sweep(args + "--threads=2 --out=" + base + "/ref", false);
  ASSERT_EQ(ref.code, 0) << ref.out;

  const std::string dir = base + "/killed";
  const std::string store = dir + "/results.sqlite";
  std::vector<std::string> argv_s = {FOWTCCD_MPIRUN_PATH, "--allow-run-as-root",
                                     "--oversubscribe",   "-np",
                                     "2",                 FOWTCCD_CLI_PATH,
                                     "sweep",             "--config=" + config,
                                     "--grid=4x4",        "--theta-max-deg=6",
                                     "--warm-start=false", "--threads=1",
                                     "--out=" + dir};
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, FOWTCCD_MPIRUN_PATH, &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline &&
         StoreCount(store, "SELECT count(*) FROM plants") < 1) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const std::vector<pid_t> rank1 = Processes("--out=" + dir, "OMPI_COMM_WORLD_RANK=1");
  ASSERT_EQ(rank1.size(), 1u) << "rank 1 of the sweep not found";
  ASSERT_EQ(kill(rank1[0], SIGKILL), 0);

  int status = 0;
  pid_t got = 0;
  deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while ((got = waitpid(pid, &status, WNOHANG)) == 0 &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (got == 0) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    for (pid_t p : Processes("--out=" + dir, "OMPI_COMM_WORLD_RANK=0")) kill(p, SIGKILL);
    FAIL() << "mpirun did not end within 30 s of the kill";
  }
  ASSERT_EQ(got, pid);
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
      << "mpirun exited 0 although rank 1 was killed";
  const long long stored = StoreCount(store, "SELECT count(*) FROM plants");
  EXPECT_GE(stored, 1);
  EXPECT_LT(stored, 16) << "the sweep finished before the kill";

  const testing::CommandRun rerun = Sweep(args + "--threads=2 --out=" + dir, false);
  ASSERT_EQ(rerun.code, 0) << rerun.out;
  const nlohmann::json s = nlohmann::json::parse(testing::ReadFile(dir + "/summary.json"));
  EXPECT_EQ(s["reused"].get<long long>(), stored);
  EXPECT_EQ(s["reused"].get<int>() + s["evaluated"].get<int>(), 16);
  ExpectEachPlantOnce(dir, 16);
  EXPECT_EQ(testing::ReadFile(dir + "/lcoe.csv"), testing::ReadFile(base + "/ref/lcoe.csv"));
}

}  // namespace
}  // namespace fowtccd
