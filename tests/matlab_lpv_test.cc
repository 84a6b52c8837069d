// The WEIS/DTQP MATLAB export SS2py.mat through libmatio.
#include "core/io/matlab_lpv.h"

#include <gtest/gtest.h>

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

TEST(MatlabLpv, ErrorsNameTheFile) {
  EXPECT_TRUE(testing::ThrowsWith([] { ReadWeisMat("/nonexistent.mat"); },
                                  "/nonexistent.mat: cannot open"));
  const std::string bad = testing::TempDir("mat") + "/x.mat";
  testing::WriteFile(bad, "not a mat file");
  EXPECT_TRUE(testing::ThrowsWith([&] { ReadWeisMat(bad); }, "x.mat"));
}

}  // namespace
}  // namespace fowtccd
