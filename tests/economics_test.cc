// Economics of a plant design: Weibull wind, case weights and AEP, the
// steel-mass capital cost and its separable split, LCOE. Each expected value
// is computed here by hand, independently of the code under test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/config/study_config.h"
#include "core/economics/aep.h"
#include "core/economics/capital_cost.h"
#include "core/economics/lcoe.h"
#include "core/economics/weibull.h"
#include "core/model/platform.h"
#include "core/util/error.h"
#include "core/util/paths.h"
#include "tests/test_util.h"

namespace fowtccd {
namespace {

using testing::ThrowsWith;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Composite Simpson rule of g over [a, b] with n (even) intervals.
template <class G>
double Simpson(G g, double a, double b, int n) {
  const double h = (b - a) / n;
  double s = g(a) + g(b);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4 : 2) * g(a + i * h);
  return s * h / 3;
}

TEST(Weibull, PdfAndCdfMatchClosedForms) {
  // k = 2 is the Rayleigh law: f = 2 W / c^2 exp(-W^2 / c^2).
  const double c = 11.28;
  const Weibull rayleigh(2.0, c);
  for (double w : {0.5, 4.0, 10.0, 11.28, 25.0}) {
    EXPECT_NEAR(rayleigh.Pdf(w), 2 * w / (c * c) * std::exp(-w * w / (c * c)),
                1e-15);
    EXPECT_NEAR(rayleigh.Cdf(w), 1 - std::exp(-w * w / (c * c)), 1e-15);
  }
  EXPECT_NEAR(rayleigh.Cdf(c), 1 - std::exp(-1.0), 1e-15);
  // k = 1 is the exponential law.
  const Weibull exponential(1.0, 4.0);
  EXPECT_NEAR(exponential.Pdf(2.0), std::exp(-0.5) / 4, 1e-15);
  EXPECT_NEAR(exponential.Cdf(2.0), 1 - std::exp(-0.5), 1e-15);
  // k = 3 at W = c: f = 3 / (c e).
  EXPECT_NEAR(Weibull(3.0, 8.0).Pdf(8.0), 3 / (8.0 * std::exp(1.0)), 1e-15);
  // No mass below zero.
  EXPECT_EQ(rayleigh.Pdf(-1.0), 0.0);
  EXPECT_EQ(rayleigh.Cdf(-1.0), 0.0);
  EXPECT_EQ(rayleigh.Cdf(0.0), 0.0);
}

TEST(Weibull, CdfIsTheIntegralOfThePdf) {
  for (double k : {1.5, 2.0, 3.0}) {
    const Weibull wb(k, 11.28);
    for (double w : {3.0, 10.0, 24.0, 60.0}) {
      // x = u^2 takes out the sqrt(x) behaviour of the k = 1.5 pdf at 0.
      const double integral =
          Simpson([&](double u) { return wb.Pdf(u * u) * 2 * u; }, 0.0,
                  std::sqrt(w), 2000);
      EXPECT_NEAR(wb.Cdf(w), integral, 1e-9) << "k=" << k << " W=" << w;
    }
  }
}

TEST(Weibull, PaperScaleGivesTheClassIMeanOf10mps) {
  // c Gamma(1 + 1/k) = 11.28 * sqrt(pi)/2 = 9.997 m/s (IEC class I, 10 m/s).
  const Weibull wb(2.0, 11.28);
  const double mean =
      Simpson([&](double x) { return x * wb.Pdf(x); }, 0.0, 150.0, 20000);
  EXPECT_NEAR(mean, 11.28 * std::sqrt(M_PI) / 2, 1e-9);
  EXPECT_NEAR(mean, 10.0, 0.01);
}

TEST(Aep, TrapezoidWeightsOnNonUniformPoints) {
  const std::vector<double> x = {1, 2, 4, 7};
  const std::vector<double> tau = TrapezoidWeights(x);
  const std::vector<double> hand = {0.5, 1.5, 2.5, 1.5};
  ASSERT_EQ(tau.size(), hand.size());
  for (size_t i = 0; i < hand.size(); ++i) EXPECT_DOUBLE_EQ(tau[i], hand[i]);
  // Exact for a linear integrand: int_1^7 (3 x + 2) dx = 3 * 24 + 12 = 84.
  double s = 0;
  for (size_t i = 0; i < x.size(); ++i) s += tau[i] * (3 * x[i] + 2);
  EXPECT_DOUBLE_EQ(s, 84.0);
}

TEST(Aep, TheThreeWeightingsByHand) {
  // Means 4, 6, 10 m/s, Rayleigh scale 8 m/s: tau = 1, 3, 2.
  const Weibull wb(2.0, 8.0);
  const std::vector<double> means = {4, 6, 10};
  const std::vector<double> tau = {1, 3, 2};
  std::vector<double> f;
  for (double w : means) f.push_back(2 * w / 64 * std::exp(-w * w / 64));
  const double trap_sum = f[0] * 1 + f[1] * 3 + f[2] * 2;
  const double pdf_sum = f[0] + f[1] + f[2];

  const auto trap = CaseWeights(means, wb, AepWeighting::kTrapezoid);
  const auto trap_n =
      CaseWeights(means, wb, AepWeighting::kTrapezoidNormalized);
  const auto pdf_n = CaseWeights(means, wb, AepWeighting::kPdfNormalized);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(trap[i], tau[i] * f[i], 1e-15);
    EXPECT_NEAR(trap_n[i], tau[i] * f[i] / trap_sum, 1e-15);
    EXPECT_NEAR(pdf_n[i], f[i] / pdf_sum, 1e-15);
  }
}

