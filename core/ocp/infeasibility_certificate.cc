#include "core/ocp/infeasibility_certificate.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <utility>

#include "core/ocp/internal/banded_cholesky.h"
#include "core/ocp/internal/hinge_layout.h"

namespace fowtccd {

namespace {

// Phi must exceed this share of the magnitude of its terms: Phi sums
// ~N (n + 2 + nb) terms whose repaired parts vanish only to rounding (~1e-16
// relative each), so a smaller Phi may be rounding of a feasible problem's.
constexpr double kMargin = 1e-9;
// The least-violation windows: nodes whose violation exceeds this share of
// the largest are inside, with a lead-in of kLeadIn nodes (doubling) before
// the first and a quarter of it after the last.
constexpr double kWindowShare = 1e-3;
constexpr int kLeadIn = 100;
constexpr double kViolationShare = 1e-2;

}  // namespace

bool CertifiesInfeasibility(double phi, double magnitude) {
  return std::isfinite(phi) && phi > kMargin * magnitude;
}

std::vector<double> OutputBoundMultipliers(
    const OcpProblem& p, const std::vector<double>& lambda_hinge) {
  const internal::HingeLayout hl(p);
  const int N = p.nodes(), nb = hl.outputs;
  if (lambda_hinge.size() != static_cast<size_t>(N * hl.per_node)) return {};
  std::vector<double> nu(N * nb, 0.0);
  for (int k = 0; k < N; ++k) {
    if (!p.StateBoundsAt(k)) continue;
    for (int j = 0; j < nb; ++j)
      nu[k * nb + j] = lambda_hinge[hl.At(k, hl.Output(j))];
  }
  return nu;
}

InfeasibilityCertificate CertifyInfeasible(
    const OcpProblem& p, const std::vector<double>& lambda_hat,
    const std::vector<double>& nu_hat) {
  InfeasibilityCertificate cert;
  const int N = p.nodes(), n = p.num_states(), m = n + 2,
            nb = p.num_outputs_bounded();
  if (lambda_hat.size() != static_cast<size_t>((N - 1) * n)) return cert;
  if (!nu_hat.empty() && nu_hat.size() != static_cast<size_t>(N * nb))
    return cert;
  // nu >= 0 on the output bounds of the nodes where they hold, 0 elsewhere.
  cert.nu_output.assign(N * nb, 0.0);
  std::vector<Eigen::RowVectorXd> G(N * nb);
  std::vector<double> g0(N * nb, 0.0);
  for (int k = 0; k < N && !nu_hat.empty(); ++k) {
    if (!p.StateBoundsAt(k)) continue;
    for (int j = 0; j < nb; ++j) {
      const double v = nu_hat[k * nb + j];
      if (!(v > 0) || !std::isfinite(v)) continue;
      cert.nu_output[k * nb + j] = v;
      p.ScaledOutputBound(j, k, &G[k * nb + j], &g0[k * nb + j]);
    }
  }
  // sum_j nu_{j,k} row_{j,k}^T, the output bounds' part of q_k.
  auto output_q = [&](int k) {
    Eigen::VectorXd r = Eigen::VectorXd::Zero(m);
    for (int j = 0; j < nb; ++j) {
      const double v = cert.nu_output[k * nb + j];
      if (v > 0) r += v * G[k * nb + j].transpose();
    }
    return r;
  };
  std::vector<RowMajorMatrix> M0(N - 1), M1(N - 1);
  std::vector<Eigen::VectorXd> c0(N - 1);
  for (int k = 0; k + 1 < N; ++k) p.DefectBlocks(k, &M0[k], &M1[k], &c0[k]);

  cert.lambda_defect = lambda_hat;
  auto lam = [&](int k) {
    return Eigen::Map<Eigen::VectorXd>(cert.lambda_defect.data() + k * n, n);
  };
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> lo(m), hi(m);
  double phi = 0, magnitude = 0;
  // Adds min_{z in [lo, hi]} q^T z; false if it is -infinity.
  auto add_box_min = [&](const Eigen::VectorXd& q) {
    for (int i = 0; i < m; ++i) {
      if (q(i) == 0) continue;
      const double bound = q(i) > 0 ? lo[i] : hi[i];
      if (!std::isfinite(bound)) return false;
      phi += q(i) * bound;
      magnitude += std::abs(q(i) * bound);
    }
    return true;
  };

  for (int k = N - 1; k >= 1; --k) {
    p.VariableBounds(k, lo.data(), hi.data());
    Eigen::VectorXd a = output_q(k);
    if (k + 1 < N) a += M0[k].transpose() * lam(k);
    const Eigen::MatrixXd P = M1[k - 1].transpose();  // m x n
    // The state components that must vanish: unbounded on both sides, then
    // one-sided ones found with the wrong sign.
    std::vector<int> zero;
    for (int i = 0; i < n; ++i) {
      if (lo[i] == -inf && hi[i] == inf) zero.push_back(i);
    }
    Eigen::VectorXd q;
    for (int round = 0; round <= n; ++round) {
      if (!zero.empty()) {
        Eigen::MatrixXd PE(zero.size(), n);
        Eigen::VectorXd r(zero.size());
        const Eigen::VectorXd q0 = a + P * lam(k - 1);
        for (size_t e = 0; e < zero.size(); ++e) {
          PE.row(e) = P.row(zero[e]);
          r(e) = -q0(zero[e]);
        }
        const Eigen::VectorXd y = (PE * PE.transpose()).ldlt().solve(r);
        lam(k - 1) += PE.transpose() * y;
      }
      q = a + P * lam(k - 1);
      for (int i : zero) q(i) = 0;  // zero by construction, up to rounding
      bool added = false;
      for (int i = 0; i < n; ++i) {
        const bool wrong =
            (lo[i] == -inf && q(i) > 0) || (hi[i] == inf && q(i) < 0);
        if (wrong) zero.push_back(i), added = true;
      }
      if (!added) break;
    }
    if (!add_box_min(q)) return cert;
  }
  p.VariableBounds(0, lo.data(), hi.data());
  if (!add_box_min(M0[0].transpose() * lam(0) + output_q(0))) return cert;
  for (int k = 0; k + 1 < N; ++k) {
    const Eigen::VectorXd t = lam(k).cwiseProduct(c0[k]);
    phi += t.sum();
    magnitude += t.cwiseAbs().sum();
  }
  for (int i = 0; i < N * nb; ++i) {
    phi += cert.nu_output[i] * g0[i];
    magnitude += std::abs(cert.nu_output[i] * g0[i]);
  }
  cert.phi = phi;
  cert.magnitude = magnitude;
  cert.infeasible = CertifiesInfeasibility(phi, magnitude);
  return cert;
}

namespace {

// V restricted to the window of nodes k1..k2 (see the header): the defects
// of intervals k1..k2-1, the output bounds and simple bounds of nodes
// k1..k2, node 0's states held at 0 when k1 = 0 and z_k1 otherwise free in
// B_k1; and the pieces of its generalized Newton method. Window vectors
// hold z_k1..z_k2.
class WindowViolation {
 public:
  WindowViolation(const OcpProblem& p, int k1, int k2)
      : p_(p), k1_(k1), nw_(k2 - k1 + 1), n_(p.num_states()), nz_(n_ + 2),
        nb_(p.num_outputs_bounded()), dim_(nw_ * nz_), fixed_(k1 == 0 ? n_ : 0),
        base_(dim_, 2 * nz_ - 1), h_(dim_, 2 * nz_ - 1) {
    M0_.resize(nw_ - 1), M1_.resize(nw_ - 1), c0_.resize(nw_ - 1);
    G_.assign(nw_, RowMajorMatrix::Zero(nb_, nz_));
    g0_.assign(nw_, Eigen::VectorXd::Zero(nb_));
    lo_.resize(dim_), hi_.resize(dim_);
    for (int i = 0; i < nw_; ++i) {
      const int k = k1 + i;
      if (i + 1 < nw_) p.DefectBlocks(k, &M0_[i], &M1_[i], &c0_[i]);
      bounds_at_.push_back(nb_ > 0 && p.StateBoundsAt(k));
      for (int j = 0; j < nb_ && bounds_at_[i]; ++j) {
        Eigen::RowVectorXd row;
        p.ScaledOutputBound(j, k, &row, &g0_[i](j));
        G_[i].row(j) = row;
      }
      p.VariableBounds(k, lo_.data() + i * nz_, hi_.data() + i * nz_);
    }
    // J^T J: interval i adds [M0 M1]^T [M0 M1] to the block of (z_i,
    // z_{i+1}); the held states' rows and columns are the identity.
    RowMajorMatrix M(n_, 2 * nz_);
    for (int i = 0; i + 1 < nw_; ++i) {
      M << M0_[i], M1_[i];
      const Eigen::MatrixXd Q = M.transpose() * M;
      for (int c = 0; c < 2 * nz_; ++c) {
        for (int r = c; r < 2 * nz_; ++r) {
          const int gr = i * nz_ + r, gc = i * nz_ + c;
          if (gc >= fixed_) base_(gr, gc) += Q(r, c);
        }
      }
    }
    double scale = 1;
    for (int i = 0; i < dim_; ++i) scale = std::max(scale, base_(i, i));
    scale_ = scale;
    for (int i = 0; i < fixed_; ++i) base_(i, i) = 1.0;
  }

