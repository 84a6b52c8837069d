// Wind: IEC Kaimal spectrum and rotor averaging, the generator's statistics
// and determinism, readers for .wnd and WEIS .mat series, resampling.
#include <gtest/gtest.h>

#include <matio.h>

#include <cmath>
#include <limits>
#include <vector>

#include "core/wind/turbulence.h"
#include "core/wind/wind_series.h"
#include "tests/test_util.h"

namespace fowtccd {
namespace {

TEST(Turbulence, KaimalSpectrumIntegratesToTheVariance) {
  // int_0^inf 4 L/V (1 + 6 f L/V)^(-5/3) df = 1: check numerically.
  const double sigma = 1.7, L = 340.2, V = 12;
  double s = 0;
  const double fmax = 1e4;
  const int n = 2000000;
  for (int k = 0; k < n; ++k) {  // log-spaced midpoint rule
    const double a = std::exp(std::log(1e-7) + (std::log(fmax) - std::log(1e-7)) * k / n);
    const double b = std::exp(std::log(1e-7) + (std::log(fmax) - std::log(1e-7)) * (k + 1) / n);
    s += KaimalSpectrum(0.5 * (a + b), sigma, L, V) * (b - a);
  }
  EXPECT_NEAR(s / (sigma * sigma), 1.0, 2e-3);  // tail beyond 1e4 Hz ~ 1e-3
  EXPECT_DOUBLE_EQ(IecSigma1(0.14, 10), 0.14 * (7.5 + 5.6));
}

TEST(Turbulence, RotorAdmittanceFallsWithFrequency) {
  const double v = 12, R = 120.97, lc = 340.2;
  const double a0 = RotorAdmittance(1e-5, v, R, lc, 8, 16);
  EXPECT_GT(a0, 0.6);
  EXPECT_LT(a0, 1.0);
  double prev = a0;
  for (double f : {0.005, 0.02, 0.05, 0.1, 0.3}) {
    const double a = RotorAdmittance(f, v, R, lc, 8, 16);
    EXPECT_LT(a, prev) << f;
    prev = a;
  }
  EXPECT_LT(prev, 0.05);  // eddies much smaller than the rotor average out
  // A point "rotor" sees the full spectrum.
  EXPECT_NEAR(RotorAdmittance(0.1, v, 1e-9, lc, 4, 4), 1.0, 1e-9);
}

TEST(Turbulence, SeriesStatisticsAndDeterminism) {
  TurbulenceOptions o;
  o.mean_speed_mps = 14;
  o.seed = 1006;
  const WindSeries a = GenerateRotorEffectiveWind(o);
  ASSERT_EQ(a.t_s.size(), 12001u);
  EXPECT_DOUBLE_EQ(a.t_s.back(), 600.0);
  // Over the first N samples the mean is exact (no DC content) and the
  // variance equals the sum of the line spectrum (Parseval).
  const int N = 12000;
  double m = 0, v = 0;
  for (int k = 0; k < N; ++k) m += a.speed_mps[k];
  m /= N;
  for (int k = 0; k < N; ++k) v += std::pow(a.speed_mps[k] - m, 2);
  v /= N;
  EXPECT_NEAR(m, 14.0, 1e-10);
  const double sigma = IecSigma1(0.14, 14), L = 8.1 * 42, df = 1.0 / 600;
  double expect = 0;
  for (int k = 1; k <= 600; ++k) {  // above 1 Hz chi^2 S is negligible
    const double f = k * df;
    expect += KaimalSpectrum(f, sigma, L, 14) *
              RotorAdmittance(f, 14, 120.97, L, 8, 16) * df;
  }
  EXPECT_NEAR(v, expect, 0.02 * expect);  // admittance is interpolated
  EXPECT_GT(std::sqrt(v), 0.3 * sigma);    // rotor averaging reduces sigma
  EXPECT_LT(std::sqrt(v), 1.0 * sigma);
  const WindSeries b = GenerateRotorEffectiveWind(o);
  EXPECT_EQ(a.speed_mps, b.speed_mps);  // same seed, same series
  o.seed = 1007;
  EXPECT_NE(GenerateRotorEffectiveWind(o).speed_mps, a.speed_mps);
}

TEST(Turbulence, DefaultCasesFromConfig) {
  const StudyConfig& c = testing::DefaultConfig();
  const TurbulenceOptions o = WindCaseOptions(c, 7);
  EXPECT_DOUBLE_EQ(o.mean_speed_mps, 16.0);
  EXPECT_EQ(o.seed, 1007u);
  EXPECT_TRUE(testing::ThrowsWith([&] { WindCaseOptions(c, 12); },
                                  "wind case: expected 1..11, got 12"));
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  TurbulenceOptions bad = o;
  bad.time_step_s = 0;
  std::string e;
  EXPECT_FALSE(bad.IsValid(&e));
  EXPECT_NE(e.find("time_step_s"), std::string::npos);
}

TEST(WindFiles, RealWndAndMatSeries) {
  FOWTCCD_REQUIRE_SHARED(wnd, "wind/long_step_wind.wnd");
  const WindSeries s = ReadWndFile(wnd);
  EXPECT_DOUBLE_EQ(s.speed_mps.front(), 3.0);
  EXPECT_GE(*std::max_element(s.speed_mps.begin(), s.speed_mps.end()), 25.0);
  FOWTCCD_REQUIRE_SHARED(mat, "wind/072720_183300.mat");
  const WindSeries m = ReadWindFile(mat);
  EXPECT_EQ(m.t_s.size(), 24001u);
  EXPECT_NEAR(m.t_s[1] - m.t_s[0], 0.025, 1e-12);
  EXPECT_NEAR(m.Mean(), 15.7, 0.1);  // SOURCES.md: mean 15.7 m/s
  FOWTCCD_REQUIRE_SHARED(gust, "wind/NL_Turb.wnd");
  EXPECT_NEAR(ReadWindFile(gust).speed_mps.front(), 15.28, 1e-12);
}

TEST(WindFiles, MalformedWndNamesTheLine) {
  const std::string dir = testing::TempDir("wind");
  struct Case {
    std::string text, needle;
  } cases[] = {
      {"! c\n0 5 0\n1 6 0\n1 7 0\n", "x.wnd:4: time 1 s does not increase"},
      {"0 5\n1 nan\n", "x.wnd:2: column 2: expected a finite number, got 'nan'"},
      {"0 5\n1 -2\n", "x.wnd:2: negative wind speed -2"},
      {"0 5\n1 250\n", "x.wnd:2: wind speed 250 m/s is not plausible"},
      {"0 5\n1 fast\n", "x.wnd:2: column 2: expected a finite number, got 'fast'"},
      {"! only comments\n", "fewer than two wind samples"},
      {"0\n1\n", "x.wnd:1: expected 'time speed ...' (two or more columns), got 1"},
      // A row missing one column (here the speed) is not a 0 m/s sample.
      {"! t v dir vz\n778.0 16.0 0.00 0.00\n779.0  0.00 0.00\n780.0 16.0 0.00 0.00\n",
       "x.wnd:3: expected 4 columns (as on line 2), got 3"},
      {"0 5 0\n1 6 0 0\n", "x.wnd:2: expected 3 columns (as on line 1), got 4"},
      // Columns the reader does not use must still be finite numbers.
      {"0 5 0 0\n1 6 inf 0\n", "x.wnd:2: column 3: expected a finite number, got 'inf'"},
      {"0 5 0 0\n1 6 0 -inf\n", "x.wnd:2: column 4: expected a finite number, got '-inf'"},
      {"0 5 0 0\n1 6 0 1e999\n", "x.wnd:2: column 4: expected a finite number"},
      {"0 5 north 0\n1 6 0 0\n", "x.wnd:1: column 3: expected a finite number, got 'north'"},
  };
  for (const Case& c : cases) {
    testing::WriteFile(dir + "/x.wnd", c.text);
    EXPECT_TRUE(testing::ThrowsWith([&] { ReadWndFile(dir + "/x.wnd"); }, c.needle));
  }
  EXPECT_TRUE(testing::ThrowsWith([&] { ReadWindFile(dir + "/x.csv"); },
                                  "expected .wnd or .mat"));
}

// Writes a WEIS wind file: struct Chan with vectors tt and RtVAvgxh.
void WriteWeisWind(const std::string& path, std::vector<double> t,
                   std::vector<double> v) {
  mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
  const char* fields[] = {"tt", "RtVAvgxh"};
  size_t one[2] = {1, 1};
  matvar_t* chan = Mat_VarCreateStruct("Chan", 2, one, fields, 2);
  size_t dt[2] = {t.size(), 1}, dv[2] = {v.size(), 1};
  Mat_VarSetStructFieldByName(
      chan, "tt", 0, Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dt, t.data(), 0));
  Mat_VarSetStructFieldByName(
      chan, "RtVAvgxh", 0,
      Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dv, v.data(), 0));
  Mat_VarWrite(mat, chan, MAT_COMPRESSION_NONE);
  Mat_VarFree(chan);
  Mat_Close(mat);
}

