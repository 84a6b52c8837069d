// Sobol' low-discrepancy points in [0, 1)^d, d <= 10 (the direction
// numbers of Joe & Kuo 2008, "new-joe-kuo-6.21201", dimensions 1-10).
//
// Coordinate j of point i is the XOR of the direction numbers v_{j,k} over
// the bits k set in the Gray code i ^ (i >> 1), divided by 2^32; v_{0,k} =
// 2^(31-k), and for j >= 1 with primitive polynomial degree s, coefficients
// a and initial m_1..m_s: v_k = m_k 2^(32-k) (k <= s), then
// v_k = v_{k-s} ^ (v_{k-s} >> s) ^ XOR_{l=1}^{s-1} a_l v_{k-l}.
// The first 2^m points (i = 0 .. 2^m - 1) put exactly one point in each of
// the 2^m intervals [c 2^-m, (c+1) 2^-m) of every coordinate, and in 2-D
// (dimensions 0 and 1) one in every elementary box of area 2^-m.
// Deterministic: used for multistarts and infill candidates.
#ifndef FOWTCCD_SURROGATE_SOBOL_H_
#define FOWTCCD_SURROGATE_SOBOL_H_

#include <Eigen/Core>
#include <cstdint>

namespace fowtccd {

constexpr int kSobolMaxDimension = 10;

// Rows: points first .. first + n - 1 of the d-dimensional sequence.
// Throws std::invalid_argument for d outside 1..kSobolMaxDimension.
Eigen::MatrixXd SobolPoints(std::uint32_t first, int n, int d);

}  // namespace fowtccd

#endif  // FOWTCCD_SURROGATE_SOBOL_H_