TEST(Aep, PaperCasesTrapezoidCoversTheMassBetween4And24mps) {
  const StudyConfig& c = testing::DefaultConfig();
  const Weibull wb(c.cost.weibull_shape, c.cost.weibull_scale_mps);
  const std::vector<double>& means = c.wind_cases.mean_speeds_mps;
  double trap = 0, trap_n = 0, pdf_n = 0;
  for (double v : CaseWeights(means, wb, AepWeighting::kTrapezoid)) trap += v;
  for (double v : CaseWeights(means, wb, AepWeighting::kTrapezoidNormalized))
    trap_n += v;
  for (double v : CaseWeights(means, wb, AepWeighting::kPdfNormalized))
    pdf_n += v;
  // F(24) - F(4) = exp(-(4/c)^2) - exp(-(24/c)^2) = 0.8710 for c = 11.28.
  const double mass =
      std::exp(-std::pow(4 / 11.28, 2)) - std::exp(-std::pow(24 / 11.28, 2));
  EXPECT_NEAR(mass, 0.871, 5e-4);
  EXPECT_NEAR(trap, mass, 0.01 * mass);  // 2 m/s trapezoid of a smooth pdf
  EXPECT_NEAR(trap_n, 1.0, 1e-12);
  EXPECT_NEAR(pdf_n, 1.0, 1e-12);
}

