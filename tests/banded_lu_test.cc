// The banded LU of the active-set sweep and the banded Cholesky of the
// least-violation Newton method against Eigen's dense factorizations.
#include "core/ocp/internal/banded_cholesky.h"
#include "core/ocp/internal/banded_lu.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace fowtccd {
namespace {

using internal::BandedCholesky;
using internal::BandedLu;

// A deterministic banded matrix; zero_diagonal: every diagonal entry 0, so
// that LU needs row interchanges (partial pivoting) to exist at all.
Eigen::MatrixXd BandedTestMatrix(int n, int kl, int ku, bool zero_diagonal) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  for (int r = 0; r < n; ++r) {
    for (int c = std::max(0, r - kl); c <= std::min(n - 1, r + ku); ++c) {
      A(r, c) = std::sin(1.7 * r + 0.3 * c + 0.1) + (r == c ? 0.5 : 0.0);
      if (zero_diagonal && r == c) A(r, c) = 0;
    }
  }
  return A;
}

TEST(BandedLu, SolvesLikeADenseLu) {
  // The second matrix is filled into the storage the first one's factors
  // left (after SetZero), as the sweep does at every step.
  const int n = 60, kl = 4, ku = 3;
  BandedLu lu(n, kl, ku);
  for (bool zero_diagonal : {false, true}) {
    const Eigen::MatrixXd A = BandedTestMatrix(n, kl, ku, zero_diagonal);
    lu.SetZero();
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) {
        if (lu.InBand(r, c)) {
          lu(r, c) = A(r, c);
        } else {
          ASSERT_EQ(A(r, c), 0.0) << r << "," << c;
        }
      }
    }
    Eigen::VectorXd b(n);
    for (int i = 0; i < n; ++i) b(i) = std::cos(0.4 * i);
    const Eigen::VectorXd expected = A.fullPivLu().solve(b);
    ASSERT_TRUE(lu.Factor());
    Eigen::VectorXd x = b;
    ASSERT_TRUE(lu.Solve(x.data()));
    EXPECT_LE((x - expected).cwiseAbs().maxCoeff(), 1e-10 * expected.cwiseAbs().maxCoeff())
        << "zero diagonal " << zero_diagonal;
    EXPECT_LE((A * x - b).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(BandedLu, ReportsSingularAndNonFiniteMatrices) {
  const int n = 10;
  BandedLu lu(n, 1, 1);
  for (int i = 0; i < n; ++i) lu(i, i) = 1;
  lu(4, 4) = 0, lu(4, 3) = 0, lu(4, 5) = 0, lu(5, 4) = 0, lu(3, 4) = 0;  // column 4 empty
  EXPECT_FALSE(lu.Factor());
  double b[n] = {};
  EXPECT_THROW(static_cast<void>(lu.Solve(b)), std::logic_error);
  lu.SetZero();
  for (int i = 0; i < n; ++i) lu(i, i) = 1;
  lu(2, 3) = NAN;
  if (lu.Factor()) {
    for (int i = 0; i < n; ++i) b[i] = 1;
    EXPECT_FALSE(lu.Solve(b));
  }
  EXPECT_THROW(BandedLu(0, 1, 1), std::invalid_argument);
  EXPECT_THROW(BandedLu(5, -1, 1), std::invalid_argument);
}

// A = B B^T + I with B banded (kd sub- and superdiagonals in A), filled
// twice into the same storage (after SetZero and by assigning a copy), as
// the Newton method does at every step; an indefinite matrix fails Factor.
TEST(BandedCholesky, SolvesLikeADenseCholesky) {
  const int n = 50, kd = 5;
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, n);
  for (int r = 0; r < n; ++r) {
    for (int c = r; c <= std::min(n - 1, r + 2); ++c) B(r, c) = std::sin(1.3 * r + 0.7 * c + 0.2);
  }
  const Eigen::MatrixXd A = B * B.transpose() + Eigen::MatrixXd::Identity(n, n);
  BandedCholesky base(n, kd), chol(n, kd);
  for (int c = 0; c < n; ++c) {
    for (int r = c; r < n; ++r) {
      if (base.InBand(r, c)) {
        base(r, c) = A(r, c);
      } else {
        ASSERT_EQ(A(r, c), 0.0) << r << "," << c;
      }
    }
  }
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) b(i) = std::cos(0.4 * i);
  const Eigen::VectorXd expected = A.llt().solve(b);
  for (int round = 0; round < 2; ++round) {
    chol = base;
    ASSERT_TRUE(chol.Factor());
    Eigen::VectorXd x = b;
    ASSERT_TRUE(chol.Solve(x.data()));
    EXPECT_LE((x - expected).norm(), 1e-12 * expected.norm()) << round;
  }
  chol.SetZero();
  for (int i = 0; i < n; ++i) chol(i, i) = i == n / 2 ? -1.0 : 1.0;
  EXPECT_FALSE(chol.Factor());
  EXPECT_THROW(BandedCholesky(0, 1), std::invalid_argument);
  EXPECT_THROW(BandedCholesky(3, -1), std::invalid_argument);
}

}  // namespace
}  // namespace fowtccd
