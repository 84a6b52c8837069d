// Writes docs/validation.md: fowtccd's reduced-order model against the
// OpenFAST-derived linear models (SS2py.mat and the ROSCO .lin set), wind by
// wind, the paper's LPV checks on all three sources, the generator-torque
// feedback removed from the OpenFAST models with the power optima it moves,
// and the optima of Problem (OC) replayed on the nonlinear ROM (core/replay).
//
//   validation_report --shared=../shared/data --out=docs/validation.md
//
// Run by scripts/make-validation-report.sh. The tables are computed here from
// the data; the prose between them interprets what the tables show.
#include <gflags/gflags.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "apps/common/lpv_source.h"
#include "core/io/matlab_lpv.h"
#include "core/io/openfast_lin.h"
#include "core/linear/linearize.h"
#include "core/linear/torque_feedback.h"
#include "core/lpv/validation.h"
#include "core/ocp/ceres_solver.h"
#include "core/ocp/ocp_problem.h"
#include "core/replay/replay.h"
#include "core/wind/turbulence.h"
#include "core/util/error.h"
#include "core/util/paths.h"

DEFINE_string(shared, "", "the shared data folder (default ../shared/data)");
DEFINE_string(out, "", "report path");

namespace fowtccd {
namespace {

constexpr double kDeg = 180.0 / M_PI;

std::string F(double v, int prec) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream o;
  o << std::fixed << std::setprecision(prec) << v;
  return o.str();
}

const LinearPoint* At(const LinearModelSet& s, double w) {
  for (const auto& p : s.points) {
    if (std::abs(p.wind_mps - w) < 1e-6) return &p;
  }
  return nullptr;
}

ModalSummary Modes5(const Eigen::MatrixXd& A) {
  return AnalyzeModes(A.topLeftCorner(5, 5));
}

std::string ChannelTable(const ValidationReport& r) {
  std::ostringstream o;
  o << "| channel | max error at left-out winds (dB) | at wind (m/s) | relative to the channel's own H-inf norm |\n"
       "|---|---|---|---|\n";
  for (const char* ch : {"gen_speed_radps/gen_torque_Nm", "gen_speed_radps/blade_pitch_rad",
                         "platform_pitch_rad/gen_torque_Nm",
                         "platform_pitch_rad/blade_pitch_rad"}) {
    double db = -1e300, w = 0, rel = 0;
    for (const HinfRow& h : r.hinf) {
      if (!h.training && h.channel == ch && h.hinf_err_db > db) {
        db = h.hinf_err_db, w = h.wind_mps, rel = h.hinf_rel;
      }
    }
    o << "| " << ch << " | " << F(db, 1) << " | " << F(w, 1) << " | " << F(rel, 3)
      << " |\n";
  }
  return o.str();
}

std::string WorstWinds(const ValidationReport& r) {
  std::vector<std::pair<double, double>> e;
  for (const HinfRow& h : r.hinf) {
    if (!h.training && h.channel == "gen_speed_radps/blade_pitch_rad") {
      e.push_back({h.hinf_err_db, h.wind_mps});
    }
  }
  std::sort(e.rbegin(), e.rend());
  std::ostringstream o;
  for (size_t k = 0; k < std::min<size_t>(3, e.size()); ++k) {
    o << (k ? ", " : "") << F(e[k].second, 1) << " m/s (" << F(e[k].first, 1) << " dB)";
  }
  return o.str();
}

// Problem (OC) on a wind case's mesh: nominal plant, 6 deg, no output
// bounds, the config's mesh and Ceres, as `fowtccd solve --case=N
// --theta-max-deg=6 --output-constraints=` runs it. Average power (W), NaN
// unless optimal.
double CasePower(const LinearModelSet& set, const StudyConfig& config, const WindOnMesh& mesh) {
  OcpOptions o = OcpOptionsFromConfig(config, 6.0, std::nullopt);
  o.output_bounds.clear();
  const OcpResult r = SolveWithCeres(OcpProblem(LpvModel::Build(set), mesh, o));
  return r.summary.status == OcpStatus::kOptimal ? r.summary.avg_power_W : NAN;
}

WindOnMesh CaseMesh(const StudyConfig& config, int index) {
  const WindSeries wind = GenerateRotorEffectiveWind(WindCaseOptions(config, index));
  const double horizon = std::min(config.wind_cases.horizon_s, wind.Duration());
  return ResampleWind(wind, config.solver.nodes, horizon, wind.t_s.front());
}

// A model set as the file holds it, opened, and the gains removed.
struct OpenFastModels {
  LinearModelSet shipped, opened;
  TorqueFeedbackReport removed;
};

OpenFastModels ReadOpenFast(const std::string& spec, const StudyConfig& config,
                            LinearModelSet shipped) {
  OpenFastModels m;
  m.shipped = std::move(shipped);
  m.opened = LoadModelSet(ParseLpvSource(spec), config, {}, &m.removed);
  return m;
}

std::string OpenLoopSection(const StudyConfig& config, const FowtModel& nominal_rom,
                            const LinearModelSet& rom, const OpenFastModels& mat,
                            const OpenFastModels& lin) {
  const TorqueFeedbackReport &km = mat.removed, &kl = lin.removed;
  std::ostringstream o;
  o << "## Open-loop models from OpenFAST/WEIS\n\n"
       "OpenFAST linearizes with ServoDyn's torque law closed (WEIS: the simple "
       "variable-speed law below rated; the ROSCO decks: ROSCO's torque law), so the "
       "A of both OpenFAST sources holds a feedback delta_tau = delta_tau_in + k "
       "delta_omega. fowtccd books power as eta tau_in omega, the torque *input* "
       "times speed, so on the models as shipped the optimizer drives the torque "
       "input to its bound while the hidden law cancels most of it. `lin:` and "
       "`mat:` sources are therefore opened by default "
       "(`core/linear/torque_feedback.h`): k per wind from the speed row and the "
       "file's own aerodynamic-torque output `AD RtAeroMxh` (N m), "
       "k = A[w,w] / B[w,tau] + C_Q[w] / N (N = 1, direct drive), then "
       "A <- A - B_tau k e_w^T, C <- C - D_tau k e_w^T. `--torque-feedback=keep` "
       "reads them as shipped. The LPV checks above are on the opened models "
       "(what `fowtccd validate-lpv` checks by default); the operating points and "
       "modes above are the files' own (the feedback does not change the "
       "operating points).\n\n"
       "### The feedback removed\n\n"
       "k and its ratio to ServoDyn's simple law 2 tau_o / omega_o (`fowtccd "
       "validate-lpv --source=mat:FILE|lin:DIR` writes k per wind to "
       "`torque_feedback.csv`):\n\n"
       "| wind m/s | SS2py k MN m s | SS2py k / (2 tau_o/omega_o) | .lin k MN m s | .lin k / (2 tau_o/omega_o) |\n"
       "|---|---|---|---|---|\n";
  auto cells = [&](const LinearModelSet& s, const TorqueFeedbackReport& k, double w) {
    for (size_t i = 0; i < s.points.size(); ++i) {
      const LinearPoint& p = s.points[i];
      if (std::abs(p.wind_mps - w) > 1e-6) continue;
      const double law = 2 * p.uop(s.InputIndex(kTorqueInputName)) /
                         p.xop(s.StateIndex(kSpeedStateName));
      const double g = k.points[i].gain_Nm_s_per_rad;
      return F(g / 1e6, 2) + " | " + F(g / law, 4);
    }
    return std::string("- | -");
  };
  for (double w : {3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 11.3, 11.4, 11.5, 12.0, 14.0,
                   18.0, 24.0, 25.0}) {
    o << "| " << F(w, 1) << " | " << cells(mat.shipped, km, w) << " | "
      << cells(lin.shipped, kl, w) << " |\n";
  }
  double mismatch = 0;
  for (const auto* k : {&km, &kl}) {
    for (const auto& p : k->points) mismatch = std::max(mismatch, p.drivetrain_mismatch);
  }
  o << "\nSS2py holds ServoDyn's simple law to 4 digits below rated (11.4 m/s is "
       "the transition to rated torque), none above; the ROSCO set the same law at "
       "5-6 m/s and ROSCO's steeper one at 7-10 m/s. The drivetrain check "
       "(B[w, wind/pitch] / D_Q = -B[w, tau] / N) holds within "
    << F(mismatch, 4)
    << " on both.\n\n"
       "### Power optima\n\n"
       "Problem (OC), nominal plant, Theta_max = 6 deg, no output bounds, the "
       "generated wind of each case; average generator power, MW. The ceiling "
       "is eta 1/2 rho A Cp_max <w^3> over the case's wind (Cp_max of the rotor "
       "table's interpolant, core/replay/replay.h); the rotor's kinetic energy at the speed bound adds at most "
       "~0.16 MW over 600 s.\n\n"
       "| case (mean wind) | ROM | SS2py opened | SS2py as shipped | .lin opened | .lin as shipped | rotor ceiling |\n"
       "|---|---|---|---|---|---|---|\n";
  for (int c = 1; c <= 4; ++c) {
    const WindOnMesh mesh = CaseMesh(config, c);
    o << "| " << c << " (" << F(config.wind_cases.mean_speeds_mps[c - 1], 0) << " m/s) | ";
    for (const LinearModelSet* s : {&rom, &mat.opened, &mat.shipped, &lin.opened, &lin.shipped}) {
      o << F(CasePower(*s, config, mesh) / 1e6, 3) << " | ";
    }
    const PowerCeiling ceiling = ComputePowerCeiling(
        nominal_rom.params(), CpMax(nominal_rom.rotor()).cp, mesh.w_mps,
        mesh.t_s(1) - mesh.t_s(0), 0.0);
    o << F(ceiling.aero_W / 1e6, 3) << " |\n";
  }
  o << "\nCommands (with `--torque-feedback=keep` for \"as shipped\"):\n\n"
       "```\n"
       "fowtccd solve --source=rom|mat:../shared/data/weis-lpv/SS2py.mat|"
       "lin:../shared/data/openfast-lin/iea15-umainesemi \\\n"
       "    --case=N --theta-max-deg=6 --output-constraints= [--torque-feedback=keep] --out=DIR\n"
       "```\n\n"
       "As shipped, both OpenFAST models book more power than the wind holds at "
       "8 m/s (above the ceiling). Opened, they stay below it; SS2py is within "
       "~2 % of the ROM at 4-8 m/s and ~5 % below it at 10 m/s, where the ROM's "
       "steady point at the same speed and pitch already makes 2.9 % more power "
       "(docs/model.md); the ROSCO set is within 2.5 % of SS2py at 4-8 m/s.\n";
  return o.str();
}

// One row of the replay table: the optimum of `problem` replayed on `rom`.
std::string ReplayRow(const std::string& label, const FowtModel& rom, double cp_max,
                      const OcpProblem& problem, bool plant_is_source) {
  const OcpResult r = SolveWithCeres(problem);
  const ReplayResult rp = ReplaySolution(rom, problem, r.z, plant_is_source);
  const PowerCeiling ceiling = ComputeCaseCeiling(rom.params(), cp_max, problem);
  const double p = r.summary.avg_power_W;
  std::ostringstream o;
  o << "| " << label << " | " << OcpStatusName(r.summary.status) << " | " << F(p / 1e6, 3)
    << " | " << F(rp.avg_power_W / 1e6, 3) << " | " << (rp.power_error >= 0 ? "+" : "")
    << F(100 * rp.power_error, 2) << " % | " << F(rp.max_gen_speed_radps, 4) << " | "
    << F(rp.max_platform_pitch_deg, 2) << " | " << F(rp.time_above_speed_s, 0) << " / "
    << F(rp.time_above_pitch_s, 0) << " | " << F(rp.max_twr_bs_fxt_N / 1e3, 0) << " | "
    << F(rp.max_twr_bs_myt_Nm / 1e6, 0) << " | " << F(ceiling.total_W() / 1e6, 2)
    << (p > ceiling.total_W() ? " (above)" : "") << " | " << ReplayVerdictName(rp.verdict)
    << " |\n";
  return o.str();
}

int DoMain() {
  const std::string shared = FLAGS_shared.empty() ? SharedDataDir() : FLAGS_shared;
  const StudyConfig config = LoadStudyConfig(DefaultConfigPath());
  const auto rotor = LoadRotorPerformance(config);
  const FowtModel rom(config, rotor, config.platform.nominal_column_spacing_m,
                      config.platform.nominal_column_diameter_m);
  const LinearModelSet rom_set = LoadModelSet(LpvSource{}, config, SourceOptions{});
  // As the files hold them (closed loop in the generator torque) and as
  // fowtccd reads them by default (opened).
  const std::string mat_path = shared + "/weis-lpv/SS2py.mat";
  const std::string lin_path = shared + "/openfast-lin/iea15-umainesemi";
  const OpenFastModels mat_models = ReadOpenFast("mat:" + mat_path, config, ReadWeisMat(mat_path));
  const OpenFastModels lin_models =
      ReadOpenFast("lin:" + lin_path, config, ReadLinFolder(lin_path, LinSelection::PaperDefault()));
  const LinearModelSet& mat = mat_models.shipped;
  const LinearModelSet& lin = lin_models.shipped;
  std::ostringstream o;
  o << "# Validation: fowtccd's reduced-order model vs OpenFAST\n\n"
       "Generated by `scripts/make-validation-report.sh` "
       "(`apps/tools/validation_report.cc`) from `../shared/data`; do not edit by "
       "hand. Nominal plant c_s = 51.75 m, c_d = 12.5 m. Sources:\n\n"
       "- **ROM**: fowtccd's own model (`docs/model.md`), trimmed and linearized.\n"
       "- **SS2py**: the WEIS/DTQP export `weis-lpv/SS2py.mat` (OpenFAST "
       "linearizations, 8 states incl. 3 hydrodynamic; 56 winds).\n"
       "- **.lin**: the ROSCO OpenFAST linearizations `openfast-lin/iea15-umainesemi` "
       "(106 states truncated to the paper's 5; 5-24 m/s).\n\n";
  o << "## Operating points\n\n"
       "Each cell: ROM / SS2py / .lin (`-` where a source has no model at that wind).\n\n"
       "| wind m/s | rotor speed rad/s | torque MN m | blade pitch deg | thrust kN | platform pitch deg | TwrBsFxt kN | TwrBsMyt MN m | TwrBsMxt MN m |\n"
       "|---|---|---|---|---|---|---|---|---|\n";
  auto cell = [&](const LinearPoint* p, const LinearModelSet& s, const char* what,
                  double scale, int prec) -> std::string {
    if (!p) return "-";
    if (std::string(what) == "torque") return F(p->uop(1) * scale, prec);
    if (std::string(what) == "pitch") return F(p->uop(2) * scale, prec);
    if (std::string(what) == "speed") return F(p->xop(s.StateIndex("gen_speed_radps")) * scale, prec);
    if (std::string(what) == "ptfm") return F(p->xop(s.StateIndex("platform_pitch_rad")) * scale, prec);
    const int i = s.OutputIndex(what);
    return i < 0 ? "-" : F(p->yop(i) * scale, prec);
  };
  for (double w : {3.0, 5.0, 6.0, 8.0, 10.0, 11.0, 12.0, 13.0, 14.0, 16.0, 18.0, 20.0, 22.0, 24.0, 25.0}) {
    const LinearPoint *a = At(rom_set, w), *b = At(mat, w), *c = At(lin, w);
    auto three = [&](const char* what, double scale, int prec) {
      return cell(a, rom_set, what, scale, prec) + " / " + cell(b, mat, what, scale, prec) +
             " / " + cell(c, lin, what, scale, prec);
    };
    o << "| " << F(w, 0) << " | " << three("speed", 1, 3) << " | " << three("torque", 1e-6, 2)
      << " | " << three("pitch", kDeg, 2) << " | " << three("rotor_thrust_N", 1e-3, 0)
      << " | " << three("ptfm", kDeg, 2) << " | " << three("twr_bs_fxt_N", 1e-3, 0)
      << " | " << three("twr_bs_myt_Nm", 1e-6, 0) << " | " << three("twr_bs_mxt_Nm", 1e-6, 1)
      << " |\n";
  }
  o << "\n## Platform-pitch and tower modes (damped frequencies of the 5-state A)\n\n"
       "| wind m/s | pitch Hz ROM / SS2py / .lin | pitch period s (ROM) | tower FA Hz ROM / SS2py / .lin |\n"
       "|---|---|---|---|\n";
  for (double w : {5.0, 8.0, 10.0, 12.0, 14.0, 18.0, 24.0}) {
    const LinearPoint *a = At(rom_set, w), *b = At(mat, w), *c = At(lin, w);
    auto f = [&](const LinearPoint* p, bool tower) {
      if (!p) return std::string("-");
      const ModalSummary m = Modes5(p->A);
      return F(tower ? m.tower_fa_freq_hz : m.platform_pitch_freq_hz, 4);
    };
    o << "| " << F(w, 0) << " | " << f(a, false) << " / " << f(b, false) << " / "
      << f(c, false) << " | " << F(1 / Modes5(a->A).platform_pitch_freq_hz, 1) << " | "
      << f(a, true) << " / " << f(b, true) << " / " << f(c, true) << " |\n";
  }
  o << "\n### What the differences are and why\n\n"
       "- **Above rated** the ROM's blade pitch is within ~0.2 deg of both OpenFAST "
       "sources and its aerodynamic thrust within ~2 %: the rotor table and the "
       "schedule agree.\n"
       "- **Near rated (8-11 m/s)** the ROM's schedule has peak shaving "
       "(`data/iea15_peak_shaving.txt`, docs/model.md): ROSCO's minimum blade pitch "
       "from the deck's DISCON everywhere and, from 8 to 10.7 m/s, SS2py's own rotor "
       "speed and pitch, because the DISCON table alone leaves the 10 m/s thrust 17 % "
       "above OpenFAST's. At 10 m/s the ROM's thrust and platform pitch are therefore "
       "within 5 % and 0.2 deg of SS2py's. Between 10.7 m/s and rated only ROSCO's "
       "minimum pitch applies, so 11 m/s is the ROM's largest thrust (2.0 MN) while "
       "SS2py dips there (its speed drops ~5 %).\n"
       "- **Low wind (3-6 m/s)**: the ROM holds the 5 rpm minimum speed with "
       "Cp-maximizing pitch; both OpenFAST models run below 5 rpm at 3-6 m/s (their "
       "controllers have no speed floor), so rotor speeds and torques differ "
       "there; the ROM's "
       "rotor table is extrapolated below ~4.4 m/s.\n"
       "- **Platform pitch above rated** is 0.4-0.7 deg lower in the ROM: its "
       "pitch stiffness is slightly higher and it lacks the tilted rotor's "
       "aerodynamic tilt moment and in-plane force.\n"
       "- **TwrBsMyt**: the ROM carries thrust, tower drag, weight and inertia "
       "of tower + RNA; it agrees with OpenFAST to within the static-pitch "
       "difference.\n"
       "- **TwrBsMxt**: in the planar ROM it is the drivetrain reaction "
       "(= generator torque, 19.6 MN m above rated). OpenFAST's value also "
       "contains other side-side moments and grows with wind (38-51 MN m above "
       "rated in SS2py), which is why the paper's 32,000 kN m bound cannot be "
       "applied to the OpenFAST models as it is to the ROM.\n"
       "- **Modes**: the ROM's platform-pitch frequency is within ~10 % of "
       "OpenFAST's at every wind (the table). Its tower mode is higher (0.52 vs "
       "0.41-0.45 "
       "Hz): ElastoDyn also carries the RNA's rotational inertia at the tower top "
       "and the second tower mode.\n\n";

  o << "## LPV checks (P1-P6)\n\n"
       "`fowtccd validate-lpv` on each source: alternate-point PCHIP (train on every "
       "other wind, predict the rest), H-infinity error of the predicted models. "
       "The OpenFAST models are opened (the torque feedback removed, see "
       "\"Open-loop models from OpenFAST/WEIS\").\n\n";
  const ValidationReport rr = ValidateLpv(rom_set, &rom);
  const ValidationReport rm = ValidateLpv(mat_models.opened, nullptr);
  const ValidationReport rl = ValidateLpv(lin_models.opened, nullptr);
  for (const auto* r : {&rr, &rm, &rl}) {
    const char* name = r == &rr ? "ROM" : r == &rm ? "SS2py.mat" : "ROSCO .lin set";
    o << "### " << name << "\n\n"
      << "- P1: " << r->n_models << " models, identical structure.\n"
      << "- P2: " << r->sparsity.nonzero_union << " of " << r->sparsity.entries
      << " entries of A, B, C, D are nonzero at some wind; " << r->sparsity.mismatch()
      << " change pattern across winds.\n"
      << "- P3: " << r->p3_kind << " = " << F(r->p3_max, 6) << " (worst at "
      << F(r->p3_worst_wind_mps, 1) << " m/s).\n"
      << "- P5, largest left-out errors of (gen speed, blade pitch): "
      << WorstWinds(*r) << ".\n\n"
      << ChannelTable(*r) << "\n";
  }
  const TimeDomainResult td = TimeDomainCheck(rom, LpvModel::Build(rom_set));
  o << "### P6: time domain (ROM)\n\n"
       "Step-like wind 8, 10, 12, 14, 16, 17 m/s (100 s each, 5 s ramps; w_avg = "
    << F(td.w_avg_mps, 2)
    << " m/s), inputs = the trimmed schedule u_o(w(t)) plus 2 % torque and 0.5 deg "
       "pitch sinusoids; nonlinear ROM vs LPV vs the LTI model at w_avg, RK4 at "
       "0.02 s.\n\n"
       "| error vs nonlinear | LPV | LTI at w_avg |\n|---|---|---|\n"
    << "| platform pitch RMS (deg) | " << F(td.pitch_rms_lpv * kDeg, 4) << " | "
    << F(td.pitch_rms_lti * kDeg, 4) << " |\n"
    << "| platform pitch max (deg) | " << F(td.pitch_max_lpv * kDeg, 4) << " | "
    << F(td.pitch_max_lti * kDeg, 4) << " |\n"
    << "| generator speed RMS (rad/s) | " << F(td.speed_rms_lpv, 5) << " | "
    << F(td.speed_rms_lti, 5) << " |\n"
    << "| generator speed max (rad/s) | " << F(td.speed_max_lpv, 5) << " | "
    << F(td.speed_max_lti, 5) << " |\n\n";
  const auto plant = PlantDirectionCheck(config, rotor, 12.0, PlantInterpolation::kLinear, 25);
  double max_rel = 0, sum_rel = 0;
  for (const auto& p : plant) max_rel = std::max(max_rel, p.hinf_rel), sum_rel += p.hinf_rel;
  o << "### Plant direction (ROM, 12 m/s)\n\n"
    << plant.size() / 4
    << " plant designs at the centres of feasible cells of the 7 x 7 grid, bilinear "
       "interpolation vs direct linearization: mean relative H-infinity error "
    << F(plant.empty() ? 0 : sum_rel / plant.size(), 4) << ", max " << F(max_rel, 4)
    << " over the four channels. The paper reports ~1e-5 dB for its OpenFAST "
       "grid; the ROM's pitch mode moves more with c_d across a 3 m cell, so its "
       "bilinear error is larger; `--plant-interp=cubic` is the smooth option.\n\n";
  o << OpenLoopSection(config, rom, rom_set, mat_models, lin_models);

  // The optima replayed on the nonlinear ROM (docs/ocp.md, "Replay").
  const OcpOptions oo = OcpOptionsFromConfig(config);
  const double cp_max = CpMax(*rotor).cp;
  const LpvModel rom_lpv = LpvModel::Build(rom_set);
  auto case_wind = [&](int c) {
    const WindSeries w = GenerateRotorEffectiveWind(WindCaseOptions(config, c));
    return ResampleWind(w, config.solver.nodes,
                        std::min(config.wind_cases.horizon_s, w.Duration()), w.t_s.front());
  };
  o << "\n## Replay of the optima on the nonlinear ROM\n\n"
       "Problem (OC) solved with Ceres at the nominal plant, Theta_max = "
    << F(oo.theta_max_rad * kDeg, 0)
    << " deg, the config's output bounds, for each wind case (`fowtccd solve --case=N "
       "--theta-max-deg=6`), and the optimum's controls replayed open loop on the "
       "nonlinear ROM in the same wind (`core/replay/replay.h`; definitions, thresholds "
       "and the power ceiling in docs/ocp.md). Maxima from t = "
    << F(oo.bounds_start_s, 0)
    << " s on; time above a bound counts beyond 0.1 % of omega_max or 0.05 deg. "
       "The last rows are the WEIS export's optimum of case 3 without output bounds, "
       "as shipped (`--source=mat:../shared/data/weis-lpv/SS2py.mat --case=3 "
       "--theta-max-deg=6 --output-constraints= --torque-feedback=keep`) and opened "
       "(the default, without `--torque-feedback=keep`), replayed on the nominal ROM.\n\n"
       "| case | status | optimum MW | replayed MW | error | max speed rad/s | max pitch deg "
       "| s above speed / pitch | max shear kN | max moment MN m | ceiling MW | verdict |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (int c = 1; c <= static_cast<int>(config.wind_cases.mean_speeds_mps.size()); ++c) {
    const OcpProblem problem(rom_lpv, case_wind(c), oo);
    o << ReplayRow(std::to_string(c) + " (" + F(config.wind_cases.mean_speeds_mps[c - 1], 0) +
                       " m/s)",
                   rom, cp_max, problem, true);
  }
  OcpOptions unbounded = oo;
  unbounded.output_bounds.clear();
  const LpvModel mat_lpv = LpvModel::Build(mat);
  const LpvModel opened_lpv = LpvModel::Build(mat_models.opened);
  o << ReplayRow("3, SS2py.mat as shipped", rom, cp_max,
                 OcpProblem(mat_lpv, case_wind(3), unbounded), false)
    << ReplayRow("3, SS2py.mat opened", rom, cp_max,
                 OcpProblem(opened_lpv, case_wind(3), unbounded), false)
    << "\n";
  std::ofstream out(FLAGS_out);
  out << o.str();
  if (!out) throw InputError(FLAGS_out + ": cannot write");
  std::cout << "wrote " << FLAGS_out << "\n";
  return 0;
}

}  // namespace
}  // namespace fowtccd

int main(int argc, char** argv) {
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  try {
    if (FLAGS_out.empty()) throw fowtccd::InputError("--out is required");
    return fowtccd::DoMain();
  } catch (const std::exception& e) {
    std::cerr << "validation_report: " << e.what() << "\n";
    return 1;
  }
}