TEST(Aep, InfeasibleCaseContributesZeroAndIsCounted) {
  const Weibull wb(2.0, 8.0);
  const std::vector<double> means = {4, 6, 10};
  const std::vector<double> power_W = {2e6, 6e6, 15e6};
  std::vector<CaseResult> cases;
  for (int i = 0; i < 3; ++i) cases.push_back({means[i], power_W[i], true});
  cases[1].feasible = false;
  cases[1].avg_power_W = kNaN;  // an infeasible case's power is not read

  const Aep aep = ComputeAep(cases, wb, AepWeighting::kTrapezoid, 0.15);
  auto f = [](double w) { return 2 * w / 64 * std::exp(-w * w / 64); };
  const double e0 = 8760 * 1 * f(4) * 2e6 / 1e6;  // MWh
  const double e2 = 8760 * 2 * f(10) * 15e6 / 1e6;
  ASSERT_EQ(aep.cases.size(), 3u);
  EXPECT_EQ(aep.infeasible_cases, 1);
  EXPECT_FALSE(aep.cases[1].feasible);
  EXPECT_EQ(aep.cases[1].energy_MWh, 0.0);
  EXPECT_NEAR(aep.cases[1].weight, 3 * f(6), 1e-15);  // weight still formed
  EXPECT_NEAR(aep.cases[0].energy_MWh, e0, 1e-9 * e0);
  EXPECT_NEAR(aep.cases[2].energy_MWh, e2, 1e-9 * e2);
  EXPECT_NEAR(aep.gross_MWh, e0 + e2, 1e-9 * (e0 + e2));
  EXPECT_NEAR(aep.net_MWh, 0.85 * (e0 + e2), 1e-9 * (e0 + e2));
  EXPECT_NEAR(aep.weight_sum, f(4) + 3 * f(6) + 2 * f(10), 1e-15);
}

TEST(Aep, BadInputThrows) {
  const Weibull wb(2.0, 11.28);
  EXPECT_TRUE(
      ThrowsWith([&] { ComputeAep({}, wb, AepWeighting::kTrapezoid, 0.15); },
                 "no wind cases"));
  EXPECT_TRUE(ThrowsWith(
      [&] {
        ComputeAep({{4, 1e6, true}, {6, kNaN, true}}, wb,
                   AepWeighting::kTrapezoid, 0.15);
      },
      "case 2 (mean 6 m/s): average power must be finite"));
  EXPECT_TRUE(ThrowsWith(
      [&] {
        ComputeAep({{4, 1e6, true}, {6, -1.0, true}}, wb,
                   AepWeighting::kPdfNormalized, 0.15);
      },
      "average power must be finite and >= 0"));
  EXPECT_TRUE(ThrowsWith(
      [&] {
        ComputeAep({{6, 1e6, true}, {4, 1e6, true}}, wb,
                   AepWeighting::kPdfNormalized, 0.15);
      },
      "strictly increasing"));
  EXPECT_TRUE(ThrowsWith(
      [&] {
        ComputeAep({{6, 1e6, true}}, wb, AepWeighting::kTrapezoid, 0.15);
      },
      "need at least 2"));
  EXPECT_TRUE(ThrowsWith(
      [&] {
        ComputeAep({{6, 1e6, true}}, wb, AepWeighting::kPdfNormalized, 1.0);
      },
      "wake loss factor must be in [0, 1)"));
  EXPECT_TRUE(ThrowsWith([] { TrapezoidWeights({1, kNaN}); }, "not finite"));
  EXPECT_TRUE(ThrowsWith([] { Weibull(0.0, 11.28); }, "shape k must be"));
  EXPECT_TRUE(ThrowsWith([] { Weibull(-2.0, 11.28); }, "shape k must be"));
  EXPECT_TRUE(ThrowsWith([] { Weibull(kNaN, 11.28); }, "shape k must be"));
  EXPECT_TRUE(ThrowsWith([] { Weibull(2.0, 0.0); }, "scale must be"));
  EXPECT_TRUE(ThrowsWith([&] { wb.Pdf(kNaN); }, "wind speed must be finite"));
}

// The default study with cost.capital_model: steel_mass through the
// paper's corners (the paper_table model: capital_cost_table_test.cc).
const StudyConfig& SteelConfig() {
  static const StudyConfig c = [] {
    StudyConfig k = testing::DefaultConfig();
    k.cost.capital_model = CapitalModel::kSteelMass;
    k.cost.capital_table = {};
    k.cost.capital_at_min_plant_per_kw = 4740.7;
    k.cost.capital_at_max_plant_per_kw = 5407.2;
    return k;
  }();
  return c;
}

// The steel-mass capital cost model, built once.
const CapitalCostModel& DefaultCapex() {
  static const CapitalCostModel m = CapitalCostModel::FromConfig(SteelConfig());
  return m;
}

