#include "core/linear/linear_model_set.h"

#include "core/util/error.h"

namespace fowtccd {

std::vector<double> LinearModelSet::winds() const {
  std::vector<double> w;
  for (const auto& p : points) w.push_back(p.wind_mps);
  return w;
}

namespace {
int Find(const std::vector<std::string>& names, const std::string& n) {
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == n) return static_cast<int>(i);
  }
  return -1;
}
}  // namespace

int LinearModelSet::StateIndex(const std::string& n) const {
  return Find(state_names, n);
}
int LinearModelSet::InputIndex(const std::string& n) const {
  return Find(input_names, n);
}
int LinearModelSet::OutputIndex(const std::string& n) const {
  return Find(output_names, n);
}

void LinearModelSet::Validate() const {
  const int n = num_states(), m = num_inputs(), p = num_outputs();
  if (points.size() < 2) {
    throw InputError(source + ": an LPV model needs linear models at two or "
                              "more wind speeds, got " +
                     std::to_string(points.size()));
  }
  for (size_t k = 0; k < points.size(); ++k) {
    const LinearPoint& lp = points[k];
    const std::string at = source + ": model at " + Num(lp.wind_mps) + " m/s: ";
    if (k > 0 && !(lp.wind_mps > points[k - 1].wind_mps)) {
      throw InputError(at + "wind speeds must be strictly increasing (previous " +
                       Num(points[k - 1].wind_mps) + " m/s)");
    }
    auto check = [&](const Eigen::MatrixXd& M, int r, int c, const char* what) {
      if (M.rows() != r || M.cols() != c) {
        throw InputError(at + what + " is " + std::to_string(M.rows()) + " x " +
                         std::to_string(M.cols()) + ", expected " +
                         std::to_string(r) + " x " + std::to_string(c) +
                         " (P1: the structure must not change with wind)");
      }
      if (!M.allFinite()) throw InputError(at + what + " has non-finite entries");
    };
    check(lp.A, n, n, "A");
    check(lp.B, n, m, "B");
    check(lp.C, p, n, "C");
    check(lp.D, p, m, "D");
    check(lp.xop, n, 1, "xop");
    check(lp.uop, m, 1, "uop");
    check(lp.yop, p, 1, "yop");
  }
}

}  // namespace fowtccd
