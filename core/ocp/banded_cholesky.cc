#include "core/ocp/internal/banded_cholesky.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

// LAPACK (Fortran interface, as the Debian liblapack3 / ATLAS libraries
// export it).
extern "C" {
void dpbtrf_(const char* uplo, const int* n, const int* kd, double* ab, const int* ldab,
             int* info, std::size_t uplo_len);
void dpbtrs_(const char* uplo, const int* n, const int* kd, const int* nrhs, const double* ab,
             const int* ldab, double* b, const int* ldb, int* info, std::size_t uplo_len);
}

namespace fowtccd::internal {

BandedCholesky::BandedCholesky(int n, int kd) : n_(n), kd_(kd) {
  if (n < 1 || kd < 0) {
    throw std::invalid_argument("BandedCholesky: need n >= 1 and kd >= 0, got n = " +
                                std::to_string(n) + ", kd = " + std::to_string(kd));
  }
  ab_.assign(static_cast<std::size_t>(kd_ + 1) * n_, 0.0);
}

void BandedCholesky::SetZero() {
  std::fill(ab_.begin(), ab_.end(), 0.0);
  factored_ = false;
}

bool BandedCholesky::Factor() {
  factored_ = false;
  const char uplo = 'L';
  const int ld = kd_ + 1;
  int info = 0;
  dpbtrf_(&uplo, &n_, &kd_, ab_.data(), &ld, &info, 1);
  if (info < 0) throw std::logic_error("dpbtrf: invalid argument " + std::to_string(-info));
  factored_ = info == 0;
  return factored_;
}

bool BandedCholesky::Solve(double* b) const {
  if (!factored_) throw std::logic_error("BandedCholesky::Solve before a successful Factor");
  const char uplo = 'L';
  const int ld = kd_ + 1, nrhs = 1;
  int info = 0;
  dpbtrs_(&uplo, &n_, &kd_, &nrhs, ab_.data(), &ld, b, &n_, &info, 1);
  if (info < 0) throw std::logic_error("dpbtrs: invalid argument " + std::to_string(-info));
  for (int i = 0; i < n_; ++i) {
    if (!std::isfinite(b[i])) return false;
  }
  return true;
}

}  // namespace fowtccd::internal
