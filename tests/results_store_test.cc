// Tests of the results store (core/outer/results_store.h): exact round trip,
// atomic and unique plants, settings isolation, resumption after kill -9,
// and one-line errors that leave the file intact.
#include "core/outer/results_store.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "core/util/paths.h"
#include "tests/store_test_records.h"
#include "tests/test_util.h"

namespace fowtccd {
namespace {

namespace fs = std::filesystem;
using testing::StoreTestKey;
using testing::StoreTestPlant;
using testing::StoreTestSummary;
using testing::ThrowsWith;

const std::string kSettingsA = R"({"solver":"ceres","nodes":2500})";
const std::string kSettingsB = R"({"solver":"ipopt","nodes":2500})";

bool SameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b));
}

::testing::AssertionResult SamePlant(const PlantRecord& a,
                                     const PlantRecord& b) {
  auto fail = [](const std::string& what) {
    return ::testing::AssertionFailure() << what << " differs";
  };
  if (!SameBits(a.key.cs_m, b.key.cs_m) || !SameBits(a.key.cd_m, b.key.cd_m) ||
      !SameBits(a.key.theta_max_deg, b.key.theta_max_deg) ||
      !SameBits(a.key.omega_max_radps, b.key.omega_max_radps)) {
    return fail("key");
  }
  if (a.design_feasible != b.design_feasible) return fail("design_feasible");
  if (a.reason != b.reason) return fail("reason");
  if (!SameBits(a.elapsed_s, b.elapsed_s)) return fail("elapsed_s");
  if (a.solves.size() != b.solves.size()) return fail("number of solves");
  for (size_t i = 0; i < a.solves.size(); ++i) {
    const SolveRecord& x = a.solves[i];
    const SolveRecord& y = b.solves[i];
    const std::string at = "solve " + std::to_string(i) + ": ";
    if (x.wind_case != y.wind_case) return fail(at + "wind_case");
    if (!SameBits(x.wind_mean_mps, y.wind_mean_mps)) return fail(at + "wind");
    if (x.status != y.status) return fail(at + "status");
    if (!SameBits(x.avg_power_W, y.avg_power_W)) return fail(at + "power");
    if (!SameBits(x.objective, y.objective)) return fail(at + "objective");
    if (x.iterations != y.iterations) return fail(at + "iterations");
    if (!SameBits(x.solve_time_s, y.solve_time_s)) return fail(at + "time");
    if (x.replay_verdict != y.replay_verdict) return fail(at + "replay verdict");
    if (!SameBits(x.replay_avg_power_W, y.replay_avg_power_W)) return fail(at + "replay power");
    if (!SameBits(x.power_ceiling_W, y.power_ceiling_W)) return fail(at + "ceiling");
  }
  return ::testing::AssertionSuccess();
}

std::string ReadBytes(const std::string& path) {
  return testing::ReadFile(path);
}

bool OneLine(const std::string& message) {
  return !message.empty() && message.find('\n') == std::string::npos;
}

// Runs `fn` in a forked child (as user nobody when this process is root, so
// file permissions apply) and returns what it reports: "E:" + the message of
// an InputError, "X:" + another exception, or "OK".
std::string InChild(const std::function<void()>& fn, bool as_nobody,
                    rlim_t file_size_limit = RLIM_INFINITY) {
  int fds[2];
  if (pipe(fds) != 0) return "X:pipe failed";
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    std::string report;
    if (as_nobody && geteuid() == 0 &&
        (setgid(65534) != 0 || setuid(65534) != 0)) {
      report = "X:cannot become nobody";
    } else {
      if (file_size_limit != RLIM_INFINITY) {
        signal(SIGXFSZ, SIG_IGN);
        const rlimit lim{file_size_limit, file_size_limit};
        setrlimit(RLIMIT_FSIZE, &lim);
      }
      try {
        fn();
        report = "OK";
      } catch (const InputError& e) {
        report = std::string("E:") + e.what();
      } catch (const std::exception& e) {
        report = std::string("X:") + e.what();
      }
    }
    if (write(fds[1], report.data(), report.size()) < 0) _exit(3);
    _exit(0);
  }
  close(fds[1]);
  std::string out;
  char buf[4096];
  ssize_t n;
  while ((n = read(fds[0], buf, sizeof buf)) > 0) out.append(buf, n);
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return "X:child died";
  return out;
}

