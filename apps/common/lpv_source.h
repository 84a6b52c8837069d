// Where an LPV model's linear models come from, as the CLI names it:
//   rom        fowtccd's own reduced-order model (trimmed and linearized now)
//   lin:DIR    a folder of OpenFAST .lin files
//   mat:FILE   a WEIS/DTQP MATLAB export (SS2py.mat layout)
//
// OpenFAST and WEIS linearize with ServoDyn's torque law closed; lin and mat
// models are opened by default (core/linear/torque_feedback.h), so that the
// torque input is the generator torque the objective books power with.
// The ROM is open loop already: the choice does not apply to it (the CLI
// refuses --torque-feedback with rom, as every flag given where it has no
// effect).
#ifndef FOWTCCD_APPS_COMMON_LPV_SOURCE_H_
#define FOWTCCD_APPS_COMMON_LPV_SOURCE_H_

#include <optional>
#include <string>

#include "core/config/study_config.h"
#include "core/io/openfast_lin.h"
#include "core/linear/linear_model_set.h"
#include "core/linear/torque_feedback.h"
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

enum class TorqueFeedbackMode {
  kRemove,  // open the loop ServoDyn's law closed (lin, mat): the default
  kKeep,    // the model as the file holds it: closed loop, wrong for power
};

// "remove" or "keep"; throws InputError for anything else.
TorqueFeedbackMode ParseTorqueFeedbackMode(const std::string& text);
const char* TorqueFeedbackModeName(TorqueFeedbackMode mode);

struct SourceOptions {
  // A plant design; for rom it is interpolated over the config's plant grid
  // (nullopt: the nominal design, linearized directly). lin/mat sources hold
  // one design and reject a plant.
  std::optional<std::pair<double, double>> plant;
  PlantInterpolation plant_interpolation = PlantInterpolation::kLinear;
  StateReduction reduction = StateReduction::kTruncate;
  // lin/mat only (the ROM is open loop). kRemove needs the model's
  // aerodynamic torque output (`AD RtAeroMxh`): without it, an InputError
  // names the channel and --torque-feedback=keep.
  TorqueFeedbackMode torque_feedback = TorqueFeedbackMode::kRemove;
};

// The models of `source`. When `feedback` is given it receives the k removed
// per wind (empty for rom and for kKeep).
LinearModelSet LoadModelSet(const LpvSource& source, const StudyConfig& config,
                            const SourceOptions& options,
                            TorqueFeedbackReport* feedback = nullptr);

}  // namespace fowtccd

#endif  // FOWTCCD_APPS_COMMON_LPV_SOURCE_H_
