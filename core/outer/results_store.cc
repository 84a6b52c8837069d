#include "core/outer/results_store.h"

#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/util/error.h"
#include "core/util/text.h"

namespace fowtccd {
namespace {

// PRAGMA application_id of a fowtccd store ("FOWT") and the schema version
// in PRAGMA user_version this code reads and writes.
constexpr int kApplicationId = 0x464F5754;
constexpr int kSchemaVersion = 3;
// The previous version, migrated on open (it lacks plants.digest).
constexpr int kMigratableVersion = 2;
constexpr int kBusyTimeoutMs = 5000;

// docs/store-format.md quotes this schema; keep the two in step.
constexpr const char* kSchema = R"sql(
CREATE TABLE settings (
  hash TEXT PRIMARY KEY NOT NULL CHECK (length(hash) = 16),
  text TEXT NOT NULL
) STRICT;
CREATE TABLE plants (
  id INTEGER PRIMARY KEY,
  settings_hash TEXT NOT NULL REFERENCES settings(hash),
  cs_m REAL NOT NULL,
  cd_m REAL NOT NULL,
  theta_max_deg REAL NOT NULL,
  omega_max_radps REAL NOT NULL,
  design_feasible INTEGER NOT NULL CHECK (design_feasible IN (0, 1)),
  reason TEXT NOT NULL,
  n_solves INTEGER NOT NULL CHECK (n_solves >= 0),
  elapsed_s REAL,
  aep_MWh REAL,
  capex_per_kW REAL,
  lcoe_per_MWh REAL,
  infeasible_cases INTEGER NOT NULL CHECK (infeasible_cases >= 0),
  digest TEXT CHECK (length(digest) = 16),
  UNIQUE (settings_hash, cs_m, cd_m, theta_max_deg, omega_max_radps),
  CHECK (design_feasible = 1 OR n_solves = 0)
) STRICT;
CREATE TABLE solves (
  plant_id INTEGER NOT NULL REFERENCES plants(id) ON DELETE CASCADE,
  wind_case INTEGER NOT NULL CHECK (wind_case >= 1),
  wind_mean_mps REAL NOT NULL,
  status TEXT NOT NULL CHECK (status IN ('optimal', 'infeasible', 'failed')),
  avg_power_W REAL,
  objective REAL,
  iterations INTEGER NOT NULL CHECK (iterations >= 0),
  solve_time_s REAL,
  replay_verdict TEXT NOT NULL CHECK (replay_verdict IN
      ('none', 'consistent', 'drifted', 'stalled', 'diverged')),
  replay_avg_power_W REAL,
  power_ceiling_W REAL,
  PRIMARY KEY (plant_id, wind_case)
) STRICT, WITHOUT ROWID;
CREATE VIEW solve_rows AS
  SELECT p.settings_hash, p.cs_m, p.cd_m, p.theta_max_deg, p.omega_max_radps,
         s.wind_case, s.wind_mean_mps, s.status, s.avg_power_W, s.objective,
         s.iterations, s.solve_time_s, s.replay_verdict, s.replay_avg_power_W,
         s.power_ceiling_W
  FROM solves AS s JOIN plants AS p ON p.id = s.plant_id;
)sql";

constexpr const char* kPlantColumns =
    "id, cs_m, cd_m, theta_max_deg, omega_max_radps, design_feasible, "
    "reason, elapsed_s, n_solves, aep_MWh, capex_per_kW, lcoe_per_MWh, "
    "infeasible_cases, digest";
constexpr const char* kKeyMatch =
    "settings_hash = ?1 AND cs_m = ?2 AND cd_m = ?3 AND theta_max_deg = ?4 "
    "AND omega_max_radps = ?5";

// What an SQLite result code means for the user, in a few words.
std::string Meaning(int code) {
  switch (code & 0xff) {
    case SQLITE_NOTADB:
      return "not an SQLite database";
    case SQLITE_CORRUPT:
      return "the database file is corrupt";
    case SQLITE_FULL:
      return "the disk or the database is full";
    case SQLITE_IOERR:
      return "I/O error";
    case SQLITE_CANTOPEN:
      return "cannot open or create it (no such folder, or a read-only "
             "file or folder?)";
    case SQLITE_READONLY:
    case SQLITE_PERM:
      return "cannot write it (read-only file or folder?)";
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      return "locked by another process (a store has one writer)";
    case SQLITE_CONSTRAINT:
      return "record rejected by the schema";
    default:
      return "SQLite error";
  }
}

// The plant key for messages.
std::string KeyText(const PlantKey& k) {
  return "plant (cs=" + Num(k.cs_m) + " m, cd=" + Num(k.cd_m) +
         " m, theta_max=" + Num(k.theta_max_deg) +
         " deg, omega_max=" + Num(k.omega_max_radps) + " rad/s)";
}

// The digest of a plant as stored (plants.digest): FNV-1a 64 of a canonical
// text of its key, row, summary and every solve row in case order, numbers
// as %.17g (NaN, which the store keeps as NULL, as "nan"; -0.0, which it
// reads back as 0.0, as "0"). Reading recomputes it: a row deleted, added or
// changed in place since the plant was stored (a damaged file whose pages
// SQLite's own checks still accept) no longer matches.
std::string PlantDigest(const PlantRecord& r, const PlantSummary& m) {
  std::string t;
  char b[32];
  auto num = [&](double v) {
    if (std::isnan(v)) {
      t += "nan";
    } else if (v == 0) {
      t += "0";
    } else {
      std::snprintf(b, sizeof(b), "%.17g", v);
      t += b;
    }
    t += ';';
  };
  auto text = [&](const std::string& v) { t += std::to_string(v.size()) + ":" + v + ";"; };
  num(r.key.cs_m);
  num(r.key.cd_m);
  num(r.key.theta_max_deg);
  num(r.key.omega_max_radps);
  t += r.design_feasible ? "1;" : "0;";
  text(r.reason);
  num(r.elapsed_s);
  t += std::to_string(r.solves.size()) + ";";
  num(m.aep_MWh);
  num(m.capex_per_kW);
  num(m.lcoe_per_MWh);
  t += std::to_string(m.infeasible_cases) + ";";
  for (const SolveRecord& v : r.solves) {
    t += std::to_string(v.wind_case) + ";";
    num(v.wind_mean_mps);
    text(OcpStatusName(v.status));
    num(v.avg_power_W);
    num(v.objective);
    t += std::to_string(v.iterations) + ";";
    num(v.solve_time_s);
    text(v.replay_verdict);
    num(v.replay_avg_power_W);
    num(v.power_ceiling_W);
  }
  return Fnv1a64Hex(t);
}

// A short, one-line excerpt of `text` around position `at`.
std::string Excerpt(const std::string& text, size_t at) {
  const size_t begin = at > 24 ? at - 24 : 0;
  std::string out = text.substr(begin, 48);
  for (char& c : out) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  }
  return (begin > 0 ? "..." : "") + out +
         (begin + 48 < text.size() ? "..." : "");
}