// Runs SQL on a store file directly, bypassing ResultsStore.
void RawSql(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err);
  const std::string message = err ? err : "";
  sqlite3_free(err);
  sqlite3_close(db);
  ASSERT_EQ(rc, SQLITE_OK) << message;
}

// A store at dir/results.sqlite with plants 0..n-1 of the test sweep.
std::string MakeStore(const std::string& dir, int n, int solves = 11) {
  const std::string path = dir + "/results.sqlite";
  ResultsStore store = ResultsStore::Open(path, kSettingsA);
  for (int i = 0; i < n; ++i) {
    store.PutPlant(store.hash(), StoreTestPlant(i, solves),
                   StoreTestSummary(i));
  }
  return path;
}

TEST(SettingsHash, IsFnv1a64OfTheText) {
  // The published FNV-1a 64 test vectors.
  EXPECT_EQ(SettingsHash(""), "cbf29ce484222325");
  EXPECT_EQ(SettingsHash("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(SettingsHash("foobar"), "85944171f73967e8");
  EXPECT_NE(SettingsHash(kSettingsA), SettingsHash(kSettingsB));
}

TEST(ResultsStore, RoundTripsEveryValueExactlyAcrossOpens) {
  const std::string dir = testing::TempDir("store-roundtrip");
  const std::string path = dir + "/results.sqlite";
  PlantRecord odd = StoreTestPlant(3, 4);
  odd.key.cs_m = 0.1 + 0.2;
  odd.key.cd_m = std::nextafter(10.0, 11.0);
  odd.solves[0].avg_power_W = std::numeric_limits<double>::denorm_min();
  odd.solves[1].objective = std::numeric_limits<double>::max();
  odd.solves[2].avg_power_W = std::numeric_limits<double>::quiet_NaN();
  odd.solves[2].objective = -std::numeric_limits<double>::infinity();
  odd.solves[3].status = OcpStatus::kFailed;
  PlantSummary summary = StoreTestSummary(3);
  summary.lcoe_per_MWh = std::numeric_limits<double>::infinity();
  const PlantRecord infeasible = StoreTestPlant(5, 11);  // i % 13 == 5
  ASSERT_FALSE(infeasible.design_feasible);
  {
    ResultsStore store = ResultsStore::Open(path, kSettingsA);
    EXPECT_EQ(store.hash(), SettingsHash(kSettingsA));
    EXPECT_FALSE(store.HasPlant(store.hash(), odd.key));
    // Stored out of key order: Plants() orders by key, not by insertion.
    store.PutPlant(store.hash(), StoreTestPlant(7, 11), StoreTestSummary(7));
    store.PutPlant(store.hash(), odd, summary);
    store.PutPlant(store.hash(), infeasible, StoreTestSummary(5));
  }
  ResultsStore store = ResultsStore::Open(path, kSettingsA);
  EXPECT_TRUE(store.HasPlant(store.hash(), odd.key));
  const auto found = store.FindPlant(store.hash(), odd.key);
  ASSERT_TRUE(found.has_value());
  EXPECT_TRUE(SamePlant(*found, odd));
  const auto s = store.FindSummary(store.hash(), odd.key);
  ASSERT_TRUE(s.has_value());
  EXPECT_TRUE(SameBits(s->aep_MWh, summary.aep_MWh));
  EXPECT_TRUE(SameBits(s->capex_per_kW, summary.capex_per_kW));
  EXPECT_TRUE(SameBits(s->lcoe_per_MWh, summary.lcoe_per_MWh));
  EXPECT_EQ(s->infeasible_cases, summary.infeasible_cases);

  const auto again = store.FindPlant(store.hash(), infeasible.key);
  ASSERT_TRUE(again.has_value());
  EXPECT_TRUE(SamePlant(*again, infeasible));

  // A key one ulp away is another plant.
  PlantKey near = odd.key;
  near.cs_m = std::nextafter(near.cs_m, 1.0);
  EXPECT_FALSE(store.HasPlant(store.hash(), near));
  EXPECT_FALSE(store.FindPlant(store.hash(), near).has_value());

  const std::vector<PlantRecord> all = store.Plants(store.hash());
  ASSERT_EQ(all.size(), 3u);
  for (size_t i = 1; i < all.size(); ++i) {
    const PlantKey& a = all[i - 1].key;
    const PlantKey& b = all[i].key;
    EXPECT_TRUE(std::tie(a.cs_m, a.cd_m, a.theta_max_deg, a.omega_max_radps) <
                std::tie(b.cs_m, b.cd_m, b.theta_max_deg, b.omega_max_radps));
  }
  EXPECT_EQ(store.CountPlants(store.hash()), 3);
  EXPECT_EQ(store.CountSolves(store.hash()), 4 + 11 + 0);
  fs::remove_all(dir);
}

// docs/store-format.md quotes every CREATE statement of the schema as the
// store holds it.
TEST(ResultsStore, FormatDocQuotesTheSchema) {
  const std::string dir = testing::TempDir("store-doc");
  const std::string path = MakeStore(dir, 0);
  const std::string doc = ReadBytes(
      (fs::path(DataDir()) / ".." / "docs" / "store-format.md").string());
  ASSERT_FALSE(doc.empty());
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* q = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db,
                               "SELECT name, sql FROM sqlite_schema "
                               "WHERE sql IS NOT NULL",
                               -1, &q, nullptr),
            SQLITE_OK);
  int statements = 0;
  while (sqlite3_step(q) == SQLITE_ROW) {
    const std::string name =
        reinterpret_cast<const char*>(sqlite3_column_text(q, 0));
    const std::string sql =
        reinterpret_cast<const char*>(sqlite3_column_text(q, 1));
    EXPECT_NE(doc.find(sql), std::string::npos)
        << "docs/store-format.md lacks the schema of " << name << ":\n"
        << sql;
    ++statements;
  }
  sqlite3_finalize(q);
  sqlite3_close(db);
  EXPECT_EQ(statements, 4);  // settings, plants, solves, solve_rows
  fs::remove_all(dir);
}

