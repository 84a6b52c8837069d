// Trim of the nominal design against the acceptance figures and the
// OpenFAST-derived operating points.
#include "core/model/trim.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/io/matlab_lpv.h"
#include "core/linear/linearize.h"
#include "tests/test_util.h"

namespace fowtccd {
namespace {

constexpr double kDeg = M_PI / 180;

class NominalTrim : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const StudyConfig& c = testing::DefaultConfig();
    model_ = new FowtModel(c, LoadRotorPerformance(c), 51.75, 12.5);
  }
  static void TearDownTestSuite() { delete model_; }
  static OperatingPoint At(double w) {
    const TrimResult t = Trim(*model_, w);
    EXPECT_TRUE(t.ok) << t.message;
    return t.point;
  }
  static FowtModel* model_;
};
FowtModel* NominalTrim::model_ = nullptr;

TEST_F(NominalTrim, EveryPointIsStationary) {
  for (double w = 3; w <= 25; w += 0.5) {
    const OperatingPoint op = At(w);
    double xdot[kNumStates];
    model_->Evaluate(op.x.data(), op.u.data(), w, xdot,
                     static_cast<double*>(nullptr));
    for (double v : xdot) EXPECT_LE(std::abs(v), 1e-9) << "w=" << w;
    EXPECT_LE(op.residual, 1e-9);
  }
}

TEST_F(NominalTrim, RatedPowerAndSpeedLimits) {
  const double rated_wind = RatedWindSpeed(*model_);
  EXPECT_GT(rated_wind, 10.3);  // FACTS: rated ~10.6-10.7; ROSCO 10.74
  EXPECT_LT(rated_wind, 11.3);
  const double rated = model_->config().schedule.rated_gen_speed_radps;
  for (double w = 3; w <= 25; w += 0.25) {
    const OperatingPoint op = At(w);
    EXPECT_LE(op.x[kGenSpeed], rated * (1 + 1e-12)) << w;
    EXPECT_GE(op.x[kGenSpeed], 0.523598775 * (1 - 1e-12)) << w;
    EXPECT_GE(op.u[kGenTorque], 0) << w;
    if (w >= rated_wind + 1e-6) {
      EXPECT_NEAR(op.y[kOutGenPower], 15e6, 0.005 * 15e6) << w;
      EXPECT_EQ(op.region, Region::kAboveRated) << w;
    } else {
      EXPECT_LT(op.y[kOutGenPower], 15e6 * (1 + 1e-9)) << w;
    }
  }
}

TEST_F(NominalTrim, RegionsInScheduleOrder) {
  const StudyConfig& c = model_->config();
  EXPECT_EQ(At(4).region, Region::kMinSpeed);
  // TSR tracking between the minimum speed and the table's speed limit.
  EXPECT_EQ(At(7.6).region, Region::kBelowRated);
  EXPECT_NEAR(At(7.6).y[kOutTsr], 9.0, 1e-9);
  EXPECT_DOUBLE_EQ(At(7.6).u[kBladePitch], ScheduleMinBladePitch(c, 7.6));
  // Peak shaving: speed at the limit, pitch at the minimum, below rated.
  for (double w : {9.0, 10.0}) {
    const OperatingPoint op = At(w);
    EXPECT_EQ(op.region, Region::kTransition) << w;
    EXPECT_NEAR(op.x[kGenSpeed], ScheduleSpeedLimit(c, w), 1e-12) << w;
    EXPECT_NEAR(op.u[kBladePitch], ScheduleMinBladePitch(c, w), 1e-12) << w;
    EXPECT_LT(op.u[kGenTorque], RatedGenTorque(c)) << w;
  }
  EXPECT_EQ(At(15).region, Region::kAboveRated);
}

