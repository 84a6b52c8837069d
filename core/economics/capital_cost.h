// Capital cost of a plant design x_p = (c_s, c_d) [$/kW], from one of two
// models (cost.capital_model):
//
// paper_table (the default): the paper's cost table (turbine + ORBIT
// balance of system with FloatingSE's platform cost, 30 x 30 designs over
// [36, 78] x [6, 24] m), bilinear between its nodes
// (core/config/capital_cost_table.h): 4,740.7 $/kW at (36, 6), 5,407.2 at
// (78, 24), exact at every node.
//
// steel_mass: linear in the hull steel mass m(c_s, c_d) of the platform
// model (core/model/platform.h), through two given corner values:
//   C(c_s, c_d) = a + b m(c_s, c_d),
//   b = (C_hi - C_lo) / (m_hi - m_lo),   a = C_lo - b m_lo,
// with (C_lo, m_lo) at the lower corner (c_s0, c_d0) and (C_hi, m_hi) at the
// upper corner. FromConfig takes the plant grid's (min, min) and (max, max)
// corners and cost.capital_at_{min,max}_plant_per_kw. C is evaluated as
// C_lo + b (m - m_lo), so the lower corner is reproduced exactly.
//
// Either model is refused outside its box (the table's; the plant grid's
// for steel_mass, where its corners calibrate it): never extrapolated.
//
// Separable split for the cost-sensitivity study, PAPER Eq.
// (capital-cost-sep, capital-cost-sens), referenced to the lower corner:
//   C_0       = C(c_s0, c_d0)                    cost of the cheapest design
//   C_s(c_s)  = C(c_s, c_d0) - C_0               what c_s adds
//   C_d(c_d)  = C(c_s0, c_d) - C_0               what c_d adds
//   I         = C - C_0 - C_s - C_d              interaction, unscaled
//   C_F       = C_0 + F_s C_s + F_d C_d + I,     F_s, F_d > 0.
// F scales only what the plant adds over the cheapest design, not the whole
// capital cost: the paper's F = (0.8, 0.8) optimum, 84.79 against 86.27
// $/MWh at F = 1, is 1.7 % lower, while scaling all of C (~4,900 $/kW,
// ~2/3 of the annual cost) by 0.8 would lower LCOE by ~13 %. The turbine,
// mooring and the rest of the balance of system are in C_0. I = 0 when C is
// additively separable in c_s and c_d: the shell-area steel model is
// (pontoon length c_s - r_in - c_d/2, column shells in c_d alone), the
// paper's table is within 0.2504 $/kW (measured: tests/capital_cost_table_test.cc), so
// C_F = C at F = (1, 1) for either model.
#ifndef FOWTCCD_CORE_ECONOMICS_CAPITAL_COST_H_
#define FOWTCCD_CORE_ECONOMICS_CAPITAL_COST_H_

#include <functional>
#include <memory>

#include "core/config/study_config.h"

namespace fowtccd {

// F = (F_s, F_d); both must be > 0.
struct CostFactors {
  double spacing = 1;
  double diameter = 1;
};

// C = C_0 + C_s + C_d + I at one design, all $/kW.
struct CapitalCostSplit {
  double base_per_kw = 0;                     // C_0
  double spacing_per_kw = 0;                  // C_s(c_s)
  double diameter_per_kw = 0;                 // C_d(c_d)
  double interaction_per_kw = 0;              // I
  double Scaled(const CostFactors& f) const;  // C_F; throws unless F > 0
};

class CapitalCostModel {
 public:
  using SteelMassFn =
      std::function<double(double column_spacing_m, double column_diameter_m)>;
  struct Corner {
    double column_spacing_m;
    double column_diameter_m;
    double capex_per_kW;
  };

  // The steel_mass model. Throws InputError unless m is finite at both
  // corners and m(upper) > m(lower), and the corner costs are finite.
  CapitalCostModel(SteelMassFn steel_mass_kg, Corner lower, Corner upper);
  // The paper_table model over this table (copied).
  explicit CapitalCostModel(const CapitalCostTable& table);

  // cost.capital_model of the config: the table, or the steel mass from
  // ComputePlatform(config, c_s, c_d).hull_steel_mass_kg (a copy of config
  // is kept) with the corners described above.
  static CapitalCostModel FromConfig(const StudyConfig& config);

  CapitalModel kind() const { return kind_; }
  // C at F = (1, 1). Throws InputError outside the box (CheckInBox).
  double PerKw(double column_spacing_m, double column_diameter_m) const;
  // Throws InputError naming the design unless it lies in the model's box.
  void CheckInBox(double column_spacing_m, double column_diameter_m) const;
  // The split at a design in the box.
  CapitalCostSplit Split(double column_spacing_m,
                         double column_diameter_m) const;
  // C_F.
  double ScaledPerKw(double column_spacing_m, double column_diameter_m,
                     const CostFactors& f) const;

  // steel_mass only (InputError for paper_table): m [kg], a [$/kW] and
  // b [$/kW per kg of hull steel].
  double SteelMassKg(double column_spacing_m, double column_diameter_m) const;
  double intercept_per_kw() const;
  double per_kg_per_kw() const;
  // The box's corners with their costs.
  const Corner& lower() const { return lower_; }
  const Corner& upper() const { return upper_; }

 private:
  void RequireSteelMass(const char* what) const;

  CapitalModel kind_;
  std::shared_ptr<const CapitalCostTable> table_;  // paper_table
  SteelMassFn steel_mass_kg_;                      // steel_mass
  Corner lower_;
  Corner upper_;
  double mass_lower_kg_ = 0;
  double slope_ = 0;
};

// cost.spacing_cost_factor and cost.diameter_cost_factor.
CostFactors ConfiguredCostFactors(const CostConfig& cost);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_ECONOMICS_CAPITAL_COST_H_