// ---- Damaged stores: never a silently different plant ----

// A plant with three solve rows deleted behind the store's back is refused
// by its design (it was reused with 8 of 11 solves, its LCOE wrong).
TEST(DamagedStores, DeletedSolveRowsAreRefusedByDesign) {
  const std::string dir = testing::TempDir("store-deleted");
  const std::string path = MakeStore(dir, 6);
  RawSql(path, "DELETE FROM solves WHERE plant_id = 3 AND wind_case IN (5, 6, 7)");
  ResultsStore store = ResultsStore::Open(path, kSettingsA);
  const PlantKey damaged = StoreTestPlant(2, 11).key;  // the third plant stored
  const std::string needle = "cd=" + Num(damaged.cd_m) + " m";
  EXPECT_TRUE(ThrowsWith([&] { store.FindPlant(store.hash(), damaged); },
                         "is damaged (it holds 8 of its 11 solves)"));
  EXPECT_TRUE(ThrowsWith([&] { store.FindPlant(store.hash(), damaged); }, needle));
  EXPECT_TRUE(ThrowsWith([&] { store.FindSummary(store.hash(), damaged); }, "is damaged"));
  EXPECT_TRUE(ThrowsWith([&] { store.Plants(store.hash()); }, "DELETE FROM plants WHERE id = 3"));
  // The other plants read as stored.
  const auto other = store.FindPlant(store.hash(), StoreTestPlant(4, 11).key);
  ASSERT_TRUE(other.has_value());
  EXPECT_TRUE(SamePlant(*other, StoreTestPlant(4, 11)));
}

