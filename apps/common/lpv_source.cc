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

LinearModelSet LoadModelSet(const LpvSource& src, const StudyConfig& config,
                            const SourceOptions& opt) {
  if (src.kind != LpvSource::Kind::kRom && opt.plant) {
    throw InputError("plant design: interpolation needs a plant grid of "
                     "models; source " + src.Describe() + " holds one design");
  }
  switch (src.kind) {
    case LpvSource::Kind::kLin: {
      LinSelection sel = LinSelection::PaperDefault();
      sel.reduction = opt.reduction;
      return ReadLinFolder(src.path, sel);
    }
    case LpvSource::Kind::kMat:
      return ReadWeisMat(src.path);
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
