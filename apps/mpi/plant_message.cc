#include "apps/mpi/plant_message.h"

#include <cstdint>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>

namespace fowtccd {

namespace {

constexpr std::uint32_t kMagic = 0x324D5046;            // "FPM2" little-endian
constexpr std::uint32_t kAssignmentMagic = 0x31415046;  // "FPA1"

class Writer {
 public:
  template <class T>
  void Put(T v) {
    out_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void Str(const std::string& s) {
    Put(static_cast<std::uint32_t>(s.size()));
    out_ += s;
  }
  std::string Take() { return std::move(out_); }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(const std::string& in, const char* what = "plant message") : in_(in), what_(what) {}
  template <class T>
  T Get() {
    Need(sizeof(T));
    T v;
    std::memcpy(&v, in_.data() + at_, sizeof v);
    at_ += sizeof v;
    return v;
  }
  std::string Str() {
    const std::uint32_t n = Get<std::uint32_t>();
    Need(n);
    std::string s = in_.substr(at_, n);
    at_ += n;
    return s;
  }
  void End() const {
    if (at_ != in_.size()) {
      throw std::runtime_error(std::string(what_) + ": " + std::to_string(in_.size() - at_) +
                               " bytes after the message");
    }
  }

 private:
  void Need(size_t n) const {
    if (in_.size() - at_ < n) {
      throw std::runtime_error(std::string(what_) + ": truncated at byte " + std::to_string(at_) +
                               " of " + std::to_string(in_.size()));
    }
  }
  const std::string& in_;
  const char* what_;
  size_t at_ = 0;
};

}  // namespace

std::string PackPlantMessage(const PlantMessage& m) {
  Writer w;
  w.Put(kMagic);
  w.Put(static_cast<std::uint64_t>(m.index));
  const PlantRecord& r = m.record;
  w.Put(r.key.cs_m);
  w.Put(r.key.cd_m);
  w.Put(r.key.theta_max_deg);
  w.Put(r.key.omega_max_radps);
  w.Put(static_cast<std::uint8_t>(r.design_feasible ? 1 : 0));
  w.Str(r.reason);
  w.Put(static_cast<std::uint32_t>(r.solves.size()));
  for (const SolveRecord& s : r.solves) {
    w.Put(static_cast<std::int32_t>(s.wind_case));
    w.Put(s.wind_mean_mps);
    w.Str(OcpStatusName(s.status));
    w.Put(s.avg_power_W);
    w.Put(s.objective);
    w.Put(static_cast<std::int32_t>(s.iterations));
    w.Put(s.solve_time_s);
    w.Str(s.replay_verdict);
    w.Put(s.replay_avg_power_W);
    w.Put(s.power_ceiling_W);
  }
  w.Put(r.elapsed_s);
  w.Put(m.summary.aep_MWh);
  w.Put(m.summary.capex_per_kW);
  w.Put(m.summary.lcoe_per_MWh);
  w.Put(static_cast<std::int32_t>(m.summary.infeasible_cases));
  w.Put(m.evaluate_s);
  return w.Take();
}

PlantMessage UnpackPlantMessage(const std::string& bytes) {
  Reader rd(bytes);
  if (rd.Get<std::uint32_t>() != kMagic) {
    throw std::runtime_error("plant message: wrong magic (not a fowtccd plant message)");
  }
  PlantMessage m;
  m.index = static_cast<size_t>(rd.Get<std::uint64_t>());
  PlantRecord& r = m.record;
  r.key.cs_m = rd.Get<double>();
  r.key.cd_m = rd.Get<double>();
  r.key.theta_max_deg = rd.Get<double>();
  r.key.omega_max_radps = rd.Get<double>();
  const std::uint8_t feasible = rd.Get<std::uint8_t>();
  if (feasible > 1) throw std::runtime_error("plant message: design_feasible is not 0 or 1");
  r.design_feasible = feasible == 1;
  r.reason = rd.Str();
  const std::uint32_t n = rd.Get<std::uint32_t>();
  if (n > bytes.size()) throw std::runtime_error("plant message: truncated solve list");
  r.solves.resize(n);
  for (SolveRecord& s : r.solves) {
    s.wind_case = rd.Get<std::int32_t>();
    s.wind_mean_mps = rd.Get<double>();
    const std::string status = rd.Str();
    const std::optional<OcpStatus> parsed = OcpStatusFromName(status);
    if (!parsed) throw std::runtime_error("plant message: unknown solve status '" + status + "'");
    s.status = *parsed;
    s.avg_power_W = rd.Get<double>();
    s.objective = rd.Get<double>();
    s.iterations = rd.Get<std::int32_t>();
    s.solve_time_s = rd.Get<double>();
    s.replay_verdict = rd.Str();
    s.replay_avg_power_W = rd.Get<double>();
    s.power_ceiling_W = rd.Get<double>();
  }
  r.elapsed_s = rd.Get<double>();
  m.summary.aep_MWh = rd.Get<double>();
  m.summary.capex_per_kW = rd.Get<double>();
  m.summary.lcoe_per_MWh = rd.Get<double>();
  m.summary.infeasible_cases = rd.Get<std::int32_t>();
  m.evaluate_s = rd.Get<double>();
  rd.End();
  return m;
}

std::string PackPlantAssignment(const PlantAssignment& a) {
  Writer w;
  w.Put(kAssignmentMagic);
  w.Put(static_cast<std::uint64_t>(a.index));
  w.Put(a.key.cs_m);
  w.Put(a.key.cd_m);
  w.Put(a.key.theta_max_deg);
  w.Put(a.key.omega_max_radps);
  return w.Take();
}

PlantAssignment UnpackPlantAssignment(const std::string& bytes) {
  Reader rd(bytes, "plant assignment");
  if (rd.Get<std::uint32_t>() != kAssignmentMagic) {
    throw std::runtime_error("plant assignment: wrong magic (not a fowtccd plant assignment)");
  }
  PlantAssignment a;
  a.index = static_cast<size_t>(rd.Get<std::uint64_t>());
  a.key.cs_m = rd.Get<double>();
  a.key.cd_m = rd.Get<double>();
  a.key.theta_max_deg = rd.Get<double>();
  a.key.omega_max_radps = rd.Get<double>();
  rd.End();
  return a;
}

}  // namespace fowtccd