TEST(CapitalCost, CornersReproduceThePaper) {
  const StudyConfig& c = SteelConfig();
  const CapitalCostModel& m = DefaultCapex();
  EXPECT_DOUBLE_EQ(m.PerKw(36, 6), 4740.7);
  EXPECT_NEAR(m.PerKw(78, 24), 5407.2, 1e-9);
  // a + b m with a, b from the platform model's steel masses directly.
  const double m_lo = ComputePlatform(c, 36, 6).hull_steel_mass_kg;
  const double m_hi = ComputePlatform(c, 78, 24).hull_steel_mass_kg;
  const double b = (5407.2 - 4740.7) / (m_hi - m_lo);
  const double a = 4740.7 - b * m_lo;
  EXPECT_NEAR(m.per_kg_per_kw(), b, 1e-15);
  EXPECT_NEAR(m.intercept_per_kw(), a, 1e-9);
  const double m_nom = ComputePlatform(c, 51.75, 12.5).hull_steel_mass_kg;
  EXPECT_NEAR(m.PerKw(51.75, 12.5), a + b * m_nom, 1e-9);
  EXPECT_NEAR(m_nom, c.platform.hull_steel_mass_nominal_kg, 1e-6 * m_nom);
}

TEST(CapitalCost, IncreasesAlongEveryGridLine) {
  const StudyConfig& c = SteelConfig();
  const CapitalCostModel& m = DefaultCapex();
  const auto cs = c.plant_grid.column_spacing_m.Values();
  const auto cd = c.plant_grid.column_diameter_m.Values();
  for (size_t i = 0; i < cs.size(); ++i) {
    for (size_t j = 0; j < cd.size(); ++j) {
      const double here = m.PerKw(cs[i], cd[j]);
      if (i > 0) {
        EXPECT_GT(here, m.PerKw(cs[i - 1], cd[j])) << cs[i] << ", " << cd[j];
      }
      if (j > 0) {
        EXPECT_GT(here, m.PerKw(cs[i], cd[j - 1])) << cs[i] << ", " << cd[j];
      }
    }
  }
}

TEST(CapitalCost, UnitFactorsGiveTheCapitalCostAndTheSteelModelIsSeparable) {
  const StudyConfig& c = SteelConfig();
  const CapitalCostModel& m = DefaultCapex();
  double max_interaction = 0;
  for (double cs : c.plant_grid.column_spacing_m.Values()) {
    for (double cd : c.plant_grid.column_diameter_m.Values()) {
      const double C = m.PerKw(cs, cd);
      EXPECT_NEAR(m.ScaledPerKw(cs, cd, {1, 1}), C, 1e-9);
      const CapitalCostSplit s = m.Split(cs, cd);
      EXPECT_DOUBLE_EQ(s.base_per_kw, 4740.7);
      EXPECT_NEAR(s.base_per_kw + s.spacing_per_kw + s.diameter_per_kw +
                      s.interaction_per_kw,
                  C, 1e-9);
      max_interaction =
          std::max(max_interaction, std::abs(s.interaction_per_kw));
    }
  }
  // The shell-area steel model is additively separable in c_s and c_d.
  EXPECT_LT(max_interaction, 1e-6);
  // Scaling leaves the cheapest design at C_0.
  EXPECT_NEAR(m.ScaledPerKw(36, 6, {0.8, 1.2}), 4740.7, 1e-9);
}

