// The linear-model database: linear models of every plant design of a grid at
// every linearization wind speed, and its file format.
//
// File: one JSON document (docs/database-format.md), chosen because Python
// (json), MATLAB (jsondecode) and every other environment read it without a
// library, it carries names, units and status next to the numbers, and
// doubles round-trip exactly (shortest representation that parses back to
// the same bits). Matrices are row-major nested lists.
#ifndef FOWTCCD_CORE_LINEAR_MODEL_DATABASE_H_
#define FOWTCCD_CORE_LINEAR_MODEL_DATABASE_H_

#include <memory>
#include <string>
#include <vector>

#include "core/linear/linearize.h"

namespace fowtccd {

enum class DesignStatus { kOk, kStaticallyUnstable, kTrimFailed };
const char* DesignStatusName(DesignStatus s);

struct DesignModels {
  double column_spacing_m = 0;
  double column_diameter_m = 0;
  DesignStatus status = DesignStatus::kOk;
  std::string reason;              // empty when kOk
  PlatformProperties platform;
  std::vector<LinearModel> models;  // one per wind speed when kOk, else none
};

struct ModelDatabase {
  static constexpr int kFormatVersion = 1;
  std::string study_name;
  std::vector<double> wind_speeds_mps;
  std::vector<double> column_spacing_m;   // grid axis
  std::vector<double> column_diameter_m;  // grid axis
  std::vector<DesignModels> designs;      // c_s-major: i * n_cd + j
  int CountModels() const;
  const DesignModels& Design(int i_cs, int j_cd) const {
    return designs[i_cs * column_diameter_m.size() + j_cd];
  }
};

struct BuildOptions {
  int threads = 0;  // 0: std::thread::hardware_concurrency()
};

// Trims and linearizes every (design, wind) of the config's plant grid and
// wind list, designs in parallel. Unstable or untrimmable designs are kept
// with their status and reason and no models.
[[nodiscard]] ModelDatabase BuildModelDatabase(
    const StudyConfig& config, std::shared_ptr<const RotorPerformance> rotor,
    const BuildOptions& options = {});

// One design's models at the config's winds (status as above).
[[nodiscard]] DesignModels BuildDesign(
    const StudyConfig& config, std::shared_ptr<const RotorPerformance> rotor,
    double column_spacing_m, double column_diameter_m);

std::string ModelDatabaseToJson(const ModelDatabase& db);
// Throws InputError naming `source` and the offending JSON path.
ModelDatabase ModelDatabaseFromJson(const std::string& text,
                                    const std::string& source);
ModelDatabase ReadModelDatabase(const std::string& path);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_LINEAR_MODEL_DATABASE_H_