// A value changed in place (a stored power became 1.6e-241, status still
// optimal) is caught by the plant's digest.
TEST(DamagedStores, AValueChangedInPlaceIsRefused) {
  const std::string dir = testing::TempDir("store-changed");
  const std::string path = MakeStore(dir, 6);
  RawSql(path, "UPDATE solves SET avg_power_W = 1.6e-241 WHERE plant_id = 2 AND wind_case = 4");
  ResultsStore store = ResultsStore::Open(path, kSettingsA);
  EXPECT_TRUE(ThrowsWith([&] { store.FindPlant(store.hash(), StoreTestPlant(1, 11).key); },
                         "its rows do not match the digest stored with them"));
  RawSql(path, "UPDATE plants SET lcoe_per_MWh = 80 WHERE id = 4");
  EXPECT_TRUE(ThrowsWith([&] { store.FindSummary(store.hash(), StoreTestPlant(3, 11).key); },
                         "do not match the digest"));
}

// 16 bytes overwritten at each of many offsets of a real store file: every
// damaged copy is refused (SQLite's quick check, a read error, or a plant's
// digest) or reads back exactly the plants that were stored.
TEST(DamagedStores, OverwrittenBytesAreRefusedOrHarmless) {
  const std::string dir = testing::TempDir("store-bytes");
  const int n = 40;
  const std::string path = MakeStore(dir, n);
  std::vector<PlantRecord> original;
  for (int i = 0; i < n; ++i) original.push_back(StoreTestPlant(i, 11));
  const std::string bytes = testing::ReadFile(path);
  ASSERT_FALSE(fs::exists(path + "-wal") && fs::file_size(path + "-wal") > 0)
      << "the test needs the store checkpointed into its main file";
  int refused = 0, harmless = 0;
  unsigned seed = 12345;
  for (size_t at = 100; at + 16 < bytes.size(); at += 397) {
    std::string copy = bytes;
    for (int k = 0; k < 16; ++k) {
      seed = seed * 1103515245u + 12345u;
      copy[at + k] = static_cast<char>(seed >> 16);
    }
    const std::string damaged_dir = dir + "/at" + std::to_string(at);
    fs::create_directories(damaged_dir);
    const std::string damaged = damaged_dir + "/results.sqlite";
    testing::WriteFile(damaged, copy);
    try {
      ResultsStore store = ResultsStore::Open(damaged, kSettingsA);
      int same = 0;
      for (const PlantRecord& p : original) {
        const auto found = store.FindPlant(store.hash(), p.key);
        // A plant may be missing (it is then evaluated again); one that is
        // there must be the plant that was stored.
        if (found) {
          ASSERT_TRUE(SamePlant(*found, p)) << "offset " << at;
          ++same;
        }
      }
      for (const PlantRecord& p : store.Plants(store.hash())) {
        bool known = false;
        for (const PlantRecord& q : original) known |= static_cast<bool>(SamePlant(p, q));
        ASSERT_TRUE(known) << "offset " << at << ": a plant that was never stored";
      }
      ++harmless;
    } catch (const InputError&) {
      ++refused;
    }
    fs::remove_all(damaged_dir);
  }
  std::printf("%d damaged copies refused, %d read back unchanged\n", refused, harmless);
  EXPECT_GT(refused, 0);
}

// An existing empty file is not taken as a new store (it may be a store that
// was truncated): refused, untouched.
TEST(DamagedStores, AnEmptyFileIsRefused) {
  const std::string dir = testing::TempDir("store-empty");
  const std::string path = dir + "/results.sqlite";
  testing::WriteFile(path, "");
  EXPECT_TRUE(ThrowsWith([&] { ResultsStore::Open(path, kSettingsA); },
                         "an empty file (0 bytes), not a results store"));
  EXPECT_EQ(fs::file_size(path), 0u);
}