TEST(CapitalCost, FactorsScaleTheSplitOfAManufacturedModel) {
  // m = 1000 c_s + 200 c_d^2 + 10 c_s c_d, corners (1, 1) at 100 $/kW and
  // (3, 2) at 200 $/kW: m_lo = 1210, m_hi = 3860, b = 100 / 2650.
  auto mass = [](double cs, double cd) {
    return 1000 * cs + 200 * cd * cd + 10 * cs * cd;
  };
  const CapitalCostModel m(mass, {1, 1, 100}, {3, 2, 200});
  const double b = 100.0 / 2650;
  EXPECT_NEAR(m.per_kg_per_kw(), b, 1e-15);
  EXPECT_NEAR(m.intercept_per_kw(), 100 - b * 1210, 1e-12);
  // At (2, 1.5): m = 2480; C_s from m(2, 1) = 2220, C_d from m(1, 1.5) = 1465.
  const CapitalCostSplit s = m.Split(2, 1.5);
  EXPECT_NEAR(s.base_per_kw, 100, 1e-12);
  EXPECT_NEAR(s.spacing_per_kw, b * (2220 - 1210), 1e-12);
  EXPECT_NEAR(s.diameter_per_kw, b * (1465 - 1210), 1e-12);
  EXPECT_NEAR(s.interaction_per_kw, b * (2480 - 2220 - 1465 + 1210), 1e-12);
  EXPECT_NEAR(m.PerKw(2, 1.5), 100 + b * (2480 - 1210), 1e-12);
  // F = (0.8, 1.2): 100 + b (0.8 * 1010 + 1.2 * 255 + 5) = 100 + 1119 b.
  EXPECT_NEAR(m.ScaledPerKw(2, 1.5, {0.8, 1.2}), 100 + 1119 * b, 1e-12);
  EXPECT_NEAR(m.ScaledPerKw(2, 1.5, {1, 1}), m.PerKw(2, 1.5), 1e-12);
}

TEST(CapitalCost, BadInputThrows) {
  const CapitalCostModel& m = DefaultCapex();
  EXPECT_TRUE(ThrowsWith(
      [&] {
        m.ScaledPerKw(50, 10, {0.0, 1.0});
      },
      "spacing cost factor F_s must be > 0"));
  EXPECT_TRUE(ThrowsWith(
      [&] {
        m.ScaledPerKw(50, 10, {1.0, -0.5});
      },
      "diameter cost factor F_d must be > 0"));
  EXPECT_TRUE(ThrowsWith(
      [&] {
        m.ScaledPerKw(50, 10, {kNaN, 1.0});
      },
      "F_s must be > 0"));
  // Steel mass not increasing from the lower to the upper corner.
  auto shrinking = [](double cs, double cd) { return 1e6 - 1000 * cs - cd; };
  EXPECT_TRUE(ThrowsWith(
      [&] {
        CapitalCostModel(shrinking, {36, 6, 4740.7}, {78, 24, 5407.2});
      },
      "must exceed that at the lower corner"));
  auto constant = [](double, double) { return 5e6; };
  EXPECT_TRUE(ThrowsWith(
      [&] {
        CapitalCostModel(constant, {36, 6, 4740.7}, {78, 24, 5407.2});
      },
      "must exceed that at the lower corner"));
  auto broken = [](double, double) { return kNaN; };
  EXPECT_TRUE(ThrowsWith(
      [&] {
        CapitalCostModel(broken, {36, 6, 4740.7}, {78, 24, 5407.2});
      },
      "is not finite"));
}

TEST(Lcoe, HandExample) {
  // (0.056 * 5000 + 137) $/kW/yr * 15,000 kW / 60,000 MWh = 104.25 $/MWh.
  EXPECT_NEAR(LcoePerMWh(5000, 137, 0.056, 15e6, 60000), 104.25, 1e-12);
  EXPECT_EQ(LcoePerMWh(5000, 137, 0.056, 15e6, 0.0),
            std::numeric_limits<double>::infinity());
  EXPECT_TRUE(ThrowsWith([] { LcoePerMWh(5000, 137, 0.056, 0.0, 6e4); },
                         "rated power must be"));
  EXPECT_TRUE(ThrowsWith([] { LcoePerMWh(kNaN, 137, 0.056, 15e6, 6e4); },
                         "capital cost [$/kW] must be finite"));
}