  // The window's part of a full vector z and back.
  Eigen::VectorXd Restrict(const std::vector<double>& z) const {
    Eigen::VectorXd w = Eigen::Map<const Eigen::VectorXd>(z.data() + k1_ * nz_, dim_);
    w.head(fixed_).setZero();
    return w;
  }
  void Extend(const Eigen::VectorXd& w, std::vector<double>* z) const {
    std::copy(w.data(), w.data() + dim_, z->begin() + k1_ * nz_);
  }

  // A point's residuals: the defects c, the output-bound values g (0 where
  // the bounds do not hold), the bound distances e = z - P_B z (0 for held
  // states); V; the gradient J^T c + G^T max(0, g) + e (0 for held states);
  // and the piece of V it lies in (which g > 0, which e > 0 or < 0).
  struct Point {
    Eigen::VectorXd z, c, g, e, grad;
    double value = 0;
    std::vector<char> piece;
  };
  Point Evaluate(Eigen::VectorXd z) const {
    Point q;
    q.z = std::move(z);
    q.c.resize((nw_ - 1) * n_);
    q.g.setZero(nw_ * nb_);
    q.grad.setZero(dim_);
    q.piece.assign(nw_ * nb_ + dim_, 0);
    for (int i = 0; i + 1 < nw_; ++i) {
      auto ci = q.c.segment(i * n_, n_);
      ci = M0_[i] * q.z.segment(i * nz_, nz_) + M1_[i] * q.z.segment((i + 1) * nz_, nz_) + c0_[i];
      q.grad.segment(i * nz_, nz_) += M0_[i].transpose() * ci;
      q.grad.segment((i + 1) * nz_, nz_) += M1_[i].transpose() * ci;
    }
    double gp2 = 0;
    for (int i = 0; i < nw_; ++i) {
      if (!bounds_at_[i]) continue;
      q.g.segment(i * nb_, nb_) = G_[i] * q.z.segment(i * nz_, nz_) + g0_[i];
      for (int j = 0; j < nb_; ++j) {
        const double g = q.g(i * nb_ + j);
        if (!(g > 0)) continue;
        q.piece[i * nb_ + j] = 1;
        q.grad.segment(i * nz_, nz_) += g * G_[i].row(j).transpose();
        gp2 += g * g;
      }
    }
    q.e = q.z - q.z.cwiseMax(lo_).cwiseMin(hi_);
    q.e.head(fixed_).setZero();
    q.grad += q.e;
    q.grad.head(fixed_).setZero();
    for (int i = 0; i < dim_; ++i) q.piece[nw_ * nb_ + i] = q.e(i) > 0 ? 1 : q.e(i) < 0 ? 2 : 0;
    q.value = 0.5 * (q.c.squaredNorm() + gp2 + q.e.squaredNorm());
    return q;
  }

