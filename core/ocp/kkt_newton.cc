#include "core/ocp/internal/kkt_newton.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "core/ocp/internal/banded_lu.h"
#include "core/ocp/internal/hinge_layout.h"
#include "core/ocp/internal/kkt_costs.h"
#include "core/util/clock.h"

namespace fowtccd::internal {

namespace {
// The constant c of the projections z - clamp(z - c s) and min(nu, -c g)
// (scaled units): it decides the sweep's path (which bounds an iterate
// takes as active), not its solutions; small c trusts an iterate's position
// relative to its bounds more than its multiplier estimates (docs/ocp.md).
constexpr double kProjectionConstant = 0.1;
// A sweep has solved F = 0 when |F| is at most this.
constexpr double kNewtonTolerance = 1e-10;
// The most steps of one sweep.
constexpr int kMaxSweepSteps = 30;
// A sweep diverges when 1/2 |F|^2 exceeds both kDivergenceGrowth times its
// start and kDivergenceFloor.
constexpr double kDivergenceGrowth = 1e4;
constexpr double kDivergenceFloor = 1e2;
// A sweep that stopped unsolved after more than kCycleMinSteps steps with at
// most kCycleMaxChanges decisions still changing cycles among a few near-
// degenerate bounds: the caller waits for a much better start before the
// next one.
constexpr int kCycleMinSteps = 6;
constexpr int kCycleMaxChanges = 10;
// Output bounds farther than this (scaled: a fraction of the bound) from
// active at the start, with zero multipliers, get no multiplier unknowns.
constexpr double kLiveMargin = 0.1;
// Regularized steps: the first kRegularizedSteps steps, at iterates where
// more than kRegularizeMinChanges decisions changed, solve
// (J - kRegularization E) dx = -F, E the identity on the defect rows'
// diagonal (a primal-dual regularization: the near-singular KKT matrix of a
// wrong first active set no longer throws the sweep far away). Later steps
// are exact, so the solution is unchanged (docs/ocp.md).
constexpr double kRegularization = 2e-4;
constexpr int kRegularizedSteps = 2;
constexpr int kRegularizeMinChanges = 50;
// A multiplier of a simple bound is recovered where z_i is within this of
// the bound (scaled).
constexpr double kAtBound = 1e-9;

// |F|_inf of the KKT residual at (z, lam, nu) with every projection decided
// there (no frozen decisions) and the projection constant 1: the
// test every result of a sweep has to pass.
double TrueKktResidual(const OcpProblem& p, const ScaledTranscription& d,
                       const std::vector<double>& z, const std::vector<double>& lam,
                       const std::vector<double>& nu) {
  const int N = d.N, n = d.n, nz = d.nz, nb = d.nb;
  double m = 0;
  std::vector<double> r(std::max(nz, std::max(n, nb)));
  auto take = [&](int k) {
    for (int i = 0; i < k; ++i) m = std::max(m, std::abs(r[i]));
  };
  for (int k = 0; k < N; ++k) {
    const double* b[4];
    int q = 0;
    b[q++] = z.data() + k * nz;
    if (k > 0) b[q++] = lam.data() + (k - 1) * n;
    if (k + 1 < N) b[q++] = lam.data() + k * n;
    if (nb > 0) b[q++] = nu.data() + k * nb;
    StationarityCost(d, k, 1.0).Evaluate(b, r.data(), nullptr);
    take(nz);
    if (k + 1 < N) {
      const double* bd[2] = {z.data() + k * nz, z.data() + (k + 1) * nz};
      KktDefectCost(d, k, 1.0).Evaluate(bd, r.data(), nullptr);
      take(n);
    }
    if (nb > 0) {
      const double* bc[2] = {nu.data() + k * nb, z.data() + k * nz};
      ComplementarityCost(d, k, p.StateBoundsAt(k), 1.0).Evaluate(bc, r.data(), nullptr);
      take(nb);
    }
  }
  return m;
}

// The stopping rules of a sweep, one call per iterate (iteration 0: the
// start), after the residuals recorded F there in the sweep.
class SweepStop {
 public:
  enum class Verdict { kContinue, kSolved, kGiveUp };
  SweepStop(const CeresOcpOptions& opt, const ActiveSetSweep& sweep)
      : sweep_(sweep), trace_(opt.trace),
        // The sweep's |F| has its stationarity and complementarity rows
        // scaled by c; the result is checked with c = 1 (TrueKktResidual).
        optimality_(opt.optimality_tolerance * std::min(1.0, kProjectionConstant)),
        cost_(0.5 * kNewtonTolerance * kNewtonTolerance) {}
  Verdict Check(int iteration) {
    const double f = sweep_.cost();
    if (trace_) {
      *trace_ << "  Newton iteration " << iteration << ": |F|^2/2 " << f << ", "
              << sweep_.changes() << " active-set changes\n";
    }
    if (first_ < 0) first_ = f;
    if (f <= cost_) return Verdict::kSolved;
    // After a step (defects then solved exactly): as optimal as the
    // augmented Lagrangian's own stopping test.
    if (iteration >= 1 && sweep_.max_abs() <= optimality_) return Verdict::kSolved;
    // No test of slow progress: a sweep whose |F| stagnates while its active
    // set still moves often converges later (docs/ocp.md); the step limit
    // ends it.
    const bool diverging = f > kDivergenceGrowth * first_ && f > kDivergenceFloor;
    return diverging ? Verdict::kGiveUp : Verdict::kContinue;
  }

