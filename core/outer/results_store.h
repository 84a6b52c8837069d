// The outer loop's results store: one SQLite file in the output folder that
// keeps every finished plant evaluation, so a sweep killed at any moment
// resumes where it stopped (docs/store-format.md has the schema).
//
// Key. A plant is stored under (settings hash h, PlantKey). h =
// SettingsHash(S) of the canonical settings text S the caller builds from
// everything that affects an inner solve (config values, solver backend,
// result-format version); the store keeps S itself in the `settings` table
// and compares it in full, so a hash collision cannot mix results. Cost
// settings are not part of S: economics are recomputed from stored solves.
// PlantKey members compare exactly as stored doubles (SQLite REAL is the
// IEEE double bound, so a value round-trips bit for bit, except -0.0, which
// reads back as 0.0): the sweep must generate its grid values the same way
// on every run, as it does from the config.
//
// Writing. One process writes (the main thread; under MPI rank 0). Each
// PutPlant is one transaction holding the plant row and all of its solve
// rows, so a plant is either stored complete or not at all. The file is in
// WAL mode with synchronous=FULL: a committed plant survives kill -9 (it
// would under NORMAL too) and also a power loss or OS crash, at the price
// of one fsync per plant (~4 ms here, against ~3 s for a plant's solves).
// WAL needs every process on one host (no NFS between writer and readers).
//
// Errors (InputError, one line, naming the file): a file that is not an
// SQLite database or not a fowtccd store, an unknown schema version, other
// settings when the caller rejects them, a read-only file or folder, a full
// disk or I/O error. A failing PutPlant is rolled back: the store holds what
// it held before.
#ifndef FOWTCCD_CORE_OUTER_RESULTS_STORE_H_
#define FOWTCCD_CORE_OUTER_RESULTS_STORE_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/outer/plant_record.h"

struct sqlite3;

namespace fowtccd {

// FNV-1a 64 of `canonical_text` as 16 lower-case hex digits:
//   h_0 = 0xcbf29ce484222325,  h_{i+1} = (h_i XOR byte_i) * 0x100000001b3
// (mod 2^64). Among a few thousand texts a collision has probability
// ~ n^2 / 2^65 < 1e-12; the store compares the full text as well.
std::string SettingsHash(const std::string& canonical_text);

// Economics of a plant under the cost settings of the run that stored it,
// kept beside the plant for inspection; a recompute with other cost
// settings reads the solves instead.
struct PlantSummary {
  double aep_MWh = 0;     // net annual energy production
  double capex_per_kW = 0;  // capital cost C_F [$/kW]
  double lcoe_per_MWh = 0;    // +infinity when no case is feasible
  int infeasible_cases = 0;   // cases whose solve was not optimal
};

class ResultsStore {
 public:
  // What Open does when the file already holds results of other settings.
  enum class OtherSettings {
    kReject,  // InputError naming the file and where the settings differ
    kKeep,    // keep them; they stay invisible under this run's hash
  };

  // Creates `path` (its folder must exist) or opens an existing store for
  // writing, and registers `canonical_settings` under its hash.
  static ResultsStore Open(const std::string& path,
                           const std::string& canonical_settings,
                           OtherSettings other = OtherSettings::kReject);

  ResultsStore(ResultsStore&& other) noexcept;
  ResultsStore& operator=(ResultsStore&& other) noexcept;
  ResultsStore(const ResultsStore&) = delete;
  ResultsStore& operator=(const ResultsStore&) = delete;
  ~ResultsStore();

  const std::string& path() const { return path_; }
  // SettingsHash of the settings given to Open.
  const std::string& hash() const { return hash_; }

  bool HasPlant(const std::string& hash, const PlantKey& key) const;
  // The plant with its solves in wind-case order, if stored.
  std::optional<PlantRecord> FindPlant(const std::string& hash,
                                       const PlantKey& key) const;
  std::optional<PlantSummary> FindSummary(const std::string& hash,
                                          const PlantKey& key) const;

  // Stores the plant row and all its solve rows in one transaction. `hash`
  // must be registered (the Open settings, or kept ones). A plant already
  // stored under (hash, key) is an InputError ("already stored": a second
  // writer on the same store, or a sweep that did not check HasPlant) and
  // changes nothing; so does a record the schema rejects (a status other
  // than optimal/infeasible/failed, a repeated or non-positive wind case,
  // solves of an infeasible design).
  void PutPlant(const std::string& hash, const PlantRecord& record,
                const PlantSummary& summary);

  // Every plant of `hash`, ordered by (cs, cd, theta_max, omega_max).
  std::vector<PlantRecord> Plants(const std::string& hash) const;
  int CountPlants(const std::string& hash) const;
  int CountSolves(const std::string& hash) const;

  // The hashes of every settings text in the store, sorted.
  std::vector<std::string> SettingsHashes() const;

 private:
  ResultsStore(std::string path, sqlite3* db, std::string hash);

  std::string path_;
  sqlite3* db_ = nullptr;
  std::string hash_;
};

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_OUTER_RESULTS_STORE_H_