// Without a peak-shaving table (no limits) the schedule is the standard one:
// TSR tracking at fine pitch up to rated speed.
TEST(Trim, EmptyTableIsTheStandardSchedule) {
  StudyConfig c = testing::DefaultConfig();
  c.schedule.peak_shaving = PeakShavingTable{};
  const FowtModel m(c, LoadRotorPerformance(c), 51.75, 12.5);
  const TrimResult t = Trim(m, 9.0);
  ASSERT_TRUE(t.ok) << t.message;
  EXPECT_EQ(t.point.region, Region::kBelowRated);
  EXPECT_NEAR(t.point.y[kOutTsr], 9.0, 1e-9);
  EXPECT_DOUBLE_EQ(t.point.u[kBladePitch], 0.0);
  // Rated wind of the standard schedule (fowtccd trim before the table:
  // 10.8964 m/s); just above it rated speed and power.
  const double rated_wind = RatedWindSpeed(m);
  EXPECT_NEAR(rated_wind, 10.8964, 1e-4);
  const TrimResult r = Trim(m, rated_wind + 1e-6);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.point.region, Region::kAboveRated);
  EXPECT_NEAR(r.point.x[kGenSpeed], c.schedule.rated_gen_speed_radps, 1e-12);
  EXPECT_NEAR(r.point.y[kOutGenPower], c.schedule.rated_power_W, 1e-3);
}

// The schedule's limits hold at every wind: pitch never below beta_min(w)
// (so never below ROSCO's PS_BldPitchMin, which the table's minimum pitch
// bounds from above), speed within [omega_min, omega_lim(w)], torque at most
// rated; the trim stays stationary.
TEST_F(NominalTrim, ScheduleLimitsHoldAtEveryWind) {
  const StudyConfig& c = model_->config();
  for (double w = 3; w <= 25 + 1e-9; w += 0.05) {
    const OperatingPoint op = At(w);
    EXPECT_GE(op.u[kBladePitch], ScheduleMinBladePitch(c, w) - 1e-12) << w;
    EXPECT_GE(op.u[kBladePitch], c.schedule.peak_shaving.MinBladePitch(w) - 1e-12)
        << w;
    EXPECT_LE(op.x[kGenSpeed], ScheduleSpeedLimit(c, w) + 1e-12) << w;
    EXPECT_GE(op.x[kGenSpeed], c.schedule.min_gen_speed_radps - 1e-12) << w;
    EXPECT_LE(op.u[kGenTorque], RatedGenTorque(c) * (1 + 1e-12)) << w;
    EXPECT_LE(op.residual, 1e-9) << w;
  }
}

// Continuity across every region boundary: the boundary is located by
// bisection, and the operating points just below and above it agree.
TEST_F(NominalTrim, ContinuousAcrossRegionBoundaries) {
  int boundaries = 0;
  double prev_w = 3;
  Region prev = At(prev_w).region;
  for (double w = 3.05; w <= 25 + 1e-9; w += 0.05) {
    const Region r = At(w).region;
    if (r != prev) {
      double lo = prev_w, hi = w;
      for (int k = 0; k < 40; ++k) {
        const double mid = 0.5 * (lo + hi);
        (At(mid).region == prev ? lo : hi) = mid;
      }
      const OperatingPoint a = At(lo), b = At(hi);
      EXPECT_NEAR(a.x[kGenSpeed], b.x[kGenSpeed], 1e-6) << lo;
      EXPECT_NEAR(a.x[kPitch], b.x[kPitch], 1e-6) << lo;
      EXPECT_NEAR(a.u[kBladePitch], b.u[kBladePitch], 1e-6) << lo;
      EXPECT_NEAR(a.u[kGenTorque] / RatedGenTorque(model_->config()),
                  b.u[kGenTorque] / RatedGenTorque(model_->config()), 1e-6)
          << lo;
      ++boundaries;
    }
    prev = r;
    prev_w = w;
  }
  EXPECT_GE(boundaries, 3);  // min speed, tracking, transition, above rated
}

// Where the table does not bind (above rated from 12 m/s, where the
// above-rated pitch exceeds ROSCO's minimum), the operating points are the
// standard schedule's: rated speed and power unchanged.
TEST_F(NominalTrim, AboveRatedUnchangedWhereTheTableDoesNotBind) {
  StudyConfig c = model_->config();
  c.schedule.peak_shaving = PeakShavingTable{};
  const FowtModel standard(c, LoadRotorPerformance(c), 51.75, 12.5);
  for (double w = 12; w <= 25; w += 0.5) {
    const TrimResult t = Trim(standard, w);
    ASSERT_TRUE(t.ok) << t.message;
    const OperatingPoint op = At(w);
    ASSERT_GT(t.point.u[kBladePitch], ScheduleMinBladePitch(model_->config(), w));
    EXPECT_EQ(op.region, Region::kAboveRated) << w;
    for (int i = 0; i < kNumStates; ++i) {
      EXPECT_NEAR(op.x[i], t.point.x[i], 1e-9 * (1 + std::abs(t.point.x[i])));
    }
    EXPECT_NEAR(op.u[kBladePitch], t.point.u[kBladePitch], 1e-9) << w;
    EXPECT_NEAR(op.y[kOutGenPower], 15e6, 1e-6 * 15e6) << w;
  }
}

