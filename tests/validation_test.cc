// LPV validation: H-infinity sweep on analytic systems, and P1-P6 on the ROM
// and on the real OpenFAST data.
#include "core/lpv/validation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/io/matlab_lpv.h"
#include "core/io/openfast_lin.h"
#include "tests/test_util.h"

namespace fowtccd {
namespace {

TEST(Hinf, FirstOrderSystemPeaksAtDc) {
  Eigen::MatrixXd A(1, 1), B(1, 1), Z = Eigen::MatrixXd::Zero(1, 1);
  A << -2.0;
  B << 3.0;  // G = 3 / (s + 2), ||G||_inf = 1.5 at omega -> 0
  const HinfResult h = HinfDistance(A, B, A, Z, 0, 0);
  EXPECT_NEAR(h.norm, 1.5, 1e-6);
  EXPECT_NEAR(h.reference, 1.5, 1e-6);
}

TEST(Hinf, RefinementFindsALightlyDampedPeak) {
  // x'' + 2 zeta w x' + w^2 x = u: peak |G| = 1 / (2 zeta w^2 sqrt(1 - zeta^2))
  // at w sqrt(1 - 2 zeta^2).
  const double w = 0.7, z = 0.01;
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << -2 * z * w, -w * w, 1, 0;
  B << 1, 0;
  SweepOptions coarse;
  coarse.points = 60;  // far too coarse alone for a 1 % damped peak
  const HinfResult h = HinfDistance(A, B, A, Eigen::MatrixXd::Zero(2, 1), 1, 0, coarse);
  const double peak = 1 / (2 * z * w * w * std::sqrt(1 - z * z));
  EXPECT_NEAR(h.norm, peak, 1e-6 * peak);
  EXPECT_NEAR(h.omega_radps, w * std::sqrt(1 - 2 * z * z), 1e-5);
}

class RomValidation : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const StudyConfig& c = testing::DefaultConfig();
    rotor_ = LoadRotorPerformance(c);
    model_ = new FowtModel(c, rotor_, 51.75, 12.5);
    set_ = new LinearModelSet(*DesignModelSet(BuildDesign(c, rotor_, 51.75, 12.5), "rom"));
    report_ = new ValidationReport(ValidateLpv(*set_, model_));
  }
  static void TearDownTestSuite() {
    delete report_;
    delete set_;
    delete model_;
  }
  static std::shared_ptr<const RotorPerformance> rotor_;
  static FowtModel* model_;
  static LinearModelSet* set_;
  static ValidationReport* report_;
};
std::shared_ptr<const RotorPerformance> RomValidation::rotor_;
FowtModel* RomValidation::model_ = nullptr;
LinearModelSet* RomValidation::set_ = nullptr;
ValidationReport* RomValidation::report_ = nullptr;

TEST_F(RomValidation, TrainingWindsHaveNoErrorLeftOutOnesDo) {
  const ValidationReport& r = *report_;
  EXPECT_EQ(r.n_models, 23);
  EXPECT_EQ(r.hinf.size(), 23u * 4);
  double max_training_rel = 0, max_left_out_rel = 0;
  for (const HinfRow& h : r.hinf) {
    (h.training ? max_training_rel : max_left_out_rel) =
        std::max(h.training ? max_training_rel : max_left_out_rel, h.hinf_rel);
  }
  EXPECT_LE(max_training_rel, 1e-12);
  EXPECT_GT(max_left_out_rel, 1e-4);
  EXPECT_EQ(r.sparsity.mismatch(), 0);  // the ROM's pattern is fixed
}

// The transfer functions written beside the H-infinity errors are those two
// models: at every frequency | |G_true| - |G_lpv| | <= |G_true - G_lpv| <=
// the H-infinity error (found on a finer grid; 1 % for the grids'
// difference), and the largest |G_true| is the channel's own norm (to the
// 200-point grid's resolution).
TEST_F(RomValidation, TransferFunctionsAreTheModelsTheErrorCompares) {
  const ValidationReport& r = *report_;
  EXPECT_EQ(r.responses.size(), 11u * 4 * kResponsePoints);  // left-out winds x channels
  for (const HinfRow& h : r.hinf) {
    if (h.training) continue;
    double gap = 0, peak = 0;
    int n = 0;
    for (const ResponseRow& f : r.responses) {
      if (f.wind_mps != h.wind_mps || f.channel != h.channel) continue;
      ++n;
      gap = std::max(gap, std::abs(f.mag_true - f.mag_lpv));
      peak = std::max(peak, f.mag_true);
    }
    EXPECT_EQ(n, kResponsePoints) << h.wind_mps << " " << h.channel;
    EXPECT_LE(gap, 1.01 * h.hinf_err + 1e-300) << h.wind_mps << " " << h.channel;
    if (h.hinf_rel > 0) {
      // 200 points resolve a lightly damped peak to within ~6 % (measured).
      const double norm = h.hinf_err / h.hinf_rel;
      EXPECT_LE(peak, 1.01 * norm) << h.wind_mps << " " << h.channel;
      EXPECT_GE(peak, 0.9 * norm) << h.wind_mps << " " << h.channel;
    }
  }
}