// A version 2 store (no digests) is migrated when opened: its plants read
// back unchanged, and from then on verified.
TEST(DamagedStores, VersionTwoStoresAreMigrated) {
  const std::string dir = testing::TempDir("store-migrate");
  const std::string path = MakeStore(dir, 5);
  RawSql(path,
         "ALTER TABLE plants DROP COLUMN digest; "
         "ALTER TABLE plants RENAME COLUMN aep_MWh TO aep_net_MWh; "
         "ALTER TABLE plants RENAME COLUMN capex_per_kW TO capital_per_kw; "
         "PRAGMA user_version = 2");
  {
    ResultsStore store = ResultsStore::Open(path, kSettingsA);
    const std::vector<PlantRecord> plants = store.Plants(store.hash());
    ASSERT_EQ(plants.size(), 5u);
    for (int i = 0; i < 5; ++i) {
      const auto found = store.FindPlant(store.hash(), StoreTestPlant(i, 11).key);
      ASSERT_TRUE(found.has_value());
      EXPECT_TRUE(SamePlant(*found, StoreTestPlant(i, 11)));
    }
  }
  RawSql(path, "UPDATE solves SET iterations = iterations + 1 WHERE plant_id = 1 AND wind_case = 1");
  ResultsStore store = ResultsStore::Open(path, kSettingsA);
  EXPECT_TRUE(ThrowsWith([&] { store.Plants(store.hash()); }, "is damaged"));
}

TEST(ResultsStore, PutPlantIsAtomic) {
  const std::string dir = testing::TempDir("store-atomic");
  const std::string path = MakeStore(dir, 2);
  ResultsStore store = ResultsStore::Open(path, kSettingsA);

  PlantRecord bad_status = StoreTestPlant(2, 11);
  // A value outside the enum: written as "?", which violates the CHECK of solves.
  bad_status.solves[6].status = static_cast<OcpStatus>(7);
  PlantRecord bad_verdict = StoreTestPlant(3, 11);
  bad_verdict.solves[4].replay_verdict = "plausible";  // violates the CHECK of solves
  EXPECT_TRUE(ThrowsWith(
      [&] { store.PutPlant(store.hash(), bad_verdict, StoreTestSummary(3)); }, "rejected"));
  EXPECT_FALSE(store.HasPlant(store.hash(), bad_verdict.key));
  EXPECT_TRUE(ThrowsWith(
      [&] { store.PutPlant(store.hash(), bad_status, StoreTestSummary(2)); },
      path));
  PlantRecord repeated_case = StoreTestPlant(2, 11);
  repeated_case.solves[9].wind_case = repeated_case.solves[3].wind_case;
  EXPECT_TRUE(ThrowsWith(
      [&] { store.PutPlant(store.hash(), repeated_case, StoreTestSummary(2)); },
      path));
  PlantRecord solves_of_unstable = StoreTestPlant(2, 11);
  solves_of_unstable.design_feasible = false;
  EXPECT_TRUE(ThrowsWith(
      [&] {
        store.PutPlant(store.hash(), solves_of_unstable, StoreTestSummary(2));
      },
      path));
  // Neither the plant row nor any of its solves.
  EXPECT_FALSE(store.HasPlant(store.hash(), bad_status.key));
  EXPECT_EQ(store.CountPlants(store.hash()), 2);
  EXPECT_EQ(store.CountSolves(store.hash()), 22);

  // The failed transactions left nothing open: the plant stores afterwards.
  store.PutPlant(store.hash(), StoreTestPlant(2, 11), StoreTestSummary(2));
  EXPECT_EQ(store.CountSolves(store.hash()), 33);
  fs::remove_all(dir);
}

TEST(ResultsStore, DuplicatePlantIsAnErrorThatChangesNothing) {
  const std::string dir = testing::TempDir("store-duplicate");
  const std::string path = MakeStore(dir, 3);
  ResultsStore store = ResultsStore::Open(path, kSettingsA);
  PlantRecord other = StoreTestPlant(1, 5);  // same key, other values
  EXPECT_TRUE(ThrowsWith(
      [&] { store.PutPlant(store.hash(), other, StoreTestSummary(1)); },
      "already stored"));
  const auto kept = store.FindPlant(store.hash(), other.key);
  ASSERT_TRUE(kept.has_value());
  EXPECT_TRUE(SamePlant(*kept, StoreTestPlant(1, 11)));
  EXPECT_EQ(store.CountSolves(store.hash()), 33);
  fs::remove_all(dir);
}

