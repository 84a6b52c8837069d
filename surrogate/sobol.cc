#include "surrogate/sobol.h"

#include <stdexcept>
#include <string>

namespace fowtccd {
namespace {

struct Primitive {
  int s, a, m[5];
};
// Dimensions 2..10 of new-joe-kuo-6.21201 (d, s, a, m_i).
constexpr Primitive kJoeKuo[kSobolMaxDimension - 1] = {
    {1, 0, {1}},          {2, 1, {1, 3}},          {3, 1, {1, 3, 1}},
    {3, 2, {1, 1, 1}},    {4, 1, {1, 1, 3, 3}},    {4, 4, {1, 3, 5, 13}},
    {5, 2, {1, 1, 5, 5, 17}}, {5, 4, {1, 1, 5, 5, 5}}, {5, 7, {1, 1, 7, 11, 19}},
};

void DirectionNumbers(int j, std::uint32_t v[32]) {
  if (j == 0) {
    for (int k = 0; k < 32; ++k) v[k] = std::uint32_t{1} << (31 - k);
    return;
  }
  const Primitive& p = kJoeKuo[j - 1];
  for (int k = 0; k < p.s; ++k) v[k] = std::uint32_t(p.m[k]) << (31 - k);
  for (int k = p.s; k < 32; ++k) {
    v[k] = v[k - p.s] ^ (v[k - p.s] >> p.s);
    for (int l = 1; l < p.s; ++l) {
      if ((p.a >> (p.s - 1 - l)) & 1) v[k] ^= v[k - l];
    }
  }
}

}  // namespace

Eigen::MatrixXd SobolPoints(std::uint32_t first, int n, int d) {
  if (d < 1 || d > kSobolMaxDimension || n < 0) {
    throw std::invalid_argument("SobolPoints: dimension " + std::to_string(d) +
                                " outside 1.." +
                                std::to_string(kSobolMaxDimension));
  }
  Eigen::MatrixXd out(n, d);
  for (int j = 0; j < d; ++j) {
    std::uint32_t v[32];
    DirectionNumbers(j, v);
    for (int r = 0; r < n; ++r) {
      const std::uint32_t i = first + std::uint32_t(r);
      const std::uint32_t g = i ^ (i >> 1);
      std::uint32_t x = 0;
      for (int k = 0; k < 32; ++k) {
        if ((g >> k) & 1) x ^= v[k];
      }
      out(r, j) = x / 4294967296.0;
    }
  }
  return out;
}

}  // namespace fowtccd