// One prepared statement; finalized on destruction.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql, const std::string& path)
      : db_(db), path_(path) {
    const int rc = sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr);
    if (rc != SQLITE_OK) Throw(rc, "reading the store");
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& Text(int i, const std::string& v) {
    Check(sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()),
                            SQLITE_TRANSIENT));
    return *this;
  }
  Statement& Int(int i, long long v) {
    Check(sqlite3_bind_int64(stmt_, i, v));
    return *this;
  }
  // NaN as NULL (SQLite would turn it into NULL anyway).
  Statement& Real(int i, double v) {
    Check(std::isnan(v) ? sqlite3_bind_null(stmt_, i)
                        : sqlite3_bind_double(stmt_, i, v));
    return *this;
  }
  Statement& Key(const std::string& hash, const PlantKey& k) {
    return Text(1, hash)
        .Real(2, k.cs_m)
        .Real(3, k.cd_m)
        .Real(4, k.theta_max_deg)
        .Real(5, k.omega_max_radps);
  }

  // True while there is a row; throws on error, naming `doing`.
  bool Step(const std::string& doing) {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    Throw(rc, doing);
  }
  // Runs a statement that returns no rows.
  void Run(const std::string& doing) { Step(doing); }
  // One step; the SQLite result code (extended).
  int TryStep() { return sqlite3_step(stmt_); }
  // Ready to run again with new values.
  void Reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }

  long long ColumnInt(int i) const { return sqlite3_column_int64(stmt_, i); }
  double ColumnReal(int i) const {
    return sqlite3_column_type(stmt_, i) == SQLITE_NULL
               ? std::numeric_limits<double>::quiet_NaN()
               : sqlite3_column_double(stmt_, i);
  }
  std::string ColumnText(int i) const {
    const auto* p =
        reinterpret_cast<const char*>(sqlite3_column_text(stmt_, i));
    return p ? std::string(p, sqlite3_column_bytes(stmt_, i)) : "";
  }

  [[noreturn]] void Throw(int rc, const std::string& doing) const {
    throw InputError(path_ + ": " + doing + ": " + Meaning(rc) + " (" +
                     sqlite3_errmsg(db_) + ")");
  }

 private:
  void Check(int rc) {
    if (rc != SQLITE_OK) Throw(rc, "binding a value");
  }

  sqlite3* db_;
  const std::string& path_;
  sqlite3_stmt* stmt_ = nullptr;
};