TEST(ResultsStore, OtherSettingsAreRejectedOrInvisible) {
  const std::string dir = testing::TempDir("store-settings");
  const std::string path = MakeStore(dir, 4);
  const std::string before = ReadBytes(path);
  std::string message;
  try {
    ResultsStore::Open(path, kSettingsB);
  } catch (const InputError& e) {
    message = e.what();
  }
  EXPECT_TRUE(OneLine(message)) << message;
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("other settings"), std::string::npos) << message;
  EXPECT_NE(message.find("ipopt"), std::string::npos) << message;
  EXPECT_EQ(ReadBytes(path), before);

  ResultsStore b =
      ResultsStore::Open(path, kSettingsB, ResultsStore::OtherSettings::kKeep);
  const std::string ha = SettingsHash(kSettingsA);
  EXPECT_EQ(b.SettingsHashes(),
            (std::vector<std::string>{std::min(ha, b.hash()),
                                      std::max(ha, b.hash())}));
  EXPECT_FALSE(b.HasPlant(b.hash(), StoreTestKey(0)));
  EXPECT_TRUE(b.Plants(b.hash()).empty());
  EXPECT_EQ(b.CountSolves(b.hash()), 0);
  b.PutPlant(b.hash(), StoreTestPlant(0, 3), StoreTestSummary(0));
  EXPECT_EQ(b.CountSolves(b.hash()), 3);
  EXPECT_EQ(b.CountSolves(ha), 44);
  EXPECT_TRUE(
      SamePlant(*b.FindPlant(ha, StoreTestKey(0)), StoreTestPlant(0, 11)));
  // A hash no Open registered cannot hold plants.
  EXPECT_TRUE(ThrowsWith(
      [&] {
        b.PutPlant("0123456789abcdef", StoreTestPlant(9, 2),
                   StoreTestSummary(9));
      },
      path));
  fs::remove_all(dir);
}

TEST(ResultsStore, StoredSettingsTextIsComparedInFull) {
  const std::string dir = testing::TempDir("store-collision");
  const std::string path = MakeStore(dir, 1);
  // As if another text had the same hash.
  RawSql(path, "UPDATE settings SET text = 'something else'");
  EXPECT_TRUE(ThrowsWith([&] { ResultsStore::Open(path, kSettingsA); },
                         path + ": settings hash"));
  fs::remove_all(dir);
}

TEST(ResultsStore, FilesThatAreNotThisStoreAreOneLineErrors) {
  const std::string dir = testing::TempDir("store-garbage");
  const std::string garbage = dir + "/garbage.sqlite";
  std::string text;
  for (int i = 0; i < 200; ++i) {
    text += "not a database, line " + std::to_string(i) + "\n";
  }
  testing::WriteFile(garbage, text);
  const std::string foreign = dir + "/foreign.sqlite";
  RawSql(foreign, "CREATE TABLE t (x); INSERT INTO t VALUES (1)");
  const std::string future = MakeStore(dir, 1);
  RawSql(future, "PRAGMA user_version = 99");
  for (const auto& [path, needle] :
       std::vector<std::pair<std::string, std::string>>{
           {garbage, "not an SQLite database"},
           {foreign, "not a fowtccd results store"},
           {future, "schema version 99"}}) {
    const std::string before = ReadBytes(path);
    std::string message;
    try {
      ResultsStore::Open(path, kSettingsA);
    } catch (const InputError& e) {
      message = e.what();
    }
    EXPECT_TRUE(OneLine(message)) << path << ": " << message;
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(needle), std::string::npos) << message;
    EXPECT_EQ(ReadBytes(path), before) << path;
  }
  fs::remove_all(dir);
}