TEST_F(RomValidation, LargestErrorsAtRegionChanges) {
  // gen speed / blade pitch: the worst left-out wind is in the transition
  // region (the paper: 8-12 m/s), not far above rated.
  double worst = -1e300, at = 0;
  for (const HinfRow& h : report_->hinf) {
    if (!h.training && h.channel == "gen_speed_radps/blade_pitch_rad" &&
        h.hinf_err_db > worst) {
      worst = h.hinf_err_db, at = h.wind_mps;
    }
  }
  EXPECT_GE(at, 8.0);
  EXPECT_LE(at, 12.0);
}

TEST_F(RomValidation, StationarityExactAtTrainingWinds) {
  // P3 at the training winds themselves: the trims are exact.
  const LpvModel lpv = LpvModel::Build(*set_);
  for (const LinearPoint& p : set_->points) {
    const LinearPoint q = lpv.Evaluate(p.wind_mps);
    double xdot[kNumStates];
    const double u[2] = {q.uop(1), q.uop(2)};
    model_->Evaluate(q.xop.data(), u, p.wind_mps, xdot, static_cast<double*>(nullptr));
    for (double v : xdot) EXPECT_LE(std::abs(v), 1e-9);
  }
  EXPECT_GT(report_->p3_max, 0.0);  // between winds the kinks show
}

TEST_F(RomValidation, LpvTracksNonlinearModelBetterThanLti) {
  const TimeDomainResult td = TimeDomainCheck(*model_, LpvModel::Build(*set_));
  EXPECT_NEAR(td.w_avg_mps, 12.8333, 1e-3);
  EXPECT_LT(td.pitch_rms_lpv, 0.2 * td.pitch_rms_lti);
  EXPECT_LT(td.speed_rms_lpv, 0.2 * td.speed_rms_lti);
  EXPECT_LT(td.pitch_max_lpv, 0.2 * M_PI / 180 * 5);  // under 1 deg
  EXPECT_EQ(td.t.size(), 1201u);                       // 0.5 s samples
}

TEST(PlantDirection, InterpolatedModelsCloseToDirectLinearization) {
  const StudyConfig& c = testing::DefaultConfig();
  const auto rows = PlantDirectionCheck(c, LoadRotorPerformance(c), 12.0,
                                        PlantInterpolation::kLinear, 25);
  EXPECT_GE(rows.size(), 4u * 20);
  for (const auto& r : rows) EXPECT_LT(r.hinf_rel, 0.5) << r.channel;
}

TEST(RealData, LinSetLargestErrorsAtRegionChanges) {
  FOWTCCD_REQUIRE_SHARED(dir, "openfast-lin/iea15-umainesemi");
  const LinearModelSet set = ReadLinFolder(dir, LinSelection::PaperDefault());
  const ValidationReport r = ValidateLpv(set, nullptr);
  // FACTS.md: alternate-point PCHIP on this set has the largest (gen speed,
  // blade pitch) errors at 6 and 10 m/s, i.e. at region changes; every
  // left-out model above 12 m/s is predicted better than those two.
  std::vector<std::pair<double, double>> err;  // (db, wind)
  for (const HinfRow& h : r.hinf) {
    if (!h.training && h.channel == "gen_speed_radps/blade_pitch_rad") {
      err.push_back({h.hinf_err_db, h.wind_mps});
    }
  }
  std::sort(err.rbegin(), err.rend());
  ASSERT_GE(err.size(), 3u);
  EXPECT_EQ(std::min(err[0].second, err[1].second), 6.0);
  EXPECT_EQ(std::max(err[0].second, err[1].second), 10.0);
  for (size_t k = 2; k < err.size(); ++k) EXPECT_LT(err[k].first, err[1].first);
}

TEST(RealData, Ss2pyValidates) {
  FOWTCCD_REQUIRE_SHARED(path, "weis-lpv/SS2py.mat");
  const ValidationReport r = ValidateLpv(ReadWeisMat(path), nullptr);
  EXPECT_EQ(r.n_models, 56);
  EXPECT_GT(r.sparsity.mismatch(), 0);  // some entries switch on near rated
  EXPECT_LT(r.p3_max, 1e-2);            // rate operating points stay ~0
  EXPECT_GE(r.worst_wind_mps, 9.0);     // worst prediction near rated
  EXPECT_LE(r.worst_wind_mps, 12.0);
}

}  // namespace
}  // namespace fowtccd