// Issue #18, item 4: at 10 m/s the nominal plant's trim is within 5 % of
// OpenFAST's aerodynamic thrust, 3 % of its power and 0.3 deg of its
// platform pitch. Reference: SS2py.mat (WISDEM/WEIS
// weis/dtqpy/examples/Linear-Quadratic/fowt, commit 2ef6259f), the point at
// 10 m/s: yop 'AD RtAeroFxh' 1,682 kN; electrical power
// 0.9655 x uop(2) 16.46 MN m x xop(5) 0.6985 rad/s = 11.10 MW; xop(1)
// 0.07213 rad = 4.13 deg (FACTS.md, "What the OpenFAST-derived models say").
TEST_F(NominalTrim, PeakShavingAtTenMetersPerSecondMatchesOpenFast) {
  const OperatingPoint op = At(10.0);
  EXPECT_NEAR(op.y[kOutRotorThrust], 1682e3, 0.05 * 1682e3);
  EXPECT_NEAR(op.y[kOutGenPower], 11.10e6, 0.03 * 11.10e6);
  EXPECT_NEAR(op.x[kPitch], 4.13 * kDeg, 0.3 * kDeg);
}

// OpenFAST-derived reference values, read from SS2py.mat (WISDEM/WEIS,
// weis/dtqpy/examples/Linear-Quadratic/fowt, commit 2ef6259f) with scipy:
// Chan(k).uop(3) (collective blade pitch, rad) and Chan(k).yop of
// 'AD RtAeroFxh' (aerodynamic rotor thrust, N) at the nominal plant.
struct Reference {
  double wind, pitch_rad, aero_thrust_N;
};
const Reference kSs2py[] = {{8, 5.324e-06, 1316000.0},
                            {13, 0.1389, 1500000.0},
                            {15, 0.1976, 1243000.0},
                            {20, 0.30695833333333333, 922900.0},
                            {25, 0.3948, 771100.0}};

TEST_F(NominalTrim, BladePitchWithinOnePointFiveDegreesOfOpenFast) {
  for (const Reference& r : kSs2py) {
    if (r.wind < 13) continue;  // issue #2: 13, 15, 20, 25 m/s
    EXPECT_NEAR(At(r.wind).u[kBladePitch], r.pitch_rad, 1.5 * kDeg) << r.wind;
  }
}

TEST_F(NominalTrim, AerodynamicThrustWithinTenPercentOfOpenFast) {
  for (const Reference& r : kSs2py) {
    EXPECT_NEAR(At(r.wind).y[kOutRotorThrust], r.aero_thrust_N,
                0.10 * r.aero_thrust_N)
        << r.wind;
  }
}

TEST_F(NominalTrim, PlatformPitchAndTowerModes) {
  std::vector<double> periods;
  for (double w = 3; w <= 25; w += 1) {
    const ModalSummary s = AnalyzeModes(Linearize(*model_, At(w)).A);
    periods.push_back(1 / s.platform_pitch_freq_hz);
    EXPECT_GE(s.tower_fa_freq_hz, 0.35) << w;
    EXPECT_LE(s.tower_fa_freq_hz, 0.55) << w;
    // Every wind: within a band around the 25-32 s; near rated the
    // pitch mode couples with the rotor-speed mode and shortens.
    EXPECT_GE(1 / s.platform_pitch_freq_hz, 24.0) << w;
    EXPECT_LE(1 / s.platform_pitch_freq_hz, 33.0) << w;
  }
  std::sort(periods.begin(), periods.end());
  const double median = periods[periods.size() / 2];
  EXPECT_GE(median, 25.0);
  EXPECT_LE(median, 32.0);
}

