#include "apps/common/lpv_source.h"

#include "core/io/matlab_lpv.h"
#include "core/util/error.h"

namespace fowtccd {

std::string LpvSource::Describe() const {
  switch (kind) {
    case Kind::kRom:
      return "rom";
    case Kind::kLin:
      return "lin:" + path;
    case Kind::kMat:
      return "mat:" + path;
  }
  return "?";
}

LpvSource ParseLpvSource(const std::string& spec) {
  LpvSource s;
  if (spec == "rom") return s;
  auto starts = [&](const char* p) { return spec.rfind(p, 0) == 0; };
  if (starts("lin:") && spec.size() > 4) {
    s.kind = LpvSource::Kind::kLin;
    s.path = spec.substr(4);
    return s;
  }
  if (starts("mat:") && spec.size() > 4) {
    s.kind = LpvSource::Kind::kMat;
    s.path = spec.substr(4);
    return s;
  }
  throw InputError("LPV source: expected rom, lin:DIR or mat:FILE, got '" + spec + "'");
}

TorqueFeedbackMode ParseTorqueFeedbackMode(const std::string& text) {
  if (text == "remove") return TorqueFeedbackMode::kRemove;
  if (text == "keep") return TorqueFeedbackMode::kKeep;
  throw InputError("torque feedback: expected remove or keep, got '" + text + "'");
}

const char* TorqueFeedbackModeName(TorqueFeedbackMode mode) {
  return mode == TorqueFeedbackMode::kKeep ? "keep" : "remove";
}

namespace {

// The open-loop model of a lin/mat set, per the options.
LinearModelSet Opened(LinearModelSet set, const StudyConfig& config,
                      const SourceOptions& opt, TorqueFeedbackReport* feedback) {
  if (opt.torque_feedback == TorqueFeedbackMode::kKeep) return set;
  if (set.OutputIndex(kAeroTorqueOutputName) < 0) {
    throw InputError(set.source +
                     ": no aerodynamic rotor torque output 'AD RtAeroMxh' (N-m) to "
                     "remove the generator-torque feedback from; "
                     "--torque-feedback=keep reads the model as it is");
  }
  TorqueFeedbackOptions to;
  to.gearbox_ratio = config.drivetrain.gearbox_ratio;
  TorqueFeedbackReport r = RemoveTorqueFeedback(to, &set);
  if (feedback) *feedback = std::move(r);
  return set;
}

}  // namespace

LinearModelSet LoadModelSet(const LpvSource& src, const StudyConfig& config,
                            const SourceOptions& opt, TorqueFeedbackReport* feedback) {
  if (src.kind != LpvSource::Kind::kRom && opt.plant) {
    throw InputError("plant design: interpolation needs a plant grid of "
                     "models; source " + src.Describe() + " holds one design");
  }
  if (feedback) *feedback = TorqueFeedbackReport();
  switch (src.kind) {
    case LpvSource::Kind::kLin: {
      LinSelection sel = LinSelection::PaperDefault();
      sel.reduction = opt.reduction;
      return Opened(ReadLinFolder(src.path, sel), config, opt, feedback);
    }
    case LpvSource::Kind::kMat:
      return Opened(ReadWeisMat(src.path), config, opt, feedback);
    case LpvSource::Kind::kRom:
      break;
  }
  const auto rotor = LoadRotorPerformance(config);
  if (!opt.plant) {
    const DesignModels d =
        BuildDesign(config, rotor, config.platform.nominal_column_spacing_m,
                    config.platform.nominal_column_diameter_m);
    auto set = DesignModelSet(d, "rom");
    if (!set) throw InputError("rom: nominal design has no models: " + d.reason);
    return *set;
  }
  const ModelDatabase db = BuildModelDatabase(config, rotor);
  return PlantGridModels::FromDatabase(db, "rom")
      .At(opt.plant->first, opt.plant->second, opt.plant_interpolation);
}

}  // namespace fowtccd
