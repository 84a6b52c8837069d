#include "core/model/rotor_performance.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/util/error.h"
#include "core/util/text.h"

namespace fowtccd {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Line {
  int number;
  std::string text;
};

std::vector<double> ParseNumbers(const std::string& path, const Line& line) {
  std::vector<double> out;
  std::istringstream in(line.text);
  std::string tok;
  while (in >> tok) {
    double v = 0;
    if (!ParseDouble(tok, &v)) {
      throw InputError(
          Located(path, line.number, "expected a number, got '" + tok + "'"));
    }
    if (!std::isfinite(v)) {
      throw InputError(
          Located(path, line.number, "non-finite value '" + tok + "'"));
    }
    out.push_back(v);
  }
  return out;
}

void RequireIncreasing(const std::string& path, const Line& line,
                       const std::vector<double>& v, const char* what) {
  for (size_t i = 1; i < v.size(); ++i) {
    if (!(v[i] > v[i - 1])) {
      throw InputError(Located(path, line.number,
                               std::string(what) +
                                   " vector must be strictly increasing"));
    }
  }
  if (v.size() < 2) {
    throw InputError(Located(path, line.number,
                             std::string(what) + " vector needs >= 2 entries"));
  }
}

}  // namespace

RotorPerformance::RotorPerformance(std::vector<double> tsr,
                                   std::vector<double> pitch_deg,
                                   Eigen::MatrixXd cp, Eigen::MatrixXd ct)
    : tsr_(std::move(tsr)),
      pitch_deg_(std::move(pitch_deg)),
      cp_(std::move(cp)),
      ct_(std::move(ct)) {
  if (tsr_.size() < 2 || pitch_deg_.size() < 2 ||
      cp_.rows() != static_cast<int>(tsr_.size()) ||
      cp_.cols() != static_cast<int>(pitch_deg_.size()) ||
      ct_.rows() != cp_.rows() || ct_.cols() != cp_.cols()) {
    throw std::logic_error("RotorPerformance: table shape mismatch");
  }
  const double t0 = tsr_.front(), t1 = tsr_.back();
  const int n = std::max(2, static_cast<int>(std::round((t1 - t0) / 0.05)) + 1);
  const double p0 = pitch_deg_.front() * kPi / 180;
  const double p1 = pitch_deg_.back() * kPi / 180;
  for (int k = 0; k < n; ++k) {
    const double t = t0 + (t1 - t0) * k / (n - 1);
    // Dense scan, then golden-section refinement around the best sample.
    const int m = 140;
    int best = 0;
    double best_cp = -1e300;
    for (int j = 0; j <= m; ++j) {
      const double v = Cp(t, p0 + (p1 - p0) * j / m);
      if (v > best_cp) best_cp = v, best = j;
    }
    double a = p0 + (p1 - p0) * std::max(0, best - 1) / m;
    double b = p0 + (p1 - p0) * std::min(m, best + 1) / m;
    const double g = (std::sqrt(5.0) - 1.0) / 2.0;
    for (int it = 0; it < 50; ++it) {
      const double c = b - g * (b - a), d = a + g * (b - a);
      if (Cp(t, c) > Cp(t, d)) {
        b = d;
      } else {
        a = c;
      }
    }
    cpmax_tsr_.push_back(t);
    cpmax_pitch_rad_.push_back(0.5 * (a + b));
  }
}