  // The regularized Newton step d = -(J^T J + W + mu I)^-1 grad, W the
  // generalized Hessian of the output-bound and bound terms of q's piece;
  // false if the factorization fails.
  bool Step(const Point& q, double mu, Eigen::VectorXd* d) {
    h_ = base_;
    for (int i = fixed_; i < dim_; ++i) h_(i, i) += mu * scale_;
    for (int i = 0; i < nw_; ++i) {
      for (int j = 0; j < nb_; ++j) {
        if (!q.piece[i * nb_ + j]) continue;
        const auto row = G_[i].row(j);
        for (int c = std::max(0, fixed_ - i * nz_); c < nz_; ++c) {
          for (int r = c; r < nz_; ++r) h_(i * nz_ + r, i * nz_ + c) += row(r) * row(c);
        }
      }
    }
    for (int i = 0; i < dim_; ++i) {
      if (q.piece[nw_ * nb_ + i]) h_(i, i) += 1;
    }
    if (!h_.Factor()) return false;
    *d = -q.grad;
    return h_.Solve(d->data());
  }

  // The exact minimizer t >= 0 of phi(t) = V(z + t d), a convex piecewise
  // quadratic: phi' is continuous, piecewise linear and nondecreasing, its
  // slope changing where an output bound or a simple bound is crossed; the
  // breakpoints are walked in order until phi' reaches 0.
  double LineSearch(const Point& q, const Eigen::VectorXd& d) const {
    double slope = 0;                               // phi'' on the current piece
    std::vector<std::pair<double, double>> events;  // (t, change of phi'')
    for (int i = 0; i + 1 < nw_; ++i) {
      slope += (M0_[i] * d.segment(i * nz_, nz_) + M1_[i] * d.segment((i + 1) * nz_, nz_))
                   .squaredNorm();
    }
    for (int i = 0; i < nw_; ++i) {
      if (!bounds_at_[i]) continue;
      for (int j = 0; j < nb_; ++j) {
        const double a = q.g(i * nb_ + j), b = G_[i].row(j).dot(d.segment(i * nz_, nz_));
        if (a > 0 || (a == 0 && b > 0)) slope += b * b;
        if (b != 0 && -a / b > 0) events.emplace_back(-a / b, b > 0 ? b * b : -b * b);
      }
    }
    for (int i = fixed_; i < dim_; ++i) {
      const double di = d(i), v = q.z(i);
      if (di == 0) continue;
      const double d2 = di * di;
      if (v > hi_(i) || v < lo_(i) || (v == hi_(i) && di > 0) || (v == lo_(i) && di < 0)) {
        slope += d2;
      }
      // Moving up, crossing lo leaves a violation and crossing hi enters
      // one; moving down, the other way round.
      const double t_lo = (lo_(i) - v) / di, t_hi = (hi_(i) - v) / di;
      if (std::isfinite(t_lo) && t_lo > 0) events.emplace_back(t_lo, di > 0 ? -d2 : d2);
      if (std::isfinite(t_hi) && t_hi > 0) events.emplace_back(t_hi, di > 0 ? d2 : -d2);
    }
    std::sort(events.begin(), events.end());
    double t = 0, dphi = q.grad.dot(d);  // phi'(t)
    if (!(dphi < 0)) return 0;
    for (const auto& [te, change] : events) {
      if (slope > 0 && dphi + slope * (te - t) >= 0) return t - dphi / slope;
      dphi += slope * (te - t);
      t = te;
      slope = std::max(0.0, slope + change);
    }
    return slope > 0 ? t - dphi / slope : t;
  }