// Read-only file, read-only folder, new store in a read-only folder.
TEST(ResultsStore, ReadOnlyFileOrFolderIsAOneLineErrorAndUntouched) {
  struct Case {
    const char* name;
    mode_t dir_mode, file_mode;
    bool existing;
  };
  for (const Case& c : {Case{"read-only file", 0777, 0444, true},
                        Case{"read-only folder", 0555, 0666, true},
                        Case{"new store, read-only folder", 0555, 0, false}}) {
    SCOPED_TRACE(c.name);
    const std::string dir = testing::TempDir("store-readonly");
    const std::string path =
        c.existing ? MakeStore(dir, 3) : dir + "/results.sqlite";
    const std::string before = c.existing ? ReadBytes(path) : "";
    if (c.existing) {
      ASSERT_EQ(chmod(path.c_str(), c.file_mode), 0);
    }
    ASSERT_EQ(chmod(dir.c_str(), c.dir_mode), 0);
    const std::string report = InChild(
        [&] {
          ResultsStore s = ResultsStore::Open(path, kSettingsA);
          s.PutPlant(s.hash(), StoreTestPlant(3, 11), StoreTestSummary(3));
        },
        /*as_nobody=*/true);
    ASSERT_EQ(chmod(dir.c_str(), 0755), 0);
    ASSERT_EQ(report.rfind("E:", 0), 0u) << report;
    const std::string message = report.substr(2);
    EXPECT_TRUE(OneLine(message)) << message;
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
    if (c.existing) {
      EXPECT_EQ(ReadBytes(path), before);
      // Refused before SQLite opened it: no read-only -wal or -shm left,
      // so once the permission is fixed the same user's run works.
      EXPECT_FALSE(fs::exists(path + "-wal"));
      EXPECT_FALSE(fs::exists(path + "-shm"));
      ASSERT_EQ(chmod(path.c_str(), 0666), 0);
      ASSERT_EQ(chmod(dir.c_str(), 0777), 0);
      const std::string fixed = InChild(
          [&] {
            ResultsStore s = ResultsStore::Open(path, kSettingsA);
            s.PutPlant(s.hash(), StoreTestPlant(3, 11), StoreTestSummary(3));
          },
          /*as_nobody=*/true);
      EXPECT_EQ(fixed, "OK") << fixed;
      ResultsStore s = ResultsStore::Open(path, kSettingsA);
      EXPECT_EQ(s.CountSolves(s.hash()), 44);
    } else {
      EXPECT_FALSE(fs::exists(path));
    }
    fs::remove_all(dir);
  }
}

TEST(ResultsStore, FullDiskOnCommitRollsBackThePlant) {
  const std::string dir = testing::TempDir("store-full");
  const std::string path = MakeStore(dir, 3);
  // A plant far larger than the file-size limit of the writer (RLIMIT_FSIZE
  // makes writes past 64 KiB fail, as on a full disk).
  PlantRecord big = StoreTestPlant(3, 400);
  big.reason = std::string(300000, 'x');
  const std::string report = InChild(
      [&] {
        ResultsStore s = ResultsStore::Open(path, kSettingsA);
        s.PutPlant(s.hash(), big, StoreTestSummary(3));
      },
      /*as_nobody=*/false, /*file_size_limit=*/64 * 1024);
  ASSERT_EQ(report.rfind("E:", 0), 0u) << report;
  const std::string message = report.substr(2);
  EXPECT_TRUE(OneLine(message)) << message;
  EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
  ResultsStore s = ResultsStore::Open(path, kSettingsA);
  EXPECT_FALSE(s.HasPlant(s.hash(), big.key));
  EXPECT_EQ(s.CountPlants(s.hash()), 3);
  EXPECT_EQ(s.CountSolves(s.hash()), 33);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(SamePlant(*s.FindPlant(s.hash(), StoreTestKey(i)),
                          StoreTestPlant(i, 11)));
  }
  fs::remove_all(dir);
}

// Starts the writer program; returns its pid and the read end of its stdout.
pid_t StartWriter(const std::string& store, int plants, int solves,
                  FILE** out) {
  int fds[2];
  if (pipe(fds) != 0) return -1;
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fds[1], STDOUT_FILENO);
    close(fds[0]);
    close(fds[1]);
    const std::string n = std::to_string(plants), m = std::to_string(solves);
    execl(FOWTCCD_STORE_WRITER_PATH, FOWTCCD_STORE_WRITER_PATH, store.c_str(),
          n.c_str(), m.c_str(), kSettingsA.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  close(fds[1]);
  *out = fdopen(fds[0], "r");
  return pid;
}