 private:
  const ActiveSetSweep& sweep_;
  std::ostream* trace_;
  double optimality_, cost_;
  double first_ = -1;
};

// The active-set sweep's Newton steps: F and its Jacobian assembled in node
// order (unknowns [z_k, nu_k, lambda_k], rows [stationarity k,
// complementarity k, defect k], so that J is banded with bandwidths of about
// two node vectors) and the step J dx = -F solved by banded LU (LAPACK).
class BandedNewton {
 public:
  void AddParameterBlock(double* p, int size, int column) {
    index_[p] = static_cast<int>(params_.size());
    params_.push_back({p, size, column});
  }
  void AddResidualBlock(const ceres::CostFunction* f, std::vector<double*> blocks, int row) {
    Residual r{f, std::move(blocks), row, {}};
    for (double* b : r.blocks) {
      const auto it = index_.find(b);
      if (it == index_.end()) throw std::logic_error("BandedNewton: unknown parameter block");
      r.params.push_back(it->second);
    }
    residuals_.push_back(std::move(r));
  }
  // Coordinates that the step keeps (node 0's states): their rows of F
  // must be zero, and become rows of the identity.
  void Hold(int first, int count) { held_.push_back({first, count}); }
  // Rows whose diagonal entry the regularized step lowers (the defect rows:
  // their diagonal is the defect multiplier's column).
  void Regularize(int first, int count) {
    for (int i = first; i < first + count; ++i) regularized_.push_back(i);
  }
  // Sizes the system: square, with the bandwidths its blocks need.
  void Finalize() {
    int n = 0, kl = 0, ku = 0;
    for (const Param& q : params_) n = std::max(n, q.column + q.size);
    int rows = 0;
    for (const Residual& r : residuals_) {
      const int m = r.f->num_residuals();
      rows = std::max(rows, r.row + m);
      for (int q : r.params) {
        const Param& pq = params_[q];
        kl = std::max(kl, r.row + m - 1 - pq.column);
        ku = std::max(ku, pq.column + pq.size - 1 - r.row);
      }
    }
    if (rows != n) throw std::logic_error("BandedNewton: the system is not square");
    lu_ = std::make_unique<BandedLu>(n, kl, ku);
    F_.assign(n, 0.0);
  }
  // F and J at the current parameters (the residuals decide their
  // projections as the sweep's state says). False if a residual fails.
  bool Evaluate() {
    lu_->SetZero();
    std::vector<double*>& jp = jacobian_blocks_;
    for (const Residual& r : residuals_) {
      const int m = r.f->num_residuals();
      const auto& sizes = r.f->parameter_block_sizes();
      size_t total = 0;
      for (int s : sizes) total += static_cast<size_t>(m) * s;
      if (scratch_.size() < total) scratch_.resize(total);
      jp.clear();
      size_t off = 0;
      for (int s : sizes) {
        jp.push_back(scratch_.data() + off);
        off += static_cast<size_t>(m) * s;
      }
      if (!r.f->Evaluate(r.blocks.data(), F_.data() + r.row, jp.data())) return false;
      for (size_t q = 0; q < r.params.size(); ++q) {
        const Param& pq = params_[r.params[q]];
        for (int i = 0; i < m; ++i) {
          for (int j = 0; j < pq.size; ++j) {
            const double v = jp[q][i * pq.size + j];
            if (v != 0) (*lu_)(r.row + i, pq.column + j) = v;
          }
        }
      }
    }
    for (const auto& [first, count] : held_) {
      for (int i = first; i < first + count; ++i) {
        F_[i] = 0;
        for (int c = std::max(0, i - lu_->kl()); c <= std::min(lu_->n() - 1, i + lu_->ku()); ++c) {
          (*lu_)(i, c) = 0;
        }
        (*lu_)(i, i) = 1;
      }
    }
    return true;
  }
  // The Newton step: parameters += dx with (J - delta E) dx = -F, E the
  // identity on the Regularize rows. False (parameters unchanged) when that
  // matrix is singular.
  bool Step(double delta) {
    for (int r : regularized_) (*lu_)(r, r) -= delta;
    if (!lu_->Factor()) return false;
    dx_.resize(F_.size());
    for (size_t i = 0; i < F_.size(); ++i) dx_[i] = -F_[i];
    if (!lu_->Solve(dx_.data())) return false;
    for (const Param& q : params_) {
      for (int j = 0; j < q.size; ++j) q.p[j] += dx_[q.column + j];
    }
    return true;
  }

