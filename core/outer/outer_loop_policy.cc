#include "core/outer/outer_loop_policy.h"

#include <filesystem>
#include <limits>
#include <system_error>

#include "core/config/canonical_settings.h"
#include "core/outer/plant_evaluation.h"
#include "core/util/error.h"
#include "core/util/folder_lock.h"

namespace fowtccd {

std::string OuterLoopSettingsText(const std::string& config_path, const StudyConfig& config) {
  return CanonicalSettingsText(config_path) + "plant_model=" +
         PlantModelName(PlantModel::kDirect) +
         "\nsolver_backend=" + config.solver.backend +
         "\nnodes=" + std::to_string(config.solver.nodes) +
         "\nresults_version=" + std::to_string(kResultsVersion) + "\n";
}

bool IsOuterLoopFile(const std::string& name) {
  const auto ends = [&](const std::string& s) {
    return name.size() >= s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0;
  };
  for (const char* own : {"results.sqlite", "results.sqlite-wal", "results.sqlite-shm",
                          "results.sqlite-journal", "lcoe.csv", "history.csv", "summary.json",
                          "surrogate_map.csv", "stored_plants.csv"}) {
    const std::string tmp = "." + std::string(own) + ".tmp";
    if (name == own || name == tmp) return true;
    // ReplaceFileDurably's temporaries: ".NAME.tmp-XXXXXX".
    if (name.size() == tmp.size() + 7 && name.compare(0, tmp.size() + 1, tmp + "-") == 0) {
      return true;
    }
  }
  if (name == FolderLock::kFileName) return true;
  return ends(".png") || name.find(".png.tmp") != std::string::npos;  // the plot scripts
}

FolderLock PrepareOuterLoopFolder(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      if (!IsOuterLoopFile(name)) {
        throw InputError(dir + " holds " + name +
                         ", not a file of sweep or optimize (results.sqlite, "
                         "lcoe.csv, history.csv, summary.json, plots): use a new "
                         "folder or one of theirs");
      }
    }
  } else {
    fs::create_directories(dir, ec);
    if (ec) throw InputError(dir + ": cannot create: " + ec.message());
  }
  FolderLock lock = FolderLock::Acquire(dir);
  // Temporaries of a killed run (".NAME.tmp-XXXXXX", ".NAME.tmp"): nobody
  // else writes here while the lock is held.
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 1 && name[0] == '.' && name.find(".tmp") != std::string::npos &&
        IsOuterLoopFile(name)) {
      fs::remove(e.path(), ec);
    }
  }
  return lock;
}

std::vector<CaseResult> CaseResults(const PlantRecord& record) {
  std::vector<CaseResult> cases;
  for (const SolveRecord& r : record.solves) {
    const bool ok = r.status == OcpStatus::kOptimal;
    cases.push_back({r.wind_mean_mps, ok ? r.avg_power_W : 0.0, ok});
  }
  return cases;
}

PlantSummary StoredSummary(const std::optional<PlantEconomics>& economics) {
  PlantSummary s;
  if (!economics) {
    s.lcoe_per_MWh = std::numeric_limits<double>::infinity();
    return s;
  }
  return {economics->aep_MWh, economics->capex_per_kW, economics->lcoe_per_MWh,
          economics->infeasible_cases};
}

}  // namespace fowtccd
