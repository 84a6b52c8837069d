// The outer loop's policy, shared by every driver of sweep and optimize (the
// fowtccd commands, a future one): what identifies stored results, which
// files an outer-loop folder may hold, and what a stored plant's cases earn.
//
// Settings text (docs/store-format.md): the results store keeps plants under
// the hash of
//   CanonicalSettingsText(config file) + "plant_model=direct\n"
//   + "solver_backend=B\n" + "nodes=N\n" + "results_version=V\n",
// everything that changes an inner solve; cost settings are not in it (the
// LCOE is recomputed from the stored powers). V = kResultsVersion.
//
// Earnings: a case whose inner solve is not optimal (infeasible or failed)
// earns nothing, CaseResult{mean wind, 0 W, false}; an optimal one its mean
// generator power in W.
#ifndef FOWTCCD_CORE_OUTER_OUTER_LOOP_POLICY_H_
#define FOWTCCD_CORE_OUTER_OUTER_LOOP_POLICY_H_

#include <optional>
#include <string>
#include <vector>

#include "core/config/study_config.h"
#include "core/economics/aep.h"
#include "core/economics/lcoe.h"
#include "core/outer/plant_record.h"
#include "core/outer/results_store.h"
#include "core/util/folder_lock.h"

namespace fowtccd {

// Bump when a code change alters stored results (solves or records): the
// store then keeps the old plants invisible instead of reusing them.
constexpr int kResultsVersion = 2;  // 2: solves keep their replay and power ceiling

// The settings text above for the config loaded from `config_path`.
std::string OuterLoopSettingsText(const std::string& config_path, const StudyConfig& config);

// Whether `name` is a file of sweep or optimize: results.sqlite and its
// journals, lcoe.csv, history.csv, summary.json, surrogate_map.csv,
// stored_plants.csv, their temporaries (".NAME.tmp", ".NAME.tmp-XXXXXX"),
// the folder's lock (.fowtccd.lock) and plots (*.png).
bool IsOuterLoopFile(const std::string& name);

// Creates `dir` or checks that it holds only outer-loop files (InputError
// "DIR holds NAME, not a file of sweep or optimize ..." otherwise), then
// takes the folder's lock (one writer per folder: a second run gets an
// InputError naming the folder and the holder's pid) and removes the
// temporaries a killed run left. The caller holds the lock while it writes.
[[nodiscard]] FolderLock PrepareOuterLoopFolder(const std::string& dir);

// The AEP's inputs from a stored plant (the earnings rule above), in case
// order.
std::vector<CaseResult> CaseResults(const PlantRecord& record);

// The store's summary row of an evaluated plant: its AEP, capital cost and
// LCOE, or LCOE +infinity for a design without economics (infeasible).
PlantSummary StoredSummary(const std::optional<PlantEconomics>& economics);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_OUTER_OUTER_LOOP_POLICY_H_
