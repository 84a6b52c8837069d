#include "core/linear/model_database.h"

#include <atomic>
#include <exception>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "core/util/error.h"

namespace fowtccd {

using nlohmann::json;

const char* DesignStatusName(DesignStatus s) {
  switch (s) {
    case DesignStatus::kOk:
      return "ok";
    case DesignStatus::kStaticallyUnstable:
      return "statically_unstable";
    case DesignStatus::kTrimFailed:
      return "trim_failed";
  }
  return "?";
}

int ModelDatabase::CountModels() const {
  int n = 0;
  for (const auto& d : designs) n += static_cast<int>(d.models.size());
  return n;
}

DesignModels BuildDesign(const StudyConfig& config,
                         std::shared_ptr<const RotorPerformance> rotor,
                         double cs, double cd) {
  DesignModels d;
  d.column_spacing_m = cs;
  d.column_diameter_m = cd;
  const FowtModel model(config, std::move(rotor), cs, cd);
  d.platform = model.platform();
  std::string why;
  if (!model.StaticallyStable(&why)) {
    d.status = DesignStatus::kStaticallyUnstable;
    d.reason = why;
    return d;
  }
  for (double w : config.linearization.wind_speeds_mps) {
    const TrimResult t = Trim(model, w);
    if (!t.ok) {
      d.status = DesignStatus::kTrimFailed;
      d.reason = t.message;
      d.models.clear();
      return d;
    }
    d.models.push_back(Linearize(model, t.point));
  }
  return d;
}

ModelDatabase BuildModelDatabase(const StudyConfig& config,
                                 std::shared_ptr<const RotorPerformance> rotor,
                                 const BuildOptions& options) {
  ModelDatabase db;
  db.study_name = config.name;
  db.wind_speeds_mps = config.linearization.wind_speeds_mps;
  db.column_spacing_m = config.plant_grid.column_spacing_m.Values();
  db.column_diameter_m = config.plant_grid.column_diameter_m.Values();
  const int ncs = static_cast<int>(db.column_spacing_m.size());
  const int ncd = static_cast<int>(db.column_diameter_m.size());
  db.designs.resize(ncs * ncd);
  int threads = options.threads > 0
                    ? options.threads
                    : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::max(1, std::min(threads, ncs * ncd));
  std::atomic<int> next{0};
  // A worker's exception is rethrown as it is (an InputError stays one, a
  // bad_alloc or logic_error is not turned into bad input).
  std::vector<std::exception_ptr> errors(threads);
  auto work = [&](int tid) {
    try {
      for (int k = next++; k < ncs * ncd; k = next++) {
        db.designs[k] = BuildDesign(config, rotor, db.column_spacing_m[k / ncd],
                                    db.column_diameter_m[k % ncd]);
      }
    } catch (...) {
      errors[tid] = std::current_exception();
      next = ncs * ncd;  // stop the others early
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& t : pool) t.join();
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  return db;
}

namespace {

json MatrixToJson(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (int i = 0; i < m.rows(); ++i) {
    json r = json::array();
    for (int j = 0; j < m.cols(); ++j) r.push_back(m(i, j));
    rows.push_back(std::move(r));
  }
  return rows;
}

json VectorToJson(const Eigen::VectorXd& v) {
  return json(std::vector<double>(v.data(), v.data() + v.size()));
}

// The platform fields written to and read from the file.
#define FOWTCCD_PLATFORM_FIELDS(X)                                         \
  X(pontoon_length_m) X(displaced_volume_m3) X(buoyancy_center_z_m)        \
  X(waterplane_inertia_m4) X(hull_steel_mass_kg) X(fixed_ballast_mass_kg)  \
  X(seawater_ballast_mass_kg) X(transition_piece_mass_kg) X(mass_kg)       \
  X(cg_z_m) X(pitch_inertia_cg_kgm2) X(pitch_inertia_swl_kgm2)             \
  X(added_pitch_inertia_kgm2) X(hydrostatic_pitch_stiffness_Nmprad)        \
  X(gravity_pitch_stiffness_Nmprad) X(mooring_pitch_stiffness_Nmprad)      \
  X(pitch_stiffness_Nmprad) X(quadratic_pitch_drag_Nms2)                   \
  X(mooring_vertical_load_N)

class Reader {
 public:
  Reader(const std::string& source) : source_(source) {}
  [[noreturn]] void Fail(const std::string& where,
                         const std::string& what) const {
    throw InputError(source_ + ": " + where + ": " + what);
  }
  const json& At(const json& j, const std::string& key,
                 const std::string& where) const {
    if (!j.is_object() || !j.contains(key)) Fail(where, "missing '" + key + "'");
    return j.at(key);
  }
  double Number(const json& j, const std::string& key,
                const std::string& where) const {
    const json& v = At(j, key, where);
    if (!v.is_number()) Fail(where + "." + key, "expected a number");
    return v.get<double>();
  }
  std::vector<double> Numbers(const json& j, const std::string& key,
                              const std::string& where) const {
    const json& v = At(j, key, where);
    if (!v.is_array()) Fail(where + "." + key, "expected a list of numbers");
    std::vector<double> out;
    for (size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_number()) {
        Fail(where + "." + key + "[" + std::to_string(i) + "]",
             "expected a number");
      }
      out.push_back(v[i].get<double>());
    }
    return out;
  }
  Eigen::MatrixXd Matrix(const json& j, const std::string& key, int rows,
                         int cols, const std::string& where) const {
    const json& v = At(j, key, where);
    const std::string w = where + "." + key;
    if (!v.is_array() || static_cast<int>(v.size()) != rows) {
      Fail(w, "expected " + std::to_string(rows) + " rows");
    }
    Eigen::MatrixXd m(rows, cols);
    for (int i = 0; i < rows; ++i) {
      if (!v[i].is_array() || static_cast<int>(v[i].size()) != cols) {
        Fail(w + "[" + std::to_string(i) + "]",
             "expected " + std::to_string(cols) + " columns");
      }
      for (int k = 0; k < cols; ++k) {
        if (!v[i][k].is_number()) {
          Fail(w + "[" + std::to_string(i) + "][" + std::to_string(k) + "]",
               "expected a number");
        }
        m(i, k) = v[i][k].get<double>();
      }
    }
    return m;
  }
  Eigen::VectorXd Vector(const json& j, const std::string& key, int n,
                         const std::string& where) const {
    const std::vector<double> v = Numbers(j, key, where);
    if (static_cast<int>(v.size()) != n) {
      Fail(where + "." + key, "expected " + std::to_string(n) + " entries");
    }
    return Eigen::Map<const Eigen::VectorXd>(v.data(), n);
  }

 private:
  std::string source_;
};

template <size_t N>
void CheckNames(const Reader& r, const json& j, const std::string& key,
                const std::array<std::string, N>& expected) {
  const json& v = r.At(j, key, "top level");
  if (!v.is_array() || v.size() != N) {
    r.Fail(key, "expected " + std::to_string(N) + " names");
  }
  for (size_t i = 0; i < N; ++i) {
    if (!v[i].is_string() || v[i].get<std::string>() != expected[i]) {
      r.Fail(key + "[" + std::to_string(i) + "]",
             "expected '" + expected[i] + "'");
    }
  }
}

}  // namespace

std::string ModelDatabaseToJson(const ModelDatabase& db) {
  json j;
  j["format"] = "fowtccd-linear-models";
  j["version"] = ModelDatabase::kFormatVersion;
  j["study"] = db.study_name;
  j["states"] = StateNames();
  j["inputs"] = InputNames();
  j["outputs"] = OutputNames();
  j["wind_speeds_mps"] = db.wind_speeds_mps;
  j["column_spacing_m"] = db.column_spacing_m;
  j["column_diameter_m"] = db.column_diameter_m;
  json designs = json::array();
  for (const DesignModels& d : db.designs) {
    json dj;
    dj["column_spacing_m"] = d.column_spacing_m;
    dj["column_diameter_m"] = d.column_diameter_m;
    dj["status"] = DesignStatusName(d.status);
    dj["reason"] = d.reason;
    json pj;
#define FOWTCCD_WRITE(f) pj[#f] = d.platform.f;
    FOWTCCD_PLATFORM_FIELDS(FOWTCCD_WRITE)
#undef FOWTCCD_WRITE
    pj["ballast_feasible"] = d.platform.ballast_feasible;
    dj["platform"] = pj;
    json models = json::array();
    for (const LinearModel& m : d.models) {
      json mj;
      mj["wind_mps"] = m.wind_mps;
      mj["region"] = RegionName(m.region);
      mj["trim_residual"] = m.trim_residual;
      mj["rotor_table_extrapolated"] = m.rotor_table_extrapolated;
      mj["A"] = MatrixToJson(m.A);
      mj["B"] = MatrixToJson(m.B);
      mj["C"] = MatrixToJson(m.C);
      mj["D"] = MatrixToJson(m.D);
      mj["xop"] = VectorToJson(m.xop);
      mj["uop"] = VectorToJson(m.uop);
      mj["yop"] = VectorToJson(m.yop);
      models.push_back(std::move(mj));
    }
    dj["models"] = std::move(models);
    designs.push_back(std::move(dj));
  }
  j["designs"] = std::move(designs);
  return j.dump() + "\n";
}

ModelDatabase ModelDatabaseFromJson(const std::string& text,
                                    const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(source + ": not valid JSON at byte " +
                     std::to_string(e.byte) + ": " + e.what());
  }
  const Reader r(source);
  const json& fmt = r.At(j, "format", "top level");
  if (!fmt.is_string() || fmt.get<std::string>() != "fowtccd-linear-models") {
    r.Fail("format", "expected \"fowtccd-linear-models\"");
  }
  const json& ver = r.At(j, "version", "top level");
  if (!ver.is_number_integer() ||
      ver.get<int>() != ModelDatabase::kFormatVersion) {
    r.Fail("version", "this fowtccd reads version " +
                          std::to_string(ModelDatabase::kFormatVersion));
  }
  CheckNames(r, j, "states", StateNames());
  CheckNames(r, j, "inputs", InputNames());
  CheckNames(r, j, "outputs", OutputNames());
  ModelDatabase db;
  const json& study = r.At(j, "study", "top level");
  db.study_name = study.is_string() ? study.get<std::string>() : "";
  db.wind_speeds_mps = r.Numbers(j, "wind_speeds_mps", "top level");
  db.column_spacing_m = r.Numbers(j, "column_spacing_m", "top level");
  db.column_diameter_m = r.Numbers(j, "column_diameter_m", "top level");
  const json& designs = r.At(j, "designs", "top level");
  const size_t nd = db.column_spacing_m.size() * db.column_diameter_m.size();
  if (!designs.is_array() || designs.size() != nd) {
    r.Fail("designs", "expected " + std::to_string(nd) +
                          " designs (c_s x c_d grid)");
  }
  for (size_t k = 0; k < nd; ++k) {
    const json& dj = designs[k];
    const std::string w = "designs[" + std::to_string(k) + "]";
    DesignModels d;
    d.column_spacing_m = r.Number(dj, "column_spacing_m", w);
    d.column_diameter_m = r.Number(dj, "column_diameter_m", w);
    const json& st = r.At(dj, "status", w);
    const std::string s = st.is_string() ? st.get<std::string>() : "";
    if (s == "ok") {
      d.status = DesignStatus::kOk;
    } else if (s == "statically_unstable") {
      d.status = DesignStatus::kStaticallyUnstable;
    } else if (s == "trim_failed") {
      d.status = DesignStatus::kTrimFailed;
    } else {
      r.Fail(w + ".status", "expected ok, statically_unstable or trim_failed");
    }
    const json& reason = r.At(dj, "reason", w);
    d.reason = reason.is_string() ? reason.get<std::string>() : "";
    const json& pj = r.At(dj, "platform", w);
#define FOWTCCD_READ(f) d.platform.f = r.Number(pj, #f, w + ".platform");
    FOWTCCD_PLATFORM_FIELDS(FOWTCCD_READ)
#undef FOWTCCD_READ
    d.platform.column_spacing_m = d.column_spacing_m;
    d.platform.column_diameter_m = d.column_diameter_m;
    const json& bf = r.At(pj, "ballast_feasible", w + ".platform");
    d.platform.ballast_feasible = bf.is_boolean() && bf.get<bool>();
    const json& models = r.At(dj, "models", w);
    const size_t nm = d.status == DesignStatus::kOk ? db.wind_speeds_mps.size() : 0;
    if (!models.is_array() || models.size() != nm) {
      r.Fail(w + ".models", "expected " + std::to_string(nm) + " models");
    }
    for (size_t i = 0; i < nm; ++i) {
      const json& mj = models[i];
      const std::string wm = w + ".models[" + std::to_string(i) + "]";
      LinearModel m;
      m.wind_mps = r.Number(mj, "wind_mps", wm);
      m.column_spacing_m = d.column_spacing_m;
      m.column_diameter_m = d.column_diameter_m;
      const json& reg = r.At(mj, "region", wm);
      const std::string rs = reg.is_string() ? reg.get<std::string>() : "";
      bool found = false;
      for (Region cand : {Region::kMinSpeed, Region::kBelowRated,
                          Region::kTransition, Region::kAboveRated}) {
        if (rs == RegionName(cand)) m.region = cand, found = true;
      }
      if (!found) r.Fail(wm + ".region", "unknown region '" + rs + "'");
      m.trim_residual = r.Number(mj, "trim_residual", wm);
      const json& ex = r.At(mj, "rotor_table_extrapolated", wm);
      m.rotor_table_extrapolated = ex.is_boolean() && ex.get<bool>();
      m.A = r.Matrix(mj, "A", kNumStates, kNumStates, wm);
      m.B = r.Matrix(mj, "B", kNumStates, kNumModelInputs, wm);
      m.C = r.Matrix(mj, "C", kNumOutputs, kNumStates, wm);
      m.D = r.Matrix(mj, "D", kNumOutputs, kNumModelInputs, wm);
      m.xop = r.Vector(mj, "xop", kNumStates, wm);
      m.uop = r.Vector(mj, "uop", kNumModelInputs, wm);
      m.yop = r.Vector(mj, "yop", kNumOutputs, wm);
      d.models.push_back(std::move(m));
    }
    db.designs.push_back(std::move(d));
  }
  return db;
}

ModelDatabase ReadModelDatabase(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open linear-model database");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ModelDatabaseFromJson(ss.str(), path);
}

}  // namespace fowtccd