// Runs `sql` (no rows expected); throws InputError naming `doing`.
void Exec(sqlite3* db, const std::string& path, const char* sql,
          const std::string& doing) {
  const int rc = sqlite3_exec(db, sql, nullptr, nullptr, nullptr);
  if (rc != SQLITE_OK) {
    throw InputError(path + ": " + doing + ": " + Meaning(rc) + " (" +
                     sqlite3_errmsg(db) + ")");
  }
}

long long QueryInt(sqlite3* db, const std::string& path, const char* sql,
                   const std::string& doing) {
  Statement s(db, sql, path);
  return s.Step(doing) ? s.ColumnInt(0) : 0;
}

// Rolls back the open transaction, if any, and keeps the error in flight.
void RollBack(sqlite3* db) {
  if (!sqlite3_get_autocommit(db)) {
    sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
  }
}

// Closes `db` unless released; for the steps of Open.
struct Handle {
  sqlite3* db = nullptr;
  ~Handle() {
    if (db) sqlite3_close_v2(db);
  }
  sqlite3* Release() { return std::exchange(db, nullptr); }
};

// Checks `text` against the settings already in the store and registers it.
void RegisterSettings(sqlite3* db, const std::string& path,
                      const std::string& hash, const std::string& text,
                      ResultsStore::OtherSettings other) {
  Statement q(db, "SELECT hash, text FROM settings ORDER BY hash", path);
  bool present = false;
  while (q.Step("reading the settings")) {
    const std::string h = q.ColumnText(0);
    const std::string t = q.ColumnText(1);
    if (h == hash) {
      if (t != text) {
        throw InputError(path + ": settings hash " + hash +
                         " collides with other settings text; use another "
                         "output folder");
      }
      present = true;
    } else if (other == ResultsStore::OtherSettings::kReject) {
      size_t at = 0;
      while (at < t.size() && at < text.size() && t[at] == text[at]) ++at;
      throw InputError(path + ": holds results of other settings (hash " + h +
                       ", stored '" + Excerpt(t, at) +
                       "' where this run has '" + Excerpt(text, at) +
                       "'); use another output folder or remove the file");
    }
  }
  if (!present) {
    Statement ins(db, "INSERT INTO settings (hash, text) VALUES (?1, ?2)",
                  path);
    ins.Text(1, hash).Text(2, text).Run("registering the settings");
  }
}

}  // namespace

std::string SettingsHash(const std::string& canonical_text) {
  return Fnv1a64Hex(canonical_text);
}