// Every stored plant is complete and exactly as written; the stored plants
// are 0..k-1 (the writer goes in order) and include every one the writer
// reported as committed. Returns k.
int CheckStore(const std::string& path, int plants, int solves,
               const std::set<int>& committed) {
  std::map<std::tuple<double, double, double, double>, int> index;
  for (int i = 0; i < plants; ++i) {
    const PlantKey k = StoreTestKey(i);
    index[{k.cs_m, k.cd_m, k.theta_max_deg, k.omega_max_radps}] = i;
  }
  ResultsStore store = ResultsStore::Open(path, kSettingsA);
  std::set<int> stored;
  int solve_rows = 0;
  for (const PlantRecord& r : store.Plants(store.hash())) {
    const auto it = index.find(
        {r.key.cs_m, r.key.cd_m, r.key.theta_max_deg, r.key.omega_max_radps});
    EXPECT_NE(it, index.end()) << "a plant the writer never wrote";
    if (it == index.end()) continue;
    EXPECT_TRUE(stored.insert(it->second).second)
        << "plant " << it->second << " twice";
    EXPECT_TRUE(SamePlant(r, StoreTestPlant(it->second, solves)))
        << "plant " << it->second;
    solve_rows += static_cast<int>(r.solves.size());
  }
  EXPECT_EQ(store.CountSolves(store.hash()), solve_rows);
  EXPECT_EQ(store.CountPlants(store.hash()), static_cast<int>(stored.size()));
  const int k = static_cast<int>(stored.size());
  EXPECT_TRUE(stored.empty() || *stored.rbegin() == k - 1)
      << "stored plants are not 0.." << k - 1;
  for (int i : committed) {
    EXPECT_TRUE(stored.count(i))
        << "plant " << i << " was committed but is lost";
  }
  return k;
}

TEST(ResultsStore, KilledWriterResumesWithoutLostOrDuplicatedPlants) {
  const std::string dir = testing::TempDir("store-kill");
  const std::string path = dir + "/results.sqlite";
  constexpr int kPlants = 600, kSolves = 11;
  // Kill once the writers have reported n commits in all, then d us later,
  // so kills land inside transactions, in commits and between them; the
  // last target leaves most of the sweep to the final run.
  const std::vector<std::pair<int, int>> kills = {
      {1, 0}, {12, 150}, {30, 900}, {55, 40}, {80, 2500}, {120, 300}};
  std::set<int> committed;
  int killed = 0;
  for (const auto& [target, delay_us] : kills) {
    FILE* out = nullptr;
    const pid_t pid = StartWriter(path, kPlants, kSolves, &out);
    ASSERT_GT(pid, 0);
    ASSERT_NE(out, nullptr);
    int i = 0;
    while (static_cast<int>(committed.size()) < target &&
           std::fscanf(out, "stored %d\n", &i) == 1) {
      EXPECT_TRUE(committed.insert(i).second) << "plant " << i << " twice";
    }
    usleep(delay_us);
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    while (std::fscanf(out, "stored %d\n", &i) == 1) {
      EXPECT_TRUE(committed.insert(i).second) << "plant " << i << " twice";
    }
    std::fclose(out);
    if (WIFSIGNALED(status)) ++killed;
    CheckStore(path, kPlants, kSolves, committed);
    if (HasFailure()) break;
  }
  EXPECT_GE(killed, 3) << "the writer was rarely killed mid-sweep";

  // A last run finishes the sweep, writing only the missing plants.
  FILE* out = nullptr;
  const pid_t pid = StartWriter(path, kPlants, kSolves, &out);
  ASSERT_GT(pid, 0);
  std::set<int> last;
  int i = 0;
  while (std::fscanf(out, "stored %d\n", &i) == 1) {
    EXPECT_FALSE(committed.count(i)) << "plant " << i << " written again";
    last.insert(i);
  }
  std::fclose(out);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_FALSE(last.empty());
  EXPECT_EQ(CheckStore(path, kPlants, kSolves, committed), kPlants);
  int expected_solves = 0;
  for (int p = 0; p < kPlants; ++p) {
    expected_solves +=
        static_cast<int>(StoreTestPlant(p, kSolves).solves.size());
  }
  ResultsStore store = ResultsStore::Open(path, kSettingsA);
  EXPECT_EQ(store.CountSolves(store.hash()), expected_solves);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fowtccd
