// The WEIS/DTQP MATLAB export SS2py.mat through libmatio.
#include "core/io/matlab_lpv.h"

#include <gtest/gtest.h>

#include <matio.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "core/lpv/lpv_model.h"
#include "tests/test_util.h"

namespace fowtccd {
namespace {

TEST(MatlabLpv, ReadsSs2pyWithPaperStateOrderAndSiUnits) {
  FOWTCCD_REQUIRE_SHARED(path, "weis-lpv/SS2py.mat");
  const LinearModelSet s = ReadWeisMat(path);
  ASSERT_EQ(s.points.size(), 56u);
  EXPECT_EQ(s.num_states(), 8);
  EXPECT_EQ(s.num_inputs(), 3);
  EXPECT_EQ(s.state_names[0], "platform_pitch_rate_radps");
  EXPECT_EQ(s.state_names[7], "hydro_state_3");
  EXPECT_DOUBLE_EQ(s.points.front().wind_mps, 3.0);
  EXPECT_DOUBLE_EQ(s.points.back().wind_mps, 25.0);
  // 14 m/s (values read independently with scipy: xop(1) = 0.05622 rad
  // pitch, xop(5) = 0.791308 rad/s; yop 'ED GenSpeed' 7.5563 rpm,
  // 'ED TwrBsFxt' 2682.58 kN, 'ED PtfmPitch' 3.22125 deg).
  const LinearPoint* p = nullptr;
  for (const auto& q : s.points) if (q.wind_mps == 14.0) p = &q;
  ASSERT_NE(p, nullptr);
  EXPECT_NEAR(p->xop(1), 5.622e-2, 1e-9);
  EXPECT_NEAR(p->xop(4), 7.91308333e-1, 1e-8);
  EXPECT_NEAR(p->yop(s.OutputIndex("gen_speed_radps")), 7.556333333 * M_PI / 30, 1e-8);
  EXPECT_NEAR(p->yop(s.OutputIndex("twr_bs_fxt_N")), 2682583.333, 1e-2);
  EXPECT_NEAR(p->yop(s.OutputIndex("platform_pitch_rad")), 3.22125 * M_PI / 180, 1e-9);
  // Kinematic rows in the paper's order.
  EXPECT_NEAR(p->A(1, 0), 1.0, 1e-12);
  EXPECT_NEAR(p->A(3, 2), 1.0, 1e-12);
  // Modes of the 5-state block: pitch 0.031-0.037 Hz, tower 0.412-0.414 Hz.
  const Eigen::VectorXcd ev =
      Eigen::EigenSolver<Eigen::MatrixXd>(p->A.topLeftCorner(5, 5)).eigenvalues();
  std::vector<double> f;
  for (int i = 0; i < ev.size(); ++i) {
    if (ev(i).imag() > 0) f.push_back(ev(i).imag() / (2 * M_PI));
  }
  std::sort(f.begin(), f.end());
  ASSERT_EQ(f.size(), 2u);
  EXPECT_GT(f[0], 0.030);
  EXPECT_LT(f[0], 0.038);
  EXPECT_GT(f[1], 0.41);
  EXPECT_LT(f[1], 0.415);
  EXPECT_NO_THROW(LpvModel::Build(s));
}

// Writes a WEIS-layout file with two winds; `edit` may break one field.
// Matrices: n = 5 states, 3 inputs, the nine OpenFAST outputs fowtccd maps.
std::string WriteSyntheticMat(const std::string& path, int b_cols, bool with_outname) {
  mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
  const char* names[] = {"ED GenSpeed", "ED PtfmPitch", "AD RtAeroFxh", "ED TwrBsFxt",
                         "ED TwrBsMyt", "ED TwrBsMxt", "ED RotTorq", "AD RtTSR",
                         "AD RtVAvgxh"};
  const int n = 5, m = 3, p = 9;
  size_t cdims[2] = {1, 2};
  matvar_t* chan = Mat_VarCreate("Chan", MAT_C_CELL, MAT_T_CELL, 2, cdims, nullptr, 0);
  const char* fields[] = {"A", "B", "C", "D", "xop", "uop", "yop", "WindSpeed"};
  for (int k = 0; k < 2; ++k) {
    size_t sd[2] = {1, 1};
    matvar_t* s = Mat_VarCreateStruct(nullptr, 2, sd, fields, 8);
    auto put = [&](const char* f, int r, int c, double base) {
      std::vector<double> v(r * c);
      const double offset = std::string(f) == "WindSpeed" ? 0.0 : k;
      for (int i = 0; i < r * c; ++i) v[i] = base + 0.01 * i + offset;
      if (std::string(f) == "A" && r == c) {  // distinct diagonal -1..-r
        for (int i = 0; i < r; ++i) v[i * r + i] = -(i + 1.0);
      }
      size_t d[2] = {size_t(r), size_t(c)};
      Mat_VarSetStructFieldByName(
          s, f, 0, Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, d, v.data(), 0));
    };
    put("A", n, n, 0.0);
    put("B", n, b_cols, 0.1);
    put("C", p, n, 0.2);
    put("D", p, m, 0.3);
    put("xop", n, 1, 0.4);
    put("uop", m, 1, 0.5);
    put("yop", p, 1, 0.6);
    put("WindSpeed", 1, 1, 10.0 + 2 * k);
    Mat_VarSetCell(chan, k, s);
  }
  Mat_VarWrite(mat, chan, MAT_COMPRESSION_NONE);
  Mat_VarFree(chan);
  if (with_outname) {
    size_t od[2] = {size_t(p), 1};
    matvar_t* out = Mat_VarCreate("OutName", MAT_C_CELL, MAT_T_CELL, 2, od, nullptr, 0);
    for (int i = 0; i < p; ++i) {
      size_t nd[2] = {1, strlen(names[i])};
      Mat_VarSetCell(out, i,
                     Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT8, 2, nd,
                                   const_cast<char*>(names[i]), 0));
    }
    Mat_VarWrite(mat, out, MAT_COMPRESSION_NONE);
    Mat_VarFree(out);
  }
  Mat_Close(mat);
  return path;
}