TEST(Lcoe, PlantEconomicsOfAHandPlant) {
  CostConfig cost = testing::DefaultConfig().cost;
  cost.aep_weighting = AepWeighting::kPdfNormalized;
  // Two feasible cases at 10 MW and one infeasible: the pdf-normalized
  // weights of the feasible ones are f(6) / S and f(8) / S.
  const Weibull wb(cost.weibull_shape, cost.weibull_scale_mps);
  const std::vector<CaseResult> cases = {
      {6, 10e6, true}, {8, 10e6, true}, {10, 0.0, false}};
  const PlantEconomics e = ComputePlantEconomics(cost, 15e6, 5000, cases);
  const double S = wb.Pdf(6) + wb.Pdf(8) + wb.Pdf(10);
  const double gross = 8760 * 10 * (wb.Pdf(6) + wb.Pdf(8)) / S;  // MWh
  const double net = (1 - 0.15) * gross;
  EXPECT_NEAR(e.aep_gross_MWh, gross, 1e-9 * gross);
  EXPECT_NEAR(e.aep_MWh, net, 1e-9 * net);
  EXPECT_NEAR(e.weight_sum, 1.0, 1e-12);
  EXPECT_EQ(e.infeasible_cases, 1);
  ASSERT_EQ(e.cases.size(), 3u);
  EXPECT_FALSE(e.cases[2].feasible);
  EXPECT_EQ(e.cases[2].energy_MWh, 0.0);
  EXPECT_EQ(e.capex_per_kW, 5000);
  EXPECT_EQ(e.opex_per_kw_yr, 137);
  EXPECT_NEAR(e.lcoe_per_MWh, (0.056 * 5000 + 137) * 15000 / net,
              1e-9 * e.lcoe_per_MWh);

  // Every case infeasible: no energy, infinite LCOE.
  const PlantEconomics none = ComputePlantEconomics(
      cost, 15e6, 5000, {{6, 0.0, false}, {8, 0.0, false}});
  EXPECT_EQ(none.infeasible_cases, 2);
  EXPECT_EQ(none.aep_MWh, 0.0);
  EXPECT_TRUE(std::isinf(none.lcoe_per_MWh));
}

TEST(Lcoe, EvaluatePlantUsesTheConfigsFactorsAndRating) {
  StudyConfig c = SteelConfig();
  c.cost.spacing_cost_factor = 0.8;
  c.cost.diameter_cost_factor = 1.2;
  const CapitalCostModel& m = DefaultCapex();
  const std::vector<CaseResult> cases = {{4, 1e6, true}, {6, 3e6, true}};
  const PlantEconomics e = EvaluatePlantEconomics(c, m, 51.75, 12.5, cases);
  const CapitalCostSplit s = m.Split(51.75, 12.5);
  const double capex = s.base_per_kw + 0.8 * s.spacing_per_kw +
                       1.2 * s.diameter_per_kw + s.interaction_per_kw;
  EXPECT_NEAR(e.capex_per_kW, capex, 1e-9);
  EXPECT_NEAR(
      e.lcoe_per_MWh,
      (0.056 * capex + 137) * (c.schedule.rated_power_W / 1e3) / e.aep_MWh,
      1e-9 * e.lcoe_per_MWh);
}