namespace {

// A plant as stored: its record and the summary of the run that stored it.
struct StoredPlant {
  PlantRecord record;
  PlantSummary summary;
};

// The plant row at the statement's current row (columns kPlantColumns) and
// its solves. With `verify`, its rows must be what was stored: as many
// solves as n_solves, in case order 1..n, and the digest of the whole
// (PlantDigest) equal to the stored one; else an InputError naming the
// design and how to remove it so that it is evaluated again.
StoredPlant ReadPlant(sqlite3* db, const std::string& path, const Statement& row,
                      bool verify = true) {
  StoredPlant out;
  PlantRecord& r = out.record;
  const long long id = row.ColumnInt(0);
  r.key.cs_m = row.ColumnReal(1);
  r.key.cd_m = row.ColumnReal(2);
  r.key.theta_max_deg = row.ColumnReal(3);
  r.key.omega_max_radps = row.ColumnReal(4);
  r.design_feasible = row.ColumnInt(5) != 0;
  r.reason = row.ColumnText(6);
  r.elapsed_s = row.ColumnReal(7);
  const long long n_solves = row.ColumnInt(8);
  out.summary.aep_MWh = row.ColumnReal(9);
  out.summary.capex_per_kW = row.ColumnReal(10);
  out.summary.lcoe_per_MWh = row.ColumnReal(11);
  out.summary.infeasible_cases = static_cast<int>(row.ColumnInt(12));
  const std::string digest = row.ColumnText(13);
  auto damaged = [&](const std::string& why) {
    return InputError(path + ": " + KeyText(r.key) + " is damaged (" + why +
                      "); remove it to have it evaluated again: sqlite3 " + path +
                      " 'PRAGMA foreign_keys = ON; DELETE FROM plants WHERE id = " +
                      std::to_string(id) + "'");
  };
  Statement s(db,
              "SELECT wind_case, wind_mean_mps, status, avg_power_W, "
              "objective, iterations, solve_time_s, replay_verdict, "
              "replay_avg_power_W, power_ceiling_W FROM solves "
              "WHERE plant_id = ?1 ORDER BY wind_case",
              path);
  s.Int(1, id);
  while (s.Step("reading the solves")) {
    SolveRecord v;
    v.wind_case = static_cast<int>(s.ColumnInt(0));
    v.wind_mean_mps = s.ColumnReal(1);
    const std::string status = s.ColumnText(2);
    const std::optional<OcpStatus> parsed = OcpStatusFromName(status);
    if (!parsed) throw damaged("a solve's status is '" + status + "'");
    v.status = *parsed;
    v.avg_power_W = s.ColumnReal(3);
    v.objective = s.ColumnReal(4);
    v.iterations = static_cast<int>(s.ColumnInt(5));
    v.solve_time_s = s.ColumnReal(6);
    v.replay_verdict = s.ColumnText(7);
    v.replay_avg_power_W = s.ColumnReal(8);
    v.power_ceiling_W = s.ColumnReal(9);
    r.solves.push_back(std::move(v));
  }
  if (!verify) return out;
  if (static_cast<long long>(r.solves.size()) != n_solves) {
    throw damaged("it holds " + std::to_string(r.solves.size()) + " of its " +
                  std::to_string(n_solves) + " solves");
  }
  for (size_t i = 0; i < r.solves.size(); ++i) {
    if (r.solves[i].wind_case != static_cast<int>(i + 1)) {
      throw damaged("its solves are not wind cases 1.." + std::to_string(n_solves));
    }
  }
  if (digest != PlantDigest(r, out.summary)) {
    throw damaged("its rows do not match the digest stored with them");
  }
  return out;
}

// Store version 2 -> 3: renames aep_net_MWh and capital_per_kw to aep_MWh and
// capex_per_kW and adds plants.digest, computed from the rows as they
// are (the file has passed SQLite's quick check; what version 2 stored
// cannot be verified further). In the caller's transaction.
void MigrateAddDigest(sqlite3* db, const std::string& path) {
  // Version 3 also names the economics columns as every output file does.
  Exec(db, path,
       "ALTER TABLE plants RENAME COLUMN aep_net_MWh TO aep_MWh; "
       "ALTER TABLE plants RENAME COLUMN capital_per_kw TO capex_per_kW",
       "renaming the economics columns");
  Exec(db, path, "ALTER TABLE plants ADD COLUMN digest TEXT CHECK (length(digest) = 16)",
       "adding the plant digests");
  std::vector<std::pair<long long, std::string>> digests;
  {
    Statement q(db, std::string("SELECT ") + kPlantColumns + " FROM plants", path);
    while (q.Step("reading the plants")) {
      const StoredPlant p = ReadPlant(db, path, q, false);
      digests.emplace_back(q.ColumnInt(0), PlantDigest(p.record, p.summary));
    }
  }
  Statement u(db, "UPDATE plants SET digest = ?2 WHERE id = ?1", path);
  for (const auto& [id, d] : digests) {
    u.Reset();
    u.Int(1, id).Text(2, d).Run("adding the plant digests");
  }
  Exec(db, path, ("PRAGMA user_version = " + std::to_string(kSchemaVersion)).c_str(),
       "adding the plant digests");
}

// SQLite's quick check of the whole file ("ok", or what is wrong).
void QuickCheck(sqlite3* db, const std::string& path) {
  Statement q(db, "PRAGMA quick_check(1)", path);
  const std::string result = q.Step("checking the store") ? q.ColumnText(0) : "";
  if (result != "ok") {
    throw InputError(path + ": the results store is damaged (SQLite quick_check: " + result +
                     "); move it away to start a new one");
  }
}

}  // namespace