// The constants above are SS2py.mat's: checked against the file when
// ../shared/data is present.
TEST(Trim, TenMetersPerSecondReferenceIsSs2pys) {
  FOWTCCD_REQUIRE_SHARED(mat, "weis-lpv/SS2py.mat");
  const LinearModelSet set = ReadWeisMat(mat);
  const LinearPoint* p = nullptr;
  for (const LinearPoint& q : set.points) {
    if (std::abs(q.wind_mps - 10.0) < 1e-9) p = &q;
  }
  ASSERT_NE(p, nullptr) << "no 10 m/s point in " << mat;
  EXPECT_NEAR(p->yop(set.OutputIndex("rotor_thrust_N")), 1682e3, 0.5e3);
  const double power = 0.9655 * p->uop(set.InputIndex("gen_torque_Nm")) *
                       p->xop(set.StateIndex("gen_speed_radps"));
  EXPECT_NEAR(power, 11.10e6, 0.005e6);
  EXPECT_NEAR(p->xop(set.StateIndex("platform_pitch_rad")), 4.13 * kDeg,
              0.005 * kDeg);
}

// The numbers of DISCON entry `key` (the values before its '!').
std::vector<double> DisconValues(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const size_t bang = line.find('!');
    if (bang == std::string::npos) continue;
    std::istringstream desc(line.substr(bang + 1));
    std::string name;
    desc >> name;
    if (name != key) continue;
    std::istringstream values(line.substr(0, bang));
    std::vector<double> out;
    for (double v; values >> v;) out.push_back(v);
    return out;
  }
  return {};
}

// The requirement against its source: at every wind the trimmed
// pitch is at least ROSCO's PS_BldPitchMin of the deck's DISCON
// (linear in PS_WindSpeeds, as ROSCO interpolates it).
TEST_F(NominalTrim, PitchNeverBelowTheDisconMinimum) {
  FOWTCCD_REQUIRE_SHARED(
      discon,
      "openfast-model/IEA-15-240-RWT-UMaineSemi/IEA-15-240-RWT-UMaineSemi_DISCON.IN");
  const std::vector<double> w = DisconValues(discon, "PS_WindSpeeds");
  const std::vector<double> b = DisconValues(discon, "PS_BldPitchMin");
  ASSERT_EQ(w.size(), 60u);
  ASSERT_EQ(b.size(), 60u);
  PeakShavingTable rosco;
  rosco.wind_mps = w;
  rosco.min_blade_pitch_rad = b;
  rosco.max_gen_speed_radps = b;  // unused
  for (double v = 3; v <= 25 + 1e-9; v += 0.05) {
    EXPECT_GE(At(v).u[kBladePitch], rosco.MinBladePitch(v) - 1e-12) << v;
  }
}

TEST(Trim, StaticallyUnstableDesignIsRefusedNotTrimmed) {
  const StudyConfig& c = testing::DefaultConfig();
  const FowtModel m(c, LoadRotorPerformance(c), 36, 6);
  const TrimResult t = Trim(m, 12.0);
  EXPECT_FALSE(t.ok);
  EXPECT_NE(t.message.find("statically unstable"), std::string::npos)
      << t.message;
}

TEST(Trim, BadWindIsRefused) {
  const StudyConfig& c = testing::DefaultConfig();
  const FowtModel m(c, LoadRotorPerformance(c), 51.75, 12.5);
  EXPECT_FALSE(Trim(m, -1.0).ok);
  EXPECT_FALSE(Trim(m, std::nan("")).ok);
}

TEST(Trim, StiffDesignsOfTheGridTrimEverywhereSoftOnesSayWhy) {
  const StudyConfig& c = testing::DefaultConfig();
  const auto rotor = LoadRotorPerformance(c);
  int trimmed = 0;
  for (double cs : c.plant_grid.column_spacing_m.Values()) {
    for (double cd : c.plant_grid.column_diameter_m.Values()) {
      const FowtModel m(c, rotor, cs, cd);
      if (!m.StaticallyStable(nullptr)) continue;
      bool all = true;
      for (double w : {3.0, 7.5, 10.8, 11.0, 18.0, 25.0}) {
        const TrimResult t = Trim(m, w);
        all = all && t.ok;
        if (m.params().c55 >= 1.5e9) {
          EXPECT_TRUE(t.ok) << cs << "," << cd << ": " << t.message;
        } else if (!t.ok) {
          EXPECT_FALSE(t.message.empty());
        }
      }
      trimmed += all;
    }
  }
  EXPECT_GE(trimmed, 30);
}

}  // namespace
}  // namespace fowtccd
