// fowtccd validate-lpv and fowtccd lpv-eval.
#include <iostream>
#include <sstream>

#include "apps/common/lpv_source.h"
#include "apps/fowtccd/cli_common.h"
#include "apps/fowtccd/commands.h"
#include "core/lpv/validation.h"
#include "core/util/error.h"
#include "core/util/staged_output.h"

DEFINE_double(wind, 0.0, "wind speed, m/s, required");

namespace fowtccd::cli {

namespace {

nlohmann::json MatrixJson(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < m.rows(); ++i) {
    std::vector<double> r(m.cols());
    for (int j = 0; j < m.cols(); ++j) r[j] = m(i, j);
    rows.push_back(r);
  }
  return rows;
}

std::vector<double> Vec(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

// hinf.csv, transfer_functions.csv and alternate_points.csv of a report.
void AddValidationTables(const ValidationReport& rep, StagedOutput* out) {
  std::ostringstream h;
  h << "wind_mps,channel,hinf_err,hinf_err_db,hinf_rel,omega_radps,training\n";
  for (const HinfRow& r : rep.hinf) {
    h << Csv(r.wind_mps) << "," << r.channel << "," << Csv(r.hinf_err) << ","
      << Csv(r.hinf_err_db) << "," << Csv(r.hinf_rel) << "," << Csv(r.omega_radps)
      << "," << (r.training ? 1 : 0) << "\n";
  }
  out->Add("hinf.csv", h.str());
  std::ostringstream fr;
  fr << "wind_mps,channel,omega_radps,mag_true,mag_lpv\n";
  for (const ResponseRow& r : rep.responses) {
    fr << Csv(r.wind_mps) << "," << r.channel << "," << Csv(r.omega_radps) << ","
       << Csv(r.mag_true) << "," << Csv(r.mag_lpv) << "\n";
  }
  out->Add("transfer_functions.csv", fr.str());
  std::ostringstream a;
  a << "wind_mps,quantity,truth,predicted,abs_err\n";
  for (const AlternateRow& r : rep.alternate) {
    a << Csv(r.wind_mps) << "," << r.quantity << "," << Csv(r.truth) << ","
      << Csv(r.predicted) << "," << Csv(std::abs(r.predicted - r.truth)) << "\n";
  }
  out->Add("alternate_points.csv", a.str());
}

}  // namespace

int RunLpvEval() {
  const StudyConfig config = LoadConfigFromFlags();
  const LpvSource src = SourceFromFlags();
  StagedOutput out(OutFromFlags());
  if (!FlagGiven("wind")) throw InputError("--wind=W (m/s) is required");
  // The config's linearization winds are at most 80 m/s; a wind far beyond
  // the models' range is no question an LPV model answers (1e308 gave ~1e307).
  constexpr double kMaxWindMps = 80;
  if (!(FLAGS_wind > 0) || !(FLAGS_wind <= kMaxWindMps)) {
    throw FlagError("wind", "expected a speed in (0, " + Num(kMaxWindMps) + "] m/s, got " + Num(FLAGS_wind));
  }
  const SourceOptions so = SourceOptionsFromFlags(config, src);
  const LpvOptions lo = LpvOptionsFromFlags();
  TorqueFeedbackReport removed;
  const LpvModel lpv = LpvModel::Build(LoadModelSet(src, config, so, &removed), lo);
  Eigen::VectorXd dxop;
  const LinearPoint p = lpv.Evaluate(FLAGS_wind, &dxop);
  const LinearModelSet& t = lpv.training();
  nlohmann::json j = {
      {"source", src.Describe()},
      {"wind_mps", FLAGS_wind},
      {"extrapolated", FLAGS_wind < lpv.min_wind() || FLAGS_wind > lpv.max_wind()},
      {"extrapolation", ExtrapolationName(lo.extrapolation)},
      {"training_winds_mps", t.winds()},
      {"states", t.state_names},
      {"inputs", t.input_names},
      {"outputs", t.output_names},
      {"A", MatrixJson(p.A)},
      {"B", MatrixJson(p.B)},
      {"C", MatrixJson(p.C)},
      {"D", MatrixJson(p.D)},
      {"xop", Vec(p.xop)},
      {"uop", Vec(p.uop)},
      {"yop", Vec(p.yop)},
      {"dxop_dw", Vec(dxop)},
      {"torque_feedback", TorqueFeedbackJson(src, so, removed)}};
  if (so.plant) {
    j["column_spacing_m"] = so.plant->first;
    j["column_diameter_m"] = so.plant->second;
    j["plant_interpolation"] = FLAGS_plant_interp;
  }
  out.Add("lpv_model.json", j.dump(2) + "\n");
  out.Commit();
  return 0;
}

int RunValidateLpv() {
  const StudyConfig config = LoadConfigFromFlags();
  const LpvSource src = SourceFromFlags();
  StagedOutput out(OutFromFlags());
  const SourceOptions so = SourceOptionsFromFlags(config, src);  // nominal design
  ValidationOptions vo;
  vo.lpv = LpvOptionsFromFlags();
  TorqueFeedbackReport removed;
  const LinearModelSet set = LoadModelSet(src, config, so, &removed);
  std::unique_ptr<FowtModel> rom;
  if (src.kind == LpvSource::Kind::kRom) {
    rom = std::make_unique<FowtModel>(config, LoadRotorPerformance(config),
                                      config.platform.nominal_column_spacing_m,
                                      config.platform.nominal_column_diameter_m);
  }
  const ValidationReport rep = ValidateLpv(set, rom.get(), vo);

  AddValidationTables(rep, &out);
  if (!removed.points.empty()) {
    std::ostringstream k;
    k << "wind_mps,gain_Nm_s_per_rad,drivetrain_mismatch\n";
    for (const TorqueFeedbackPoint& p : removed.points) {
      k << Csv(p.wind_mps) << "," << Csv(p.gain_Nm_s_per_rad) << ","
        << Csv(p.drivetrain_mismatch) << "\n";
    }
    out.Add("torque_feedback.csv", k.str());
  }

  nlohmann::json by_channel = nlohmann::json::object();
  for (const HinfRow& r : rep.hinf) {
    if (r.training) continue;
    auto& e = by_channel[r.channel];
    if (e.is_null() || r.hinf_err_db > e["max_hinf_err_db"].get<double>()) {
      e = {{"max_hinf_err_db", r.hinf_err_db}, {"worst_wind_mps", r.wind_mps},
           {"max_hinf_rel", r.hinf_rel}};
    }
  }
  nlohmann::json summary = {
      {"source", src.Describe()},
      {"n_models", rep.n_models},
      {"wind_range_mps", {set.points.front().wind_mps, set.points.back().wind_mps}},
      {"n_states", set.num_states()},
      {"p1_structure", "identical at every wind"},
      {"sparsity_mismatch", rep.sparsity.mismatch()},
      {"sparsity", {{"entries", rep.sparsity.entries},
                    {"nonzero_union", rep.sparsity.nonzero_union},
                    {"nonzero_at_every_wind", rep.sparsity.nonzero_all}}},
      {"p3_kind", rep.p3_kind},
      {"p3_max", rep.p3_max},
      {"p3_worst_wind_mps", rep.p3_worst_wind_mps},
      {"max_hinf_err_db", rep.max_hinf_err_db},
      {"worst_wind_mps", rep.worst_wind_mps},
      {"worst_channel", rep.worst_channel},
      {"hinf_by_channel", by_channel},
      {"extrapolation", FLAGS_extrapolation},
      {"torque_feedback", TorqueFeedbackJson(src, so, removed)}};
  if (rom) {
    const LpvModel lpv = LpvModel::Build(set, vo.lpv);
    const TimeDomainResult td = TimeDomainCheck(*rom, lpv);
    std::ostringstream t;
    t << "t_s,wind_mps,platform_pitch_rad_nonlinear,platform_pitch_rad_lpv,"
         "platform_pitch_rad_lti,gen_speed_radps_nonlinear,gen_speed_radps_lpv,"
         "gen_speed_radps_lti\n";
    for (size_t k = 0; k < td.t.size(); ++k) {
      t << Csv(td.t[k]) << "," << Csv(td.wind[k]) << "," << Csv(td.pitch_nl[k])
        << "," << Csv(td.pitch_lpv[k]) << "," << Csv(td.pitch_lti[k]) << ","
        << Csv(td.speed_nl[k]) << "," << Csv(td.speed_lpv[k]) << ","
        << Csv(td.speed_lti[k]) << "\n";
    }
    out.Add("time_domain.csv", t.str());
    summary["time_domain"] = {
        {"w_avg_mps", td.w_avg_mps},
        {"platform_pitch_rms_err_rad", {{"lpv", td.pitch_rms_lpv}, {"lti", td.pitch_rms_lti}}},
        {"platform_pitch_max_err_rad", {{"lpv", td.pitch_max_lpv}, {"lti", td.pitch_max_lti}}},
        {"gen_speed_rms_err_radps", {{"lpv", td.speed_rms_lpv}, {"lti", td.speed_rms_lti}}},
        {"gen_speed_max_err_radps", {{"lpv", td.speed_max_lpv}, {"lti", td.speed_max_lti}}}};
    const auto plant = PlantDirectionCheck(config, LoadRotorPerformance(config), 12.0,
                                           PlantInterpolation::kLinear, 25);
    std::ostringstream pc;
    pc << "column_spacing_m,column_diameter_m,channel,hinf_err,hinf_err_db,hinf_rel\n";
    double sum_db = 0, max_rel = 0;
    for (const PlantCheckRow& r : plant) {
      pc << Csv(r.column_spacing_m) << "," << Csv(r.column_diameter_m) << ","
         << r.channel << "," << Csv(r.hinf_err) << "," << Csv(r.hinf_err_db) << ","
         << Csv(r.hinf_rel) << "\n";
      sum_db += r.hinf_err_db;
      max_rel = std::max(max_rel, r.hinf_rel);
    }
    out.Add("plant_hinf.csv", pc.str());
    summary["plant_direction"] = {
        {"wind_mps", 12.0},
        {"n_points", plant.size() / 4},
        {"mean_hinf_err_db", plant.empty() ? 0.0 : sum_db / plant.size()},
        {"max_hinf_rel", max_rel}};
  }
  out.Add("summary.json", SummaryText(summary));
  out.Commit();
  std::cerr << "fowtccd validate-lpv: " << rep.n_models << " models; max H-inf "
            << "error " << rep.max_hinf_err_db << " dB at " << rep.worst_wind_mps
            << " m/s (" << rep.worst_channel << ")\n";
  if (!removed.points.empty()) std::cerr << "fowtccd validate-lpv: " << removed.BriefReport() << "\n";
  return 0;
}

}  // namespace fowtccd::cli