  // The certificate of the full problem from lambda = c(z), nu = max(0,
  // g(z)) on the window, extended by zero.
  InfeasibilityCertificate Certificate(const Point& q) const {
    const int N = p_.nodes();
    std::vector<double> lambda((N - 1) * n_, 0.0), nu(N * nb_, 0.0);
    std::copy(q.c.data(), q.c.data() + q.c.size(), lambda.begin() + k1_ * n_);
    for (int i = 0; i < nw_ * nb_; ++i) nu[k1_ * nb_ + i] = std::max(0.0, q.g(i));
    return CertifyInfeasible(p_, lambda, nu);
  }

 private:
  const OcpProblem& p_;
  const int k1_, nw_, n_, nz_, nb_, dim_, fixed_;
  std::vector<RowMajorMatrix> M0_, M1_, G_;
  std::vector<Eigen::VectorXd> c0_, g0_;
  std::vector<char> bounds_at_;
  Eigen::VectorXd lo_, hi_;
  internal::BandedCholesky base_, h_;
  double scale_ = 1;
};

// V at or below this is a feasible point to rounding: no certificate exists.
constexpr double kFeasibleValue = 1e-20;
// A step that lowers V by less than this fraction has stalled.
constexpr double kStall = 1e-13;
// The proximal weight mu, relative to the largest diagonal entry of J^T J:
// its start and floor (V is flat along the dynamics' free directions, where
// only mu keeps the system definite), its ceiling 1.
constexpr double kProximalStart = 1e-6;
constexpr double kProximalMin = 1e-10;

// Newton's method on the window from w (at most *budget iterations, which it
// spends); the certificate it ends with, w its last point.
InfeasibilityCertificate MinimizeWindow(WindowViolation& lv, Eigen::VectorXd* w, int* budget) {
  InfeasibilityCertificate cert;
  WindowViolation::Point q = lv.Evaluate(std::move(*w));
  Eigen::VectorXd d;
  bool checked = false;  // the certificate of q has been checked
  double mu = kProximalStart;
  while (*budget > 0 && q.value > kFeasibleValue) {
    if (!lv.Step(q, mu, &d)) break;
    --*budget;
    // The full step when it lowers V (it solves the quadratic of q's piece),
    // else the exact minimum along it.
    double t = 1;
    WindowViolation::Point next = lv.Evaluate(q.z + d);
    if (!(next.value < q.value)) {
      t = lv.LineSearch(q, d);
      next = lv.Evaluate(q.z + t * d);
    }
    const bool stalled = !(next.value < q.value * (1 - kStall));
    const bool same_piece = next.piece == q.piece;
    if (next.value <= q.value) q = std::move(next), checked = false;
    // Levenberg's rule on the proximal weight: smaller after a full step,
    // larger after a step the kinks cut short.
    if (t == 1) {
      mu = std::max(kProximalMin, mu / 3);
    } else if (t < 0.9) {
      mu = std::min(1.0, mu * 2);
    }
    // Near a minimizer: a full step, one that stayed in its piece of V (a
    // Newton step of the right quadratic), or one that made no progress.
    if (t == 1 || same_piece || stalled) {
      cert = lv.Certificate(q);
      checked = true;
      if (cert.infeasible || stalled) break;
    }
  }
  if (!checked && q.value > kFeasibleValue) cert = lv.Certificate(q);
  *w = std::move(q.z);
  return cert;
}

// The nodes where a certificate of p lives: the first and last interval
// whose multiplier |lambda_k| exceeds kWindowShare of the largest (-1, -1
// when lambda is 0 or of the wrong size).
std::pair<int, int> Supported(const OcpProblem& p, const std::vector<double>& lambda) {
  const int N = p.nodes(), n = p.num_states();
  if (lambda.size() != static_cast<size_t>((N - 1) * n)) return {-1, -1};
  std::vector<double> v(N - 1);
  for (int k = 0; k + 1 < N; ++k) {
    v[k] = Eigen::Map<const Eigen::VectorXd>(lambda.data() + k * n, n).norm();
  }
  const double top = *std::max_element(v.begin(), v.end());
  if (!(top > 0) || !std::isfinite(top)) return {-1, -1};
  int a = -1, b = -1;
  for (int k = 0; k + 1 < N; ++k) {
    if (v[k] > kWindowShare * top) b = k + 1, a = a < 0 ? k : a;
  }
  return {a, b};
}

// The nodes where z violates p's output bounds or simple bounds: the first
// and last whose squared violation exceeds kViolationShare of the largest
// (-1, -1 when there is none).
std::pair<int, int> Violated(const OcpProblem& p, const std::vector<double>& z) {
  const WindowViolation all(p, 0, p.nodes() - 1);
  const WindowViolation::Point q = all.Evaluate(all.Restrict(z));
  const int N = p.nodes(), m = p.vars_per_node(), nb = p.num_outputs_bounded();
  std::vector<double> v(N, 0.0);
  for (int k = 0; k < N; ++k) {
    for (int j = 0; j < nb; ++j) v[k] += std::pow(std::max(0.0, q.g(k * nb + j)), 2);
    v[k] += q.e.segment(k * m, m).squaredNorm();
  }
  const double top = *std::max_element(v.begin(), v.end());
  int a = -1, b = -1;
  for (int k = 0; k < N && top > 0; ++k) {
    if (v[k] > kViolationShare * top) b = k, a = a < 0 ? k : a;
  }
  return {a, b};
}

}  // namespace

InfeasibilityCertificate CertifyByLeastViolation(
    const OcpProblem& p, const std::vector<double>& z_start,
    const std::vector<double>& lambda_start, int max_iterations, int* iterations,
    std::vector<double>* z_end) {
  InfeasibilityCertificate cert;
  if (iterations) *iterations = 0;
  if (z_start.size() != static_cast<size_t>(p.num_vars())) return cert;
  const int N = p.nodes();
  std::vector<double> z = z_start;
  auto [a, b] = Supported(p, lambda_start);
  if (a < 0 || b - a > N / 2) std::tie(a, b) = Violated(p, z);
  if (a < 0) a = 0, b = N - 1;
  int budget = max_iterations;
  // Windows about the multipliers' support, the lead-in doubling from
  // kLeadIn nodes, until the whole horizon.
  for (int lead = kLeadIn; budget > 0; lead *= 2) {
      const int k1 = std::max(0, a - lead), k2 = std::min(N - 1, b + lead / 4);
      WindowViolation lv(p, k1, k2);
        Eigen::VectorXd w = lv.Restrict(z);
      cert = MinimizeWindow(lv, &w, &budget);
      lv.Extend(w, &z);
      if (cert.infeasible || (k1 == 0 && k2 == N - 1)) break;
  }
  if (iterations) *iterations = max_iterations - budget;
  if (z_end) *z_end = std::move(z);
  return cert;
}

}  // namespace fowtccd