TEST(WindFiles, MatSeriesRejectsNonFiniteSamples) {
  const std::string dir = testing::TempDir("windmat");
  const double inf = std::numeric_limits<double>::infinity();
  WriteWeisWind(dir + "/ok.mat", {0, 1, 2}, {5, 6, 7});
  EXPECT_DOUBLE_EQ(ReadWindFile(dir + "/ok.mat").speed_mps[2], 7.0);
  WriteWeisWind(dir + "/v.mat", {0, 1, 2}, {5, inf, 7});
  EXPECT_TRUE(testing::ThrowsWith([&] { ReadWindFile(dir + "/v.mat"); },
                                  "v.mat: sample 1: non-finite"));
  WriteWeisWind(dir + "/t.mat", {0, std::nan(""), 2}, {5, 6, 7});
  EXPECT_TRUE(testing::ThrowsWith([&] { ReadWindFile(dir + "/t.mat"); },
                                  "t.mat: sample 1: non-finite"));
  WriteWeisWind(dir + "/n.mat", {0, 1, 2}, {5, 6});
  EXPECT_TRUE(testing::ThrowsWith([&] { ReadWindFile(dir + "/n.mat"); },
                                  "differ in length"));
}

TEST(WindFiles, ResampleIsExactOnLinearWind) {
  WindSeries w;
  w.source = "linear";
  for (int k = 0; k <= 100; ++k) {
    w.t_s.push_back(k * 7.0);
    w.speed_mps.push_back(5 + 0.01 * k * 7.0);
  }
  const WindOnMesh m = ResampleWind(w, 2500, 600);
  EXPECT_EQ(m.t_s.size(), 2500);
  for (int k = 0; k < 2500; k += 111) {
    EXPECT_NEAR(m.w_mps(k), 5 + 0.01 * m.t_s(k), 1e-12);
    EXPECT_NEAR(m.dw_dt_mps2(k), 0.01, 1e-9);
  }
  EXPECT_TRUE(testing::ThrowsWith([&] { ResampleWind(w, 10, 800); },
                                  "exceeds the series"));
}

}  // namespace
}  // namespace fowtccd