RotorPerformance RotorPerformance::ReadRosco(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open rotor performance table");
  std::vector<Line> lines;
  std::string s;
  int n = 0;
  while (std::getline(in, s)) lines.push_back({++n, s});

  // Finds the comment line containing `title`; returns its index.
  auto find = [&](const std::string& title) -> size_t {
    for (size_t i = 0; i < lines.size(); ++i) {
      const std::string t(TrimBlanks(lines[i].text));
      if (!t.empty() && t[0] == '#' && t.find(title) != std::string::npos) {
        return i;
      }
    }
    throw InputError(Located(path, 0, "missing section '# " + title + "'"));
  };
  // The next non-blank, non-comment line after index i.
  auto next_data = [&](size_t i) -> size_t {
    for (size_t j = i + 1; j < lines.size(); ++j) {
      const std::string t(TrimBlanks(lines[j].text));
      if (t.empty()) continue;
      if (t[0] == '#') break;
      return j;
    }
    throw InputError(Located(path, lines[i].number,
                             "section '" +
                                 std::string(TrimBlanks(lines[i].text)) +
                                 "' has no data"));
  };

  const size_t ip = next_data(find("Pitch angle vector"));
  std::vector<double> pitch = ParseNumbers(path, lines[ip]);
  RequireIncreasing(path, lines[ip], pitch, "pitch angle");
  const size_t it = next_data(find("TSR vector"));
  std::vector<double> tsr = ParseNumbers(path, lines[it]);
  RequireIncreasing(path, lines[it], tsr, "TSR");
  if (tsr.front() <= 0) {
    throw InputError(Located(path, lines[it].number,
                             "TSR values must be positive"));
  }

  auto read_block = [&](const std::string& title) {
    const size_t h = find(title);
    Eigen::MatrixXd m(tsr.size(), pitch.size());
    size_t j = next_data(h);
    for (size_t r = 0; r < tsr.size(); ++r, ++j) {
      if (j >= lines.size() || IsBlank(lines[j].text) ||
          TrimBlanks(lines[j].text)[0] == '#') {
        throw InputError(Located(
            path, j < lines.size() ? lines[j].number : lines.back().number,
            title + " block: expected " + std::to_string(tsr.size()) +
                " rows (one per TSR), found " + std::to_string(r)));
      }
      const std::vector<double> row = ParseNumbers(path, lines[j]);
      if (row.size() != pitch.size()) {
        throw InputError(Located(path, lines[j].number,
                                 title + " row: expected " +
                                     std::to_string(pitch.size()) +
                                     " values (one per pitch), found " +
                                     std::to_string(row.size())));
      }
      for (size_t c = 0; c < pitch.size(); ++c) m(r, c) = row[c];
    }
    return m;
  };
  Eigen::MatrixXd cp = read_block("Power coefficient");
  Eigen::MatrixXd ct = read_block("Thrust coefficient");
  return RotorPerformance(std::move(tsr), std::move(pitch), std::move(cp),
                          std::move(ct));
}

std::string RotorPerformance::ToRosco(
    const std::vector<std::string>& comment) const {
  std::ostringstream o;
  o.precision(6);
  o << std::fixed;
  for (const auto& c : comment) o << "# " << c << "\n";
  o << "\n# Pitch angle vector, " << pitch_deg_.size()
    << " entries - x axis (matrix columns) (deg)\n";
  for (double p : pitch_deg_) o << p << "   ";
  o << "\n# TSR vector, " << tsr_.size()
    << " entries - y axis (matrix rows) (-)\n";
  for (double t : tsr_) o << t << "   ";
  o << "\n# Wind speed vector - z axis (m/s)\n0.0\n";
  auto block = [&](const char* title, auto value) {
    o << "\n# " << title << "\n\n";
    for (size_t r = 0; r < tsr_.size(); ++r) {
      for (size_t c = 0; c < pitch_deg_.size(); ++c) {
        o << value(r, c) << (c + 1 < pitch_deg_.size() ? "   " : "");
      }
      o << "\n";
    }
  };
  block("Power coefficient", [&](size_t r, size_t c) { return cp_(r, c); });
  block("Thrust coefficient", [&](size_t r, size_t c) { return ct_(r, c); });
  block("Torque coefficient",
        [&](size_t r, size_t c) { return cp_(r, c) / tsr_[r]; });
  return o.str();
}

bool RotorPerformance::InTable(double tsr, double pitch_rad) const {
  const double p = pitch_rad * 180.0 / kPi;
  return tsr >= tsr_.front() && tsr <= tsr_.back() &&
         p >= pitch_deg_.front() && p <= pitch_deg_.back();
}

double RotorPerformance::OptimalTsr(double pitch_rad) const {
  double a = tsr_.front(), b = tsr_.back();
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double c = b - g * (b - a), d = a + g * (b - a);
  // Coarse scan first: Cp(lambda) is unimodal on the IEA table but a scan
  // guards against a local maximum at the edge.
  double best = a, best_cp = -1e300;
  for (int k = 0; k <= 200; ++k) {
    const double x = a + (b - a) * k / 200.0;
    const double v = Cp(x, pitch_rad);
    if (v > best_cp) best_cp = v, best = x;
  }
  a = std::max(tsr_.front(), best - (b - a) / 200.0);
  b = std::min(tsr_.back(), best + (tsr_.back() - tsr_.front()) / 200.0);
  c = b - g * (b - a);
  d = a + g * (b - a);
  for (int k = 0; k < 60; ++k) {
    if (Cp(c, pitch_rad) > Cp(d, pitch_rad)) {
      b = d;
    } else {
      a = c;
    }
    c = b - g * (b - a);
    d = a + g * (b - a);
  }
  return 0.5 * (a + b);
}

}  // namespace fowtccd
