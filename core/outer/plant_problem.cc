#include "core/outer/plant_problem.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "core/linear/model_database.h"
#include "core/model/platform.h"
#include "core/outer/outer_loop_policy.h"
#include "core/util/error.h"

namespace fowtccd {

bool DesignAdmissible(const StudyConfig& config, const std::shared_ptr<const RotorPerformance>& rotor,
                      double cs_m, double cd_m) {
  return BuildDesign(config, rotor, cs_m, cd_m).status == DesignStatus::kOk;
}

void PlantBox(const StudyConfig& config, Eigen::Vector2d* lower, Eigen::Vector2d* upper) {
  const AxisGrid& acs = config.plant_grid.column_spacing_m;
  const AxisGrid& acd = config.plant_grid.column_diameter_m;
  if (!(acs.min < acs.max) || !(acd.min < acd.max)) {
    throw InputError("plant_grid: optimize needs min < max on both axes");
  }
  *lower = Eigen::Vector2d(acs.min, acd.min);
  *upper = Eigen::Vector2d(acs.max, acd.max);
}

Eigen::MatrixXd StoredDesigns(const ResultsStore& store, double theta_max_deg,
                              double omega_max_radps, const Eigen::Vector2d& lo,
                              const Eigen::Vector2d& hi) {
  std::vector<std::pair<double, double>> sites;
  for (const PlantRecord& p : store.Plants(store.hash())) {
    const PlantKey& k = p.key;
    if (k.theta_max_deg != theta_max_deg || k.omega_max_radps != omega_max_radps) continue;
    if (k.cs_m < lo(0) || k.cs_m > hi(0) || k.cd_m < lo(1) || k.cd_m > hi(1)) continue;
    sites.emplace_back(k.cs_m, k.cd_m);
  }
  std::sort(sites.begin(), sites.end());
  Eigen::MatrixXd X(sites.size(), 2);
  for (size_t i = 0; i < sites.size(); ++i) X.row(i) << sites[i].first, sites[i].second;
  return X;
}

PlantProblem::PlantProblem(const StudyConfig& config, const StudyConfig& costed,
                           std::shared_ptr<const RotorPerformance> rotor, ResultsStore* store,
                           double theta_max_deg, double omega_max_radps,
                           StorePlants store_plants)
    : config_(config),
      costed_(costed),
      capital_(CapitalCostModel::FromConfig(costed)),
      rotor_(std::move(rotor)),
      store_(store),
      theta_max_deg_(theta_max_deg),
      omega_max_radps_(omega_max_radps),
      store_plants_(std::move(store_plants)) {
  Eigen::Vector2d lo, hi;
  PlantBox(config_, &lo, &hi);
  problem_.lower = lo;
  problem_.upper = hi;
  const std::vector<double>& means = config_.wind_cases.mean_speeds_mps;
  // Case k alone at 1 W (only < 0: every case).
  const auto unit_cases = [&](int only) {
    std::vector<CaseResult> cases;
    for (size_t k = 0; k < means.size(); ++k) {
      const bool on = only < 0 || int(k) == only;
      cases.push_back({means[k], on ? 1.0 : 0.0, on});
    }
    return cases;
  };
  all_unit_ = unit_cases(-1);
  problem_.numerator = [this](const Eigen::VectorXd& x) {
    const PlantEconomics e = EvaluatePlantEconomics(costed_, capital_, x(0), x(1), all_unit_);
    return e.lcoe_per_MWh * e.aep_MWh;
  };
  for (size_t k = 0; k < means.size(); ++k) {
    problem_.case_weights.push_back(
        EvaluatePlantEconomics(costed_, capital_, lo(0), lo(1), unit_cases(k)).aep_MWh);
  }
  problem_.admissible = [this](const Eigen::VectorXd& x) {
    return DesignAdmissible(config_, rotor_, x(0), x(1));
  };
  problem_.features = [this](const Eigen::VectorXd& x) {
    const double c55 = ComputePlatform(config_, x(0), x(1)).pitch_stiffness_Nmprad;
    Eigen::VectorXd f(1);
    f(0) = -std::log(c55 > 0 ? c55 : kMinPitchStiffness);
    return f;
  };
  problem_.evaluate = [this](const std::vector<Eigen::VectorXd>& xs) { return Evaluate(xs); };
}

PlantEconomics PlantProblem::EconomicsOf(const PlantRecord& r) const {
  const std::vector<CaseResult> cases = CaseResults(r);
  const size_t expected = config_.wind_cases.mean_speeds_mps.size();
  if (cases.size() != expected) {
    throw InputError(store_->path() + ": a stored plant has " + std::to_string(cases.size()) +
                     " cases, the config " + std::to_string(expected));
  }
  return EvaluatePlantEconomics(costed_, capital_, r.key.cs_m, r.key.cd_m, cases);
}

Outcome PlantProblem::OutcomeOf(const PlantRecord& r) const {
  const size_t n = config_.wind_cases.mean_speeds_mps.size();
  Outcome o;
  o.objective = std::numeric_limits<double>::infinity();
  o.case_feasible.assign(n, false);
  o.case_value.assign(n, 0.0);
  if (!r.design_feasible) return o;
  const PlantEconomics e = EconomicsOf(r);
  const std::vector<CaseResult> cases = CaseResults(r);
  o.objective = e.lcoe_per_MWh;
  for (size_t k = 0; k < n; ++k) {
    o.case_feasible[k] = cases[k].feasible;
    o.case_value[k] = cases[k].avg_power_W;
  }
  return o;
}

const PlantEconomics* PlantProblem::EvaluatedEconomics(double cs_m, double cd_m) const {
  const auto it = economics_.find({cs_m, cd_m});
  return it == economics_.end() ? nullptr : &it->second;
}

std::vector<Outcome> PlantProblem::Evaluate(const std::vector<Eigen::VectorXd>& xs) {
  const std::string& hash = store_->hash();
  std::vector<PlantKey> keys;
  std::vector<bool> stored;
  for (const Eigen::VectorXd& x : xs) {
    keys.push_back({x(0), x(1), theta_max_deg_, omega_max_radps_});
    stored.push_back(store_->HasPlant(hash, keys.back()));
  }
  store_plants_(keys);
  std::vector<Outcome> out;
  for (size_t i = 0; i < keys.size(); ++i) {
    const std::optional<PlantRecord> r = store_->FindPlant(hash, keys[i]);
    if (!r) throw InputError(store_->path() + ": plant missing after its evaluation");
    if (!stored[i]) inner_solves_ += r->solves.size();
    out.push_back(OutcomeOf(*r));
    out.back().reused = stored[i];
    if (r->design_feasible) economics_[{keys[i].cs_m, keys[i].cd_m}] = EconomicsOf(*r);
  }
  return out;
}

}  // namespace fowtccd
