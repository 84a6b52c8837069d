// A square banded matrix and its LU factorization with partial pivoting,
// through LAPACK's dgbtrf / dgbtrs (internal; used by the active-set sweep,
// kkt_newton.cc).
//
// A has kl sub- and ku superdiagonals: A(r, c) may be nonzero only for
// -ku <= r - c <= kl. LAPACK's band storage with room for the fill of row
// interchanges: column c of A is column c of an (2 kl + ku + 1) x n array,
// A(r, c) at row kl + ku + r - c. Factoring costs O(n kl (kl + ku)) and
// overwrites the matrix with its factors; SetZero before the next fill.
#ifndef FOWTCCD_CORE_OCP_INTERNAL_BANDED_LU_H_
#define FOWTCCD_CORE_OCP_INTERNAL_BANDED_LU_H_

#include <cstddef>
#include <vector>

namespace fowtccd::internal {

class BandedLu {
 public:
  // n >= 1, kl >= 0, ku >= 0 (std::invalid_argument otherwise).
  BandedLu(int n, int kl, int ku);

  int n() const { return n_; }
  int kl() const { return kl_; }
  int ku() const { return ku_; }
  bool InBand(int r, int c) const {
    return r >= 0 && c >= 0 && r < n_ && c < n_ && r - c <= kl_ && c - r <= ku_;
  }
  // Entry (r, c) of A before Factor; (r, c) must be InBand.
  double& operator()(int r, int c) {
    return ab_[static_cast<std::size_t>(c) * ld_ + kl_ + ku_ + r - c];
  }
  void SetZero();
  // LU with partial pivoting in place. False when A is singular (an exactly
  // zero pivot); A is then not usable for Solve.
  [[nodiscard]] bool Factor();
  // x = A^-1 b in place (b: n values), after a successful Factor. False when
  // the result is not finite (A numerically singular, or a non-finite entry
  // of A or b).
  [[nodiscard]] bool Solve(double* b) const;

 private:
  int n_, kl_, ku_, ld_;
  std::vector<double> ab_;
  std::vector<int> ipiv_;
  bool factored_ = false;
};

}  // namespace fowtccd::internal

#endif  // FOWTCCD_CORE_OCP_INTERNAL_BANDED_LU_H_