// The line of the default config holding `needle`.
int LineOf(const std::string& needle) {
  const std::string text = testing::ReadFile(DefaultConfigPath());
  const size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << "test bug: '" << needle << "' not found";
  return 1 +
         static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

// The default config with `from` replaced by `to`, written to a temp file
// and loaded.
StudyConfig LoadEdited(const std::string& from, const std::string& to) {
  std::string text = testing::ReadFile(DefaultConfigPath());
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test bug: '" << from << "' not found";
  text.replace(at, from.size(), to);
  const std::string key = "performance_table: iea15_rotor_performance.txt";
  const size_t t = text.find(key);
  if (t != std::string::npos) {
    text.replace(
        t, key.size(),
        "performance_table: " + DataDir() + "/iea15_rotor_performance.txt");
  }
  const std::string ps_key = "peak_shaving_table: iea15_peak_shaving.txt";
  const size_t ps = text.find(ps_key);
  if (ps != std::string::npos) {
    text.replace(ps, ps_key.size(),
                 "peak_shaving_table: " + DataDir() + "/iea15_peak_shaving.txt");
  }
  const std::string cc_key = "capital_table: paper_capital_cost.txt";
  const size_t cc = text.find(cc_key);
  if (cc != std::string::npos) {
    text.replace(cc, cc_key.size(), "capital_table: " + DataDir() + "/paper_capital_cost.txt");
  }
  const std::string path = testing::TempDir("economics") + "/study.yaml";
  testing::WriteFile(path, text);
  return LoadStudyConfig(path);
}

TEST(CostConfig, DefaultIsThePapersTableAndEconomics) {
  const CostConfig& k = testing::DefaultConfig().cost;
  EXPECT_EQ(k.capital_model, CapitalModel::kPaperTable);
  EXPECT_EQ(k.capital_table.capital_per_kW.size(), 900u);
  // turbinecost_newDV.mat's fcr, wlf and OC_kW (its derived table's header).
  EXPECT_EQ(k.fixed_charge_rate, 0.056);
  EXPECT_EQ(k.wake_loss_factor, 0.15);
  EXPECT_EQ(k.opex_per_kw_yr, 137.0);
  EXPECT_EQ(k.spacing_cost_factor, 1.0);
  EXPECT_EQ(k.diameter_cost_factor, 1.0);
  EXPECT_EQ(k.aep_weighting, AepWeighting::kTrapezoid);
}

TEST(CostConfig, EachWeightingLoadsAndAnUnknownOneNamesFileAndLine) {
  EXPECT_EQ(LoadEdited("aep_weighting: trapezoid",
                       "aep_weighting: trapezoid_normalized")
                .cost.aep_weighting,
            AepWeighting::kTrapezoidNormalized);
  EXPECT_EQ(
      LoadEdited("aep_weighting: trapezoid", "aep_weighting: pdf_normalized")
          .cost.aep_weighting,
      AepWeighting::kPdfNormalized);
  EXPECT_TRUE(ThrowsWith(
      [&] { LoadEdited("aep_weighting: trapezoid", "aep_weighting: simpson"); },
      "study.yaml:" + std::to_string(LineOf("aep_weighting:")) +
          ": cost.aep_weighting: expected one of "
          "{trapezoid, trapezoid_normalized, pdf_normalized}, got 'simpson'"));
}

TEST(CostConfig, BadCostValuesNameFileAndLine) {
  EXPECT_TRUE(ThrowsWith(
      [&] {
        LoadEdited("spacing_cost_factor: 1.0", "spacing_cost_factor: 0.0");
      },
      "study.yaml:" + std::to_string(LineOf("spacing_cost_factor:")) +
          ": cost.spacing_cost_factor:"));
  EXPECT_TRUE(ThrowsWith(
      [&] {
        LoadEdited("capital_model: paper_table\n  capital_table: paper_capital_cost.txt\n",
                   "capital_model: steel_mass\n  capital_at_min_plant_per_kw: 4740.7\n"
                   "  capital_at_max_plant_per_kw: 4000.0\n");
      },
      "study.yaml:" + std::to_string(LineOf("capital_model:") + 2) +
          ": cost.capital_at_max_plant_per_kw: must be greater than "
          "capital_at_min_plant_per_kw"));
  EXPECT_TRUE(ThrowsWith(
      [&] { LoadEdited("weibull_shape: 2.0", "weibull_shape: 0.0"); },
      "study.yaml:" + std::to_string(LineOf("weibull_shape:")) +
          ": cost.weibull_shape:"));
}

}  // namespace
}  // namespace fowtccd
