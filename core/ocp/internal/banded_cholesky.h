// A symmetric positive definite banded matrix and its Cholesky factor
// A = L L^T, through LAPACK's dpbtrf / dpbtrs (internal; used by the
// least-violation Newton method, infeasibility_certificate.cc).
//
// A has kd sub- (and super)diagonals: A(r, c) may be nonzero only for
// |r - c| <= kd. Only the lower triangle is stored, LAPACK's 'L' band
// storage: column c of A below the diagonal is column c of a (kd + 1) x n
// array, A(r, c) (r >= c) at row r - c. Factoring costs O(n kd^2) and
// overwrites the matrix with L; fill it again (SetZero, or assign a copy of
// an unfactored matrix) before the next Factor.
#ifndef FOWTCCD_CORE_OCP_INTERNAL_BANDED_CHOLESKY_H_
#define FOWTCCD_CORE_OCP_INTERNAL_BANDED_CHOLESKY_H_

#include <cstddef>
#include <vector>

namespace fowtccd::internal {

class BandedCholesky {
 public:
  // n >= 1, kd >= 0 (std::invalid_argument otherwise).
  BandedCholesky(int n, int kd);

  int n() const { return n_; }
  int kd() const { return kd_; }
  bool InBand(int r, int c) const {
    return c >= 0 && r < n_ && r >= c && r - c <= kd_;
  }
  // Entry (r, c), r >= c, of A before Factor; (r, c) must be InBand.
  double& operator()(int r, int c) {
    return ab_[static_cast<std::size_t>(c) * (kd_ + 1) + r - c];
  }
  void SetZero();
  // L in place. False when A is not (numerically) positive definite; A is
  // then not usable for Solve.
  [[nodiscard]] bool Factor();
  // x = A^-1 b in place (b: n values), after a successful Factor. False when
  // the result is not finite.
  [[nodiscard]] bool Solve(double* b) const;

 private:
  int n_, kd_;
  std::vector<double> ab_;
  bool factored_ = false;
};

}  // namespace fowtccd::internal

#endif  // FOWTCCD_CORE_OCP_INTERNAL_BANDED_CHOLESKY_H_
