#include "core/lpv/plant_grid.h"

#include <algorithm>
#include <cmath>

#include "core/model/hermite.h"
#include "core/util/error.h"

namespace fowtccd {

PlantInterpolation ParsePlantInterpolation(const std::string& name) {
  if (name == "linear") return PlantInterpolation::kLinear;
  if (name == "cubic") return PlantInterpolation::kCubic;
  throw InputError("plant interpolation: expected linear or cubic, got '" +
                   name + "'");
}

std::optional<LinearModelSet> DesignModelSet(const DesignModels& d,
                                             const std::string& source) {
  if (d.status != DesignStatus::kOk || d.models.empty()) return std::nullopt;
  LinearModelSet s;
  s.source = source + " (c_s=" + Num(d.column_spacing_m) +
             " m, c_d=" + Num(d.column_diameter_m) + " m)";
  s.state_names.assign(StateNames().begin(), StateNames().end());
  s.input_names.assign(InputNames().begin(), InputNames().end());
  s.output_names.assign(OutputNames().begin(), OutputNames().end());
  for (const LinearModel& m : d.models) {
    s.points.push_back({m.wind_mps, m.A, m.B, m.C, m.D, m.xop, m.uop, m.yop});
  }
  return s;
}

PlantGridModels::PlantGridModels(std::vector<double> cs, std::vector<double> cd,
                                 std::vector<std::optional<LinearModelSet>> sets)
    : cs_(std::move(cs)), cd_(std::move(cd)), sets_(std::move(sets)) {
  if (sets_.size() != cs_.size() * cd_.size()) {
    throw std::logic_error("PlantGridModels: sets must be n_cs * n_cd");
  }
  for (const auto* axis : {&cs_, &cd_}) {
    for (size_t i = 1; i < axis->size(); ++i) {
      if (!((*axis)[i] > (*axis)[i - 1])) {
        throw InputError("plant grid axes must be strictly increasing");
      }
    }
  }
  const LinearModelSet* ref = nullptr;
  for (const auto& s : sets_) {
    if (!s) continue;
    s->Validate();
    if (!ref) {
      ref = &*s;
      continue;
    }
    if (s->state_names != ref->state_names || s->input_names != ref->input_names ||
        s->output_names != ref->output_names || s->winds() != ref->winds()) {
      throw InputError(s->source + ": structure or wind speeds differ from " +
                       ref->source + " (every plant design needs the same)");
    }
  }
  if (!ref) throw InputError("plant grid has no feasible design");
}

PlantGridModels PlantGridModels::FromDatabase(const ModelDatabase& db,
                                              const std::string& source) {
  std::vector<std::optional<LinearModelSet>> sets;
  for (const DesignModels& d : db.designs) sets.push_back(DesignModelSet(d, source));
  return PlantGridModels(db.column_spacing_m, db.column_diameter_m,
                         std::move(sets));
}

namespace {

// Interpolation weights along one axis: (node index, weight) pairs.
std::vector<std::pair<int, double>> AxisWeights(const std::vector<double>& x,
                                                double q, PlantInterpolation m,
                                                const char* name) {
  const int n = static_cast<int>(x.size());
  const double tol = 1e-9 * std::max(1.0, std::abs(q));
  if (!(q >= x.front() - tol && q <= x.back() + tol)) {
    throw InputError(std::string(name) + " = " + Num(q) +
                     " m is outside the plant grid [" + Num(x.front()) + ", " +
                     Num(x.back()) + "] m (no extrapolation over the plant)");
  }
  if (n == 1) return {{0, 1.0}};
  q = std::min(std::max(q, x.front()), x.back());
  int i = static_cast<int>(std::upper_bound(x.begin(), x.end(), q) - x.begin()) - 1;
  i = std::max(0, std::min(i, n - 2));
  std::vector<std::pair<int, double>> w;
  if (m == PlantInterpolation::kLinear) {
    const double t = (q - x[i]) / (x[i + 1] - x[i]);
    if (t < 1) w.push_back({i, 1 - t});
    if (t > 0) w.push_back({i + 1, t});
    return w;
  }
  // Cubic Hermite is linear in the node values: weights from unit vectors.
  for (int j = std::max(0, i - 1); j <= std::min(n - 1, i + 2); ++j) {
    const double wj = internal::HermiteInterp(x, q, [&](int k) { return k == j ? 1.0 : 0.0; });
    if (wj != 0.0) w.push_back({j, wj});
  }
  return w;
}

}  // namespace

LinearModelSet PlantGridModels::At(double cs, double cd,
                                   PlantInterpolation method) const {
  const auto wi = AxisWeights(cs_, cs, method, "c_s");
  const auto wj = AxisWeights(cd_, cd, method, "c_d");
  std::vector<std::pair<const LinearModelSet*, double>> terms;
  for (auto [i, a] : wi) {
    for (auto [j, b] : wj) {
      const auto& s = Node(i, j);
      if (!s) {
        throw InputError("plant design c_s=" + Num(cs) + " m, c_d=" + Num(cd) +
                         " m needs the grid design c_s=" + Num(cs_[i]) +
                         " m, c_d=" + Num(cd_[j]) +
                         " m, which is infeasible (no linear models)");
      }
      terms.push_back({&*s, a * b});
    }
  }
  LinearModelSet out = *terms.front().first;
  out.source = terms.front().first->source.substr(
                   0, terms.front().first->source.find(" (c_s=")) +
               " interpolated at c_s=" + Num(cs) + " m, c_d=" + Num(cd) + " m";
  for (size_t k = 0; k < out.points.size(); ++k) {
    LinearPoint& p = out.points[k];
    p.A.setZero();
    p.B.setZero();
    p.C.setZero();
    p.D.setZero();
    p.xop.setZero();
    p.uop.setZero();
    p.yop.setZero();
    for (const auto& [s, w] : terms) {
      const LinearPoint& q = s->points[k];
      p.A += w * q.A;
      p.B += w * q.B;
      p.C += w * q.C;
      p.D += w * q.D;
      p.xop += w * q.xop;
      p.uop += w * q.uop;
      p.yop += w * q.yop;
    }
  }
  return out;
}

}  // namespace fowtccd
