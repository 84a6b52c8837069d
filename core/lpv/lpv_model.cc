#include "core/lpv/lpv_model.h"

#include <cmath>

#include "core/util/error.h"

namespace fowtccd {

namespace {
const Eigen::MatrixXd& Mat(const LinearPoint& p, int which) {
  switch (which) {
    case 0:
      return p.A;
    case 1:
      return p.B;
    case 2:
      return p.C;
    default:
      return p.D;
  }
}
Eigen::MatrixXd& Mat(LinearPoint* p, int which) {
  switch (which) {
    case 0:
      return p->A;
    case 1:
      return p->B;
    case 2:
      return p->C;
    default:
      return p->D;
  }
}
}  // namespace

LpvModel LpvModel::Build(LinearModelSet set, const LpvOptions& options) {
  set.Validate();
  if (!(options.zero_tolerance >= 0) || !std::isfinite(options.zero_tolerance)) {
    throw InputError("LPV zero_tolerance must be >= 0");
  }
  LpvModel m;
  m.options_ = options;
  const size_t nw = set.points.size();
  // P2: structural pattern per matrix.
  for (int which = 0; which < 4; ++which) {
    const Eigen::MatrixXd& first = Mat(set.points[0], which);
    double scale = 0;
    for (const auto& p : set.points) {
      scale = std::max(scale, Mat(p, which).cwiseAbs().maxCoeff());
    }
    const double tol = options.zero_tolerance * scale;
    for (int i = 0; i < first.rows(); ++i) {
      for (int j = 0; j < first.cols(); ++j) {
        int nonzero = 0;
        for (const auto& p : set.points) nonzero += std::abs(Mat(p, which)(i, j)) > tol;
        ++m.sparsity_.entries;
        if (nonzero > 0) {
          ++m.sparsity_.nonzero_union;
          m.slots_.push_back({which, i, j});
        }
        if (nonzero == static_cast<int>(nw)) ++m.sparsity_.nonzero_all;
      }
    }
  }
  m.xop_first_ = static_cast<int>(m.slots_.size());
  for (int i = 0; i < set.num_states(); ++i) m.slots_.push_back({4, i, 0});
  for (int i = 0; i < set.num_inputs(); ++i) m.slots_.push_back({5, i, 0});
  for (int i = 0; i < set.num_outputs(); ++i) m.slots_.push_back({6, i, 0});
  Eigen::MatrixXd y(nw, m.slots_.size());
  for (size_t k = 0; k < nw; ++k) {
    const LinearPoint& p = set.points[k];
    for (size_t c = 0; c < m.slots_.size(); ++c) {
      const Slot& s = m.slots_[c];
      switch (s.matrix) {
        case 4:
          y(k, c) = p.xop(s.row);
          break;
        case 5:
          y(k, c) = p.uop(s.row);
          break;
        case 6:
          y(k, c) = p.yop(s.row);
          break;
        default:
          y(k, c) = Mat(p, s.matrix)(s.row, s.col);
      }
    }
  }
  m.pchip_ = Pchip(set.winds(), std::move(y), options.extrapolation);
  m.set_ = std::move(set);
  return m;
}

void LpvModel::Scatter(const Eigen::Ref<const Eigen::VectorXd>& ch, double wind,
                       LinearPoint* out) const {
  const int n = set_.num_states(), mi = set_.num_inputs(), p = set_.num_outputs();
  out->wind_mps = wind;
  out->A.setZero(n, n);
  out->B.setZero(n, mi);
  out->C.setZero(p, n);
  out->D.setZero(p, mi);
  out->xop.resize(n);
  out->uop.resize(mi);
  out->yop.resize(p);
  for (size_t c = 0; c < slots_.size(); ++c) {
    const Slot& s = slots_[c];
    switch (s.matrix) {
      case 4:
        out->xop(s.row) = ch(c);
        break;
      case 5:
        out->uop(s.row) = ch(c);
        break;
      case 6:
        out->yop(s.row) = ch(c);
        break;
      default:
        Mat(out, s.matrix)(s.row, s.col) = ch(c);
    }
  }
}

LinearPoint LpvModel::Evaluate(double wind, Eigen::VectorXd* dxop_dw) const {
  Eigen::VectorXd ch(pchip_.num_channels()), d;
  // Derivatives of the operating-point states only.
  pchip_.Evaluate(wind, ch, dxop_dw ? &d : nullptr, xop_first_, set_.num_states());
  LinearPoint out;
  Scatter(ch, wind, &out);
  if (dxop_dw) *dxop_dw = d;
  return out;
}

void LpvModel::EvaluateBatch(const Eigen::VectorXd& winds, LpvBatch* out) const {
  const int N = static_cast<int>(winds.size());
  const int K = pchip_.num_channels(), n = set_.num_states();
  out->winds = winds;
  out->values.resize(K, N);
  out->dxop_dw.resize(n, N);
  Eigen::VectorXd d(n);
  for (int k = 0; k < N; ++k) {
    pchip_.Evaluate(winds(k), out->values.col(k), &d, xop_first_, n);
    out->dxop_dw.col(k) = d;
  }
}

void LpvModel::Unpack(const LpvBatch& batch, int node, LinearPoint* out) const {
  Scatter(batch.values.col(node), batch.winds(node), out);
}

}  // namespace fowtccd
