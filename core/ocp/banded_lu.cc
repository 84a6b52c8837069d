#include "core/ocp/internal/banded_lu.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

// LAPACK (Fortran interface, as the Debian liblapack3 / ATLAS libraries
// export it).
extern "C" {
void dgbtrf_(const int* m, const int* n, const int* kl, const int* ku, double* ab,
             const int* ldab, int* ipiv, int* info);
void dgbtrs_(const char* trans, const int* n, const int* kl, const int* ku, const int* nrhs,
             const double* ab, const int* ldab, const int* ipiv, double* b, const int* ldb,
             int* info, std::size_t trans_len);
}

namespace fowtccd::internal {

BandedLu::BandedLu(int n, int kl, int ku) : n_(n), kl_(kl), ku_(ku), ld_(2 * kl + ku + 1) {
  if (n < 1 || kl < 0 || ku < 0) {
    throw std::invalid_argument("BandedLu: need n >= 1 and kl, ku >= 0, got n = " +
                                std::to_string(n) + ", kl = " + std::to_string(kl) +
                                ", ku = " + std::to_string(ku));
  }
  ab_.assign(static_cast<std::size_t>(ld_) * n_, 0.0);
  ipiv_.assign(n_, 0);
}

void BandedLu::SetZero() {
  // Rows 0 .. kl-1 of the storage are dgbtrf's room for fill-in, which it
  // clears itself; only A's own rows need zeros.
  for (int c = 0; c < n_; ++c) {
    double* col = ab_.data() + static_cast<std::size_t>(c) * ld_;
    std::fill(col + kl_, col + ld_, 0.0);
  }
  factored_ = false;
}

bool BandedLu::Factor() {
  factored_ = false;
  int info = 0;
  dgbtrf_(&n_, &n_, &kl_, &ku_, ab_.data(), &ld_, ipiv_.data(), &info);
  if (info < 0) throw std::logic_error("dgbtrf: invalid argument " + std::to_string(-info));
  factored_ = info == 0;
  return factored_;
}

bool BandedLu::Solve(double* b) const {
  if (!factored_) throw std::logic_error("BandedLu::Solve before a successful Factor");
  const char trans = 'N';
  const int nrhs = 1;
  int info = 0;
  dgbtrs_(&trans, &n_, &kl_, &ku_, &nrhs, ab_.data(), &ld_, ipiv_.data(), b, &n_, &info, 1);
  if (info < 0) throw std::logic_error("dgbtrs: invalid argument " + std::to_string(-info));
  for (int i = 0; i < n_; ++i) {
    if (!std::isfinite(b[i])) return false;
  }
  return true;
}

}  // namespace fowtccd::internal