TEST(MatlabLpv, SyntheticFileRoundTripsAndMalformedOnesAreNamed) {
  const std::string dir = testing::TempDir("mat");
  const LinearModelSet s = ReadWeisMat(WriteSyntheticMat(dir + "/ok.mat", 3, true));
  ASSERT_EQ(s.points.size(), 2u);
  EXPECT_DOUBLE_EQ(s.points[1].wind_mps, 12.0);
  // Every entry of A is distinct, so a wrong permutation is seen: paper
  // state i is file state perm[i] and A(i, j) = A_file(perm[i], perm[j]),
  // B(i, :) = B_file(perm[i], :), xop(i) = xop_file(perm[i]), C(:, j) scaled
  // C_file(:, perm[j]).
  const int perm[5] = {2, 0, 3, 1, 4};  // pitch rate, pitch, tower vel, defl, gen
  for (int k = 0; k < 2; ++k) {
    const LinearPoint& q = s.points[k];
    for (int i = 0; i < 5; ++i) {
      for (int j = 0; j < 5; ++j) {
        const int fi = perm[i], fj = perm[j];
        const double a = fi == fj ? -(fi + 1.0) : 0.01 * (fj * 5 + fi) + k;
        EXPECT_DOUBLE_EQ(q.A(i, j), a) << k << ": A(" << i << "," << j << ")";
      }
      for (int c = 0; c < 3; ++c) {
        EXPECT_DOUBLE_EQ(q.B(i, c), 0.1 + 0.01 * (c * 5 + perm[i]) + k);
      }
      EXPECT_DOUBLE_EQ(q.xop(i), 0.4 + 0.01 * perm[i] + k);
      // Output 0 is ED GenSpeed (file output 0, rpm -> rad/s).
      EXPECT_NEAR(q.C(s.OutputIndex("gen_speed_radps"), i),
                  (0.2 + 0.01 * (perm[i] * 9 + 0) + k) * M_PI / 30, 1e-12);
    }
  }
  EXPECT_DOUBLE_EQ(s.points[0].A(0, 0), -3.0);  // file state 2
  // yop of ED TwrBsFxt (file output 3, kN) is converted to N.
  EXPECT_NEAR(s.points[0].yop(s.OutputIndex("twr_bs_fxt_N")), (0.6 + 0.03) * 1e3, 1e-9);
  const std::string b = WriteSyntheticMat(dir + "/b.mat", 2, true);
  EXPECT_TRUE(testing::ThrowsWith([&] { ReadWeisMat(b); }, "b.mat: Chan{1}.B: expected 5 x 3"));
  const std::string o = WriteSyntheticMat(dir + "/o.mat", 3, false);
  EXPECT_TRUE(testing::ThrowsWith([&] { ReadWeisMat(o); }, "o.mat: OutName: variable not found"));
}

TEST(MatlabLpv, ErrorsNameTheFile) {
  EXPECT_TRUE(testing::ThrowsWith([] { ReadWeisMat("/nonexistent.mat"); },
                                  "/nonexistent.mat: cannot open"));
  const std::string bad = testing::TempDir("mat") + "/x.mat";
  testing::WriteFile(bad, "not a mat file");
  EXPECT_TRUE(testing::ThrowsWith([&] { ReadWeisMat(bad); }, "x.mat"));
}

}  // namespace
}  // namespace fowtccd
