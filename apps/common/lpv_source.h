// Where an LPV model's linear models come from, as the CLI names it:
//   rom        fowtccd's own reduced-order model (trimmed and linearized now)
//   lin:DIR    a folder of OpenFAST .lin files
//   mat:FILE   a WEIS/DTQP MATLAB export (SS2py.mat layout)
#ifndef FOWTCCD_APPS_COMMON_LPV_SOURCE_H_
#define FOWTCCD_APPS_COMMON_LPV_SOURCE_H_

#include <optional>
#include <string>

#include "core/config/study_config.h"
#include "core/io/openfast_lin.h"
#include "core/linear/linear_model_set.h"
#include "core/lpv/plant_grid.h"

namespace fowtccd {

struct LpvSource {
  enum class Kind { kRom, kLin, kMat };
  Kind kind = Kind::kRom;
  std::string path;  // folder or file for lin/mat
  std::string Describe() const;
};

// Throws InputError for anything but rom, lin:DIR, mat:FILE.
LpvSource ParseLpvSource(const std::string& spec);

struct SourceOptions {
  // A plant design; for rom it is interpolated over the config's plant grid
  // (nullopt: the nominal design, linearized directly). lin/mat sources hold
  // one design and reject a plant.
  std::optional<std::pair<double, double>> plant;
  PlantInterpolation plant_interpolation = PlantInterpolation::kLinear;
  StateReduction reduction = StateReduction::kTruncate;
};

LinearModelSet LoadModelSet(const LpvSource& source, const StudyConfig& config,
                            const SourceOptions& options);

}  // namespace fowtccd

#endif  // FOWTCCD_APPS_COMMON_LPV_SOURCE_H_