ResultsStore ResultsStore::Open(const std::string& path,
                                const std::string& canonical_settings,
                                OtherSettings other) {
  // An existing empty file is not a new store: SQLite would take it as an
  // empty database and fowtccd would start over, silently, on a store that
  // was truncated.
  {
    std::error_code ec;
    if (std::filesystem::exists(path, ec) && std::filesystem::file_size(path, ec) == 0 && !ec) {
      throw InputError(path + ": an empty file (0 bytes), not a results store; remove it to "
                              "start a new one");
    }
    // A read-only store is refused before SQLite opens it: opened, it would
    // leave -wal and -shm files as read-only as the store, and the next run
    // would fail on them after the user fixed the store's permission.
    if (std::filesystem::exists(path, ec) && ::access(path.c_str(), W_OK) != 0) {
      throw InputError(path + ": cannot write the results store (read-only file or folder)");
    }
    // Such files left by an earlier run: the shared-memory index is rebuilt
    // from the log, and an empty log holds nothing; the caller holds the
    // folder's lock, so no other run has them open. A log with content is
    // not touched.
    for (const char* suffix : {"-shm", "-wal"}) {
      const std::string side = path + suffix;
      if (!std::filesystem::exists(side, ec) || ::access(side.c_str(), W_OK) == 0) continue;
      const bool empty_log = std::string(suffix) == "-wal" && std::filesystem::file_size(side, ec) == 0;
      if (std::string(suffix) == "-shm" || empty_log) {
        std::filesystem::remove(side, ec);
      } else {
        throw InputError(side + ": read-only and not empty; make it writable (it holds results "
                                "not yet in " + path + ")");
      }
    }
  }
  Handle h;
  const int rc = sqlite3_open_v2(
      path.c_str(), &h.db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  if (rc != SQLITE_OK) {
    const std::string why = h.db ? sqlite3_errmsg(h.db) : "out of memory";
    throw InputError(path + ": cannot open the results store: " + Meaning(rc) +
                     " (" + why + ")");
  }
  sqlite3* db = h.db;
  sqlite3_extended_result_codes(db, 1);
  sqlite3_busy_timeout(db, kBusyTimeoutMs);

  // Identify the file before changing anything in it.
  const long long tables = QueryInt(
      db, path, "SELECT count(*) FROM sqlite_schema", "reading the store");
  const long long app_id =
      QueryInt(db, path, "PRAGMA application_id", "reading the store");
  const long long version =
      QueryInt(db, path, "PRAGMA user_version", "reading the store");
  const bool fresh = tables == 0 && app_id == 0 && version == 0;
  if (!fresh && app_id != kApplicationId) {
    throw InputError(path +
                     ": an SQLite database, but not a fowtccd "
                     "results store (application_id " +
                     std::to_string(app_id) + ")");
  }
  if (!fresh && version != kSchemaVersion && version != kMigratableVersion) {
    throw InputError(path + ": results store of schema version " +
                     std::to_string(version) + "; this fowtccd reads version " +
                     std::to_string(kSchemaVersion));
  }
  if (sqlite3_db_readonly(db, "main") == 1) {
    throw InputError(path +
                     ": cannot write the results store (read-only "
                     "file or folder)");
  }

  {
    Statement wal(db, "PRAGMA journal_mode = WAL", path);
    const std::string mode =
        wal.Step("switching to WAL") ? wal.ColumnText(0) : "";
    if (mode != "wal") {
      throw InputError(path +
                       ": cannot put the results store in WAL mode "
                       "(journal mode stays '" +
                       mode + "')");
    }
  }
  Exec(db, path, "PRAGMA synchronous = FULL", "setting synchronous");
  Exec(db, path, "PRAGMA foreign_keys = ON", "enabling foreign keys");
  if (!fresh) QuickCheck(db, path);

  const std::string hash = SettingsHash(canonical_settings);
  Exec(db, path, "BEGIN IMMEDIATE", "opening the store for writing");
  try {
    // Another process may have created the schema since the check above.
    const long long now = QueryInt(db, path, "PRAGMA user_version", "reading the store");
    if (now == kMigratableVersion) MigrateAddDigest(db, path);
    if (now == 0) {
      Exec(db, path, kSchema, "creating the store");
      Exec(db, path,
           ("PRAGMA application_id = " + std::to_string(kApplicationId) +
            "; PRAGMA user_version = " + std::to_string(kSchemaVersion))
               .c_str(),
           "creating the store");
    }
    RegisterSettings(db, path, hash, canonical_settings, other);
    Exec(db, path, "COMMIT", "registering the settings");
  } catch (...) {
    RollBack(db);
    throw;
  }
  return ResultsStore(path, h.Release(), hash);
}

ResultsStore::ResultsStore(std::string path, sqlite3* db, std::string hash)
    : path_(std::move(path)), db_(db), hash_(std::move(hash)) {}

ResultsStore::ResultsStore(ResultsStore&& other) noexcept
    : path_(std::move(other.path_)),
      db_(std::exchange(other.db_, nullptr)),
      hash_(std::move(other.hash_)) {}

ResultsStore& ResultsStore::operator=(ResultsStore&& other) noexcept {
  if (this != &other) {
    if (db_) sqlite3_close_v2(db_);
    path_ = std::move(other.path_);
    db_ = std::exchange(other.db_, nullptr);
    hash_ = std::move(other.hash_);
  }
  return *this;
}

ResultsStore::~ResultsStore() {
  if (db_) sqlite3_close_v2(db_);
}

bool ResultsStore::HasPlant(const std::string& hash,
                            const PlantKey& key) const {
  Statement s(db_, std::string("SELECT 1 FROM plants WHERE ") + kKeyMatch,
              path_);
  return s.Key(hash, key).Step("reading a plant");
}

std::optional<PlantRecord> ResultsStore::FindPlant(const std::string& hash,
                                                   const PlantKey& key) const {
  Statement s(db_,
              std::string("SELECT ") + kPlantColumns + " FROM plants WHERE " +
                  kKeyMatch,
              path_);
  if (!s.Key(hash, key).Step("reading a plant")) return std::nullopt;
  return ReadPlant(db_, path_, s).record;
}

std::optional<PlantSummary> ResultsStore::FindSummary(
    const std::string& hash, const PlantKey& key) const {
  Statement s(db_,
              std::string("SELECT ") + kPlantColumns + " FROM plants WHERE " +
                  kKeyMatch,
              path_);
  if (!s.Key(hash, key).Step("reading a plant")) return std::nullopt;
  return ReadPlant(db_, path_, s).summary;
}

void ResultsStore::PutPlant(const std::string& hash, const PlantRecord& record,
                            const PlantSummary& summary) {
  const std::string what = "storing " + KeyText(record.key);
  Exec(db_, path_, "BEGIN IMMEDIATE", what);
  try {
    Statement p(db_,
                "INSERT INTO plants (settings_hash, cs_m, cd_m, theta_max_deg, "
                "omega_max_radps, design_feasible, reason, n_solves, "
                "elapsed_s, aep_MWh, capex_per_kW, lcoe_per_MWh, "
                "infeasible_cases, digest) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, "
                "?9, ?10, ?11, ?12, ?13, ?14)",
                path_);
    p.Key(hash, record.key)
        .Int(6, record.design_feasible ? 1 : 0)
        .Text(7, record.reason)
        .Int(8, static_cast<long long>(record.solves.size()))
        .Real(9, record.elapsed_s)
        .Real(10, summary.aep_MWh)
        .Real(11, summary.capex_per_kW)
        .Real(12, summary.lcoe_per_MWh)
        .Int(13, summary.infeasible_cases)
        .Text(14, PlantDigest(record, summary));
    const int rc = p.TryStep();
    if (rc == SQLITE_CONSTRAINT_UNIQUE) {
      throw InputError(path_ + ": " + what +
                       ": already stored under settings " + hash +
                       " (a second writer on this store?)");
    }
    if (rc != SQLITE_DONE) p.Throw(rc, what);
    const long long id = sqlite3_last_insert_rowid(db_);
    Statement s(db_,
                "INSERT INTO solves (plant_id, wind_case, wind_mean_mps, "
                "status, avg_power_W, objective, iterations, solve_time_s, "
                "replay_verdict, replay_avg_power_W, power_ceiling_W) "
                "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)",
                path_);
    for (const SolveRecord& v : record.solves) {
      s.Reset();
      s.Int(1, id)
          .Int(2, v.wind_case)
          .Real(3, v.wind_mean_mps)
          .Text(4, OcpStatusName(v.status))
          .Real(5, v.avg_power_W)
          .Real(6, v.objective)
          .Int(7, v.iterations)
          .Real(8, v.solve_time_s)
          .Text(9, v.replay_verdict)
          .Real(10, v.replay_avg_power_W)
          .Real(11, v.power_ceiling_W);
      s.Run(what + ", wind case " + std::to_string(v.wind_case));
    }
    Exec(db_, path_, "COMMIT", what);
  } catch (...) {
    RollBack(db_);
    throw;
  }
}

std::vector<PlantRecord> ResultsStore::Plants(const std::string& hash) const {
  Statement s(db_,
              std::string("SELECT ") + kPlantColumns +
                  " FROM plants WHERE settings_hash = ?1 ORDER BY cs_m, cd_m, "
                  "theta_max_deg, omega_max_radps",
              path_);
  s.Text(1, hash);
  std::vector<PlantRecord> out;
  while (s.Step("reading the plants")) out.push_back(ReadPlant(db_, path_, s).record);
  return out;
}

int ResultsStore::CountPlants(const std::string& hash) const {
  Statement s(db_, "SELECT count(*) FROM plants WHERE settings_hash = ?1",
              path_);
  return s.Text(1, hash).Step("counting plants")
             ? static_cast<int>(s.ColumnInt(0))
             : 0;
}

int ResultsStore::CountSolves(const std::string& hash) const {
  Statement s(db_,
              "SELECT count(*) FROM solves JOIN plants ON plants.id = "
              "solves.plant_id WHERE plants.settings_hash = ?1",
              path_);
  return s.Text(1, hash).Step("counting solves")
             ? static_cast<int>(s.ColumnInt(0))
             : 0;
}

std::vector<std::string> ResultsStore::SettingsHashes() const {
  Statement s(db_, "SELECT hash FROM settings ORDER BY hash", path_);
  std::vector<std::string> out;
  while (s.Step("reading the settings")) out.push_back(s.ColumnText(0));
  return out;
}

}  // namespace fowtccd