 private:
  struct Param {
    double* p;
    int size, column;
  };
  struct Residual {
    const ceres::CostFunction* f;
    std::vector<double*> blocks;
    int row;
    std::vector<int> params;  // indices into params_
  };
  std::vector<Param> params_;
  std::unordered_map<const double*, int> index_;  // into params_
  std::vector<Residual> residuals_;
  std::vector<std::pair<int, int>> held_;
  std::vector<int> regularized_;
  std::unique_ptr<BandedLu> lu_;
  std::vector<double> F_, dx_, scratch_;
  std::vector<double*> jacobian_blocks_;  // into scratch_, per residual
};

// One PDAS run on the banded system, from the current parameters: at most
// kMaxSweepSteps steps. Returns whether F was solved; *evaluations counts
// the iterates (the start included).
bool RunBandedSweep(BandedNewton* system, ActiveSetSweep* sweep, SweepStop* stop,
                    int* evaluations, std::string* message) {
  for (int e = 0;; ++e) {
    sweep->BeginIterate();
    *evaluations += 1;
    if (!system->Evaluate()) {
      *message = "a KKT residual could not be evaluated";
      return false;
    }
    switch (stop->Check(e)) {
      case SweepStop::Verdict::kSolved:
        return true;
      case SweepStop::Verdict::kGiveUp:
        *message = "the active-set sweep stopped converging";
        return false;
      default:
        break;
    }
    if (e >= kMaxSweepSteps) {
      *message = "the active-set sweep reached its step limit";
      return false;
    }
    const bool regularize = e < kRegularizedSteps && sweep->changes() > kRegularizeMinChanges;
    if (!system->Step(regularize ? kRegularization : 0.0)) {
      *message = "singular KKT matrix in the active-set sweep";
      return false;
    }
  }
}

// The unknowns of F: node vectors z, defect multipliers lam ((N-1) n),
// output-bound multipliers nu (N nb, at least one entry).
struct KktUnknowns {
  std::vector<double> z, lam, nu;
};

// The unknowns from a result in the augmented-Lagrangian layout (x_0 = 0).
KktUnknowns FromAugmentedLagrangian(const ScaledTranscription& d, const HingeLayout& hl,
                                    const OcpResult& start) {
  KktUnknowns u;
  u.z = start.z;
  for (int i = 0; i < d.n; ++i) u.z[i] = 0;
  u.lam = start.lambda_defect;
  u.nu.assign(std::max(1, d.N * d.nb), 0.0);
  for (int k = 0; k < d.N; ++k) {
    for (int j = 0; j < d.nb; ++j) u.nu[k * d.nb + j] = start.lambda_hinge[hl.At(k, hl.Output(j))];
  }
  return u;
}

// The nodes that get output-bound multiplier unknowns: those whose outputs
// are within kLiveMargin of their bounds at the start, or whose multipliers
// are positive there. Elsewhere nu_k is set to zero and held there; the
// final check (TrueKktResidual, over every node) rejects a result that
// violates an output bound at such a node.
std::vector<char> LiveOutputNodes(const OcpProblem& p, const ScaledTranscription& d,
                                  KktUnknowns* u) {
  const int N = d.N, nb = d.nb, nz = d.nz;
  std::vector<char> live(N, 0);
  if (nb == 0) return live;
  for (int k = 0; k < N; ++k) {
    bool near = false;
    for (int j = 0; j < nb && p.StateBoundsAt(k); ++j) {
      near |= d.OutputBound(k, j, u->z.data() + k * nz) > -kLiveMargin || u->nu[k * nb + j] > 0;
    }
    live[k] = near;
    if (!near) std::fill(u->nu.begin() + k * nb, u->nu.begin() + (k + 1) * nb, 0.0);
  }
  return live;
}

// The residual blocks of F on the unknowns u, in node order: node k's
// block of unknowns and rows starts at base[k] with z_k (stationarity
// rows), then nu_k (complementarity rows) where live, then lambda_k (defect
// rows) for k < N - 1.
struct KktSystem {
  struct Block {
    std::unique_ptr<ceres::CostFunction> f;
    std::vector<double*> params;
    int row;
  };
  std::vector<Block> blocks;
  std::vector<int> stationarity;  // node k's stationarity block in blocks
  std::vector<int> base;          // N + 1 offsets
  int NuAt(int k, const ScaledTranscription& d) const { return base[k] + d.nz; }
  int LamAt(int k, const ScaledTranscription& d, const std::vector<char>& live) const {
    return base[k] + d.nz + (live[k] ? d.nb : 0);
  }
};

KktSystem BuildKktSystem(const OcpProblem& p, const ScaledTranscription& d,
                         const std::vector<char>& live, ActiveSetSweep* sweep,
                         KktUnknowns* u) {
  const int N = d.N, n = d.n, nz = d.nz, nb = d.nb;
  const double c = kProjectionConstant;
  KktSystem s;
  s.base.assign(N + 1, 0);
  for (int k = 0; k < N; ++k) {
    s.base[k + 1] = s.base[k] + nz + (live[k] ? nb : 0) + (k + 1 < N ? n : 0);
  }
  s.stationarity.resize(N);
  double* z = u->z.data();
  double* lam = u->lam.data();
  double* nu = u->nu.data();
  for (int k = 0; k < N; ++k) {
    std::vector<double*> sb{z + k * nz};
    if (k > 0) sb.push_back(lam + (k - 1) * n);
    if (k + 1 < N) sb.push_back(lam + k * n);
    if (live[k]) sb.push_back(nu + k * nb);
    s.stationarity[k] = static_cast<int>(s.blocks.size());
    s.blocks.push_back(
        {std::make_unique<StationarityCost>(d, k, c, sweep, live[k] != 0), sb, s.base[k]});
    if (live[k]) {
      s.blocks.push_back({std::make_unique<ComplementarityCost>(d, k, p.StateBoundsAt(k), c, sweep),
                          {nu + k * nb, z + k * nz}, s.NuAt(k, d)});
    }
    if (k + 1 < N) {
      s.blocks.push_back({std::make_unique<KktDefectCost>(d, k, 1.0, sweep),
                          {z + k * nz, z + (k + 1) * nz}, s.LamAt(k, d, live)});
    }
  }
  return s;
}

// The sweep on s from the current unknowns: whether it solved F, its
// iterates (*steps) and, when not solved, why (*message).
bool Sweep(const ScaledTranscription& d, const std::vector<char>& live, const KktSystem& s,
           KktUnknowns* u, ActiveSetSweep* sweep, SweepStop* stop, int* steps,
           std::string* message) {
  const int N = d.N, n = d.n, nz = d.nz, nb = d.nb;
  BandedNewton system;
  for (int k = 0; k < N; ++k) {
    system.AddParameterBlock(u->z.data() + k * nz, nz, s.base[k]);
    if (live[k]) system.AddParameterBlock(u->nu.data() + k * nb, nb, s.NuAt(k, d));
    if (k + 1 < N) {
      system.AddParameterBlock(u->lam.data() + k * n, n, s.LamAt(k, d, live));
      system.Regularize(s.LamAt(k, d, live), n);
    }
  }
  for (const KktSystem::Block& b : s.blocks) system.AddResidualBlock(b.f.get(), b.params, b.row);
  system.Hold(0, n);  // x_0 = 0
  system.Finalize();
  return RunBandedSweep(&system, sweep, stop, steps, message);
}

// The hinge multipliers of the augmented-Lagrangian layout at the unknowns
// u: a simple bound's is the stationarity gradient's component -side s_i
// where z_i is on the bound (and positive), an output bound's is nu.
std::vector<double> HingeMultipliers(const OcpProblem& p, const ScaledTranscription& d,
                                     const HingeLayout& hl, const KktSystem& s,
                                     const KktUnknowns& u) {
  const int N = d.N, nz = d.nz, nb = d.nb;
  std::vector<double> lh(static_cast<size_t>(N) * hl.per_node, 0.0);
  std::vector<double> g(nz);
  for (int k = 0; k < N; ++k) {
    const KktSystem::Block& b = s.blocks[s.stationarity[k]];
    static_cast<const StationarityCost&>(*b.f).Gradient(b.params.data(), g.data());
    const double* zk = u.z.data() + k * nz;
    for (int h = 0; h < kNumSimpleHinges; ++h) {
      const SimpleHinge& sh = kSimpleHinges[h];
      if (sh.is_state() && !p.StateBoundsAt(k)) continue;
      const int i = sh.Index(p);
      const double bound = sh.side < 0 ? d.lo[k](i) : d.hi[k](i);
      if (std::abs(zk[i] - bound) <= kAtBound) lh[hl.At(k, h)] = std::max(0.0, -sh.side * g[i]);
    }
    for (int j = 0; j < nb; ++j) lh[hl.At(k, hl.Output(j))] = std::max(0.0, u.nu[k * nb + j]);
  }
  return lh;
}
}  // namespace

// Newton's method on the KKT conditions (internal/kkt_costs.h) from a
// previous result's z and multipliers: the square piecewise-linear system
// F = 0 by the primal-dual active-set sweep with banded-LU steps.
OcpResult SolveKktFrom(const OcpProblem& p, const ScaledTranscription& d,
                       const CeresOcpOptions& opt, const OcpResult& start,
                       bool* cycled) {
  const double t0 = SteadySeconds();
  const HingeLayout hl(p);
  KktUnknowns u = FromAugmentedLagrangian(d, hl, start);
  const std::vector<char> live = LiveOutputNodes(p, d, &u);
  if (opt.trace && d.nb > 0) {
    *opt.trace << "  output-bound multipliers at " << std::count(live.begin(), live.end(), 1)
               << " of " << d.N << " nodes\n";
  }
  ActiveSetSweep sweep;
  const KktSystem system = BuildKktSystem(p, d, live, &sweep, &u);
  SweepStop stop(opt, sweep);
  int steps = 0;
  std::string message;
  const bool converged = Sweep(d, live, system, &u, &sweep, &stop, &steps, &message);
  // Every decision made afresh at the end point, with c = 1.
  const double fmax = TrueKktResidual(p, d, u.z, u.lam, u.nu);
  // Stopped close to the end (few active-set changes left) but not solved:
  // the sweep cycles among a few near-degenerate bounds.
  if (cycled) {
    *cycled = !converged && sweep.changes() <= kCycleMaxChanges && steps > kCycleMinSteps;
  }
  OcpResult result;
  result.summary.backend = "ceres";
  result.summary.iterations = steps;
  result.summary.outer_iterations = 0;
  result.summary.solve_time_s =
      (SteadySeconds() - t0);
  const double f_tolerance = std::max(opt.optimality_tolerance, kNewtonTolerance);
  const bool solved = converged && fmax <= f_tolerance;
  const double dmax = p.MaxDefect(u.z.data()), vmax = p.MaxViolation(u.z.data());
  if (opt.trace) {
    *opt.trace << "  |F|_inf with every decision afresh at the returned point " << fmax << "\n";
    *opt.trace << "Newton on the KKT conditions (active-set steps, banded LU): " << steps
               << " iterations, last |F|^2/2 " << sweep.cost()
               << "; at the returned point max defect " << dmax << ", max violation " << vmax
               << ", "
               << (SteadySeconds() - t0)
               << " s\n";
  }
  if (solved && dmax <= opt.defect_tolerance && vmax <= opt.violation_tolerance) {
    result.summary.status = OcpStatus::kOptimal;
    result.summary.message = "Newton on the KKT conditions converged from the warm start";
  } else {
    result.summary.status = OcpStatus::kFailed;
    result.summary.message = "Newton on the KKT conditions did not converge: " + message;
  }
  // Multipliers in the augmented-Lagrangian layout, for the next warm start.
  result.lambda_hinge = HingeMultipliers(p, d, hl, system, u);
  result.lambda_defect = u.lam;
  result.z = std::move(u.z);
  FinishSummary(p, result.z, &result.summary);
  return result;
}

}  // namespace fowtccd::internal
