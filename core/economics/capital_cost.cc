#include "core/economics/capital_cost.h"

#include <cmath>
#include <memory>
#include <utility>

#include "core/model/platform.h"
#include "core/util/error.h"

namespace fowtccd {

namespace {

std::string At(double cs, double cd) {
  return "(c_s=" + Num(cs) + " m, c_d=" + Num(cd) + " m)";
}

}  // namespace

double CapitalCostSplit::Scaled(const CostFactors& f) const {
  if (!(std::isfinite(f.spacing) && f.spacing > 0)) {
    throw InputError("capital cost: spacing cost factor F_s must be > 0, got " +
                     Num(f.spacing));
  }
  if (!(std::isfinite(f.diameter) && f.diameter > 0)) {
    throw InputError(
        "capital cost: diameter cost factor F_d must be > 0, got " +
        Num(f.diameter));
  }
  return base_per_kw + f.spacing * spacing_per_kw +
         f.diameter * diameter_per_kw + interaction_per_kw;
}

CapitalCostModel::CapitalCostModel(SteelMassFn steel_mass_kg, Corner lower,
                                   Corner upper)
    : kind_(CapitalModel::kSteelMass),
      steel_mass_kg_(std::move(steel_mass_kg)),
      lower_(lower),
      upper_(upper) {
  if (!(std::isfinite(lower.capex_per_kW) &&
        std::isfinite(upper.capex_per_kW))) {
    throw InputError(
        "capital cost calibration: corner costs must be finite, "
        "got " +
        Num(lower.capex_per_kW) + " and " + Num(upper.capex_per_kW) +
        " $/kW");
  }
  mass_lower_kg_ = SteelMassKg(lower.column_spacing_m, lower.column_diameter_m);
  const double mass_upper_kg =
      SteelMassKg(upper.column_spacing_m, upper.column_diameter_m);
  if (!(mass_upper_kg > mass_lower_kg_)) {
    throw InputError(
        "capital cost calibration: hull steel mass at the upper corner " +
        At(upper.column_spacing_m, upper.column_diameter_m) + ", " +
        Num(mass_upper_kg) + " kg, must exceed that at the lower corner " +
        At(lower.column_spacing_m, lower.column_diameter_m) + ", " +
        Num(mass_lower_kg_) + " kg");
  }
  slope_ = (upper.capex_per_kW - lower.capex_per_kW) /
           (mass_upper_kg - mass_lower_kg_);
}

CapitalCostModel::CapitalCostModel(const CapitalCostTable& table)
    : kind_(CapitalModel::kPaperTable),
      table_(std::make_shared<const CapitalCostTable>(table)) {
  if (table.column_spacing_m.size() < 2 || table.column_diameter_m.size() < 2 ||
      table.capital_per_kW.size() !=
          table.column_spacing_m.size() * table.column_diameter_m.size()) {
    throw InputError("capital cost table " + table.path + ": not a full grid of at least 2 x 2");
  }
  const double cs0 = table.column_spacing_m.front(), cs1 = table.column_spacing_m.back();
  const double cd0 = table.column_diameter_m.front(), cd1 = table.column_diameter_m.back();
  lower_ = {cs0, cd0, table.PerKw(cs0, cd0)};
  upper_ = {cs1, cd1, table.PerKw(cs1, cd1)};
}

CapitalCostModel CapitalCostModel::FromConfig(const StudyConfig& config) {
  if (config.cost.capital_model == CapitalModel::kPaperTable) {
    return CapitalCostModel(config.cost.capital_table);
  }
  auto copy = std::make_shared<const StudyConfig>(config);
  const PlantGridConfig& g = config.plant_grid;
  return CapitalCostModel(
      [copy](double cs, double cd) {
        return ComputePlatform(*copy, cs, cd).hull_steel_mass_kg;
      },
      {g.column_spacing_m.min, g.column_diameter_m.min,
       config.cost.capital_at_min_plant_per_kw},
      {g.column_spacing_m.max, g.column_diameter_m.max,
       config.cost.capital_at_max_plant_per_kw});
}

void CapitalCostModel::RequireSteelMass(const char* what) const {
  if (kind_ != CapitalModel::kSteelMass) {
    throw InputError(std::string("capital cost: ") + what +
                     " is defined for capital_model: steel_mass only");
  }
}

double CapitalCostModel::SteelMassKg(double cs, double cd) const {
  RequireSteelMass("the hull steel mass");
  const double m = steel_mass_kg_(cs, cd);
  if (!std::isfinite(m)) {
    throw InputError("capital cost: hull steel mass at " + At(cs, cd) +
                     " is not finite (" + Num(m) + ")");
  }
  return m;
}

double CapitalCostModel::intercept_per_kw() const {
  RequireSteelMass("the intercept");
  return lower_.capex_per_kW - slope_ * mass_lower_kg_;
}

double CapitalCostModel::per_kg_per_kw() const {
  RequireSteelMass("the cost per kg");
  return slope_;
}

double CapitalCostModel::PerKw(double cs, double cd) const {
  CheckInBox(cs, cd);
  if (table_) return table_->PerKw(cs, cd);
  return lower_.capex_per_kW +
         slope_ * (SteelMassKg(cs, cd) - mass_lower_kg_);
}

void CapitalCostModel::CheckInBox(double cs, double cd) const {
  const bool inside = cs >= lower_.column_spacing_m && cs <= upper_.column_spacing_m &&
                      cd >= lower_.column_diameter_m && cd <= upper_.column_diameter_m;
  if (inside) return;
  throw InputError("plant design c_s=" + Num(cs) + " m, c_d=" + Num(cd) +
                   " m is outside the capital cost model's box [" +
                   Num(lower_.column_spacing_m) + ", " + Num(upper_.column_spacing_m) + "] x [" +
                   Num(lower_.column_diameter_m) + ", " + Num(upper_.column_diameter_m) + "] m (" +
                   (table_ ? "the cost table " + table_->path
                           : std::string("the plant grid, whose corners calibrate it")) +
                   "): refused, not extrapolated");
}

CapitalCostSplit CapitalCostModel::Split(double cs, double cd) const {
  CheckInBox(cs, cd);
  const double cs0 = lower_.column_spacing_m, cd0 = lower_.column_diameter_m;
  CapitalCostSplit s;
  s.base_per_kw = lower_.capex_per_kW;
  s.spacing_per_kw = PerKw(cs, cd0) - s.base_per_kw;
  s.diameter_per_kw = PerKw(cs0, cd) - s.base_per_kw;
  s.interaction_per_kw =
      PerKw(cs, cd) - s.base_per_kw - s.spacing_per_kw - s.diameter_per_kw;
  return s;
}

double CapitalCostModel::ScaledPerKw(double cs, double cd,
                                     const CostFactors& f) const {
  return Split(cs, cd).Scaled(f);
}

CostFactors ConfiguredCostFactors(const CostConfig& cost) {
  return {cost.spacing_cost_factor, cost.diameter_cost_factor};
}

}  // namespace fowtccd
