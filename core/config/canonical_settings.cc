#include "core/config/canonical_settings.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <vector>

#include "core/util/error.h"
#include "core/util/text.h"
#include "core/util/paths.h"

namespace fowtccd {

namespace {

// A number as its value (the double's shortest round-trip text: 0.785 and
// 0.7850 are one setting), any other scalar as written.
std::string CanonicalScalar(const std::string& s) {
  double v = 0;
  if (!ParseDouble(s, &v) || !std::isfinite(v)) return s;
  // The shortest of %.15g, %.16g, %.17g that reads back as v (0.3948, not
  // 0.39479999999999998; the same double, so the same text, either way).
  char b[32];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(b, sizeof(b), "%.*g", digits, v == 0 ? 0.0 : v);
    if (std::strtod(b, nullptr) == v) break;
  }
  return b;
}

void EmitSorted(YAML::Emitter& e, const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Scalar:
      e << CanonicalScalar(n.Scalar());
      break;
    case YAML::NodeType::Sequence:
      e << YAML::BeginSeq;
      for (const YAML::Node& item : n) EmitSorted(e, item);
      e << YAML::EndSeq;
      break;
    case YAML::NodeType::Map: {
      // Sorted key strings, values looked up afterwards: YAML::Node
      // assignment rebinds node contents, so nodes must not be sorted.
      std::vector<std::string> keys;
      for (const auto& kv : n) keys.push_back(kv.first.Scalar());
      std::sort(keys.begin(), keys.end());
      e << YAML::BeginMap;
      for (const std::string& key : keys) {
        e << YAML::Key << key << YAML::Value;
        EmitSorted(e, n[key]);
      }
      e << YAML::EndMap;
      break;
    }
    default:
      e << YAML::Null;
  }
}

}  // namespace

std::string CanonicalSettingsText(const std::string& config_path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(config_path);
  } catch (const YAML::BadFile&) {
    throw InputError(config_path + ": cannot read the study config");
  } catch (const YAML::Exception& e) {
    throw InputError(Located(config_path, e.mark.line + 1, e.msg));
  }
  if (!root.IsMap()) throw InputError(config_path + ": expected a YAML map");
  // What cannot change a result: the economics (recomputed from the stored
  // solves), the study's name, the linearization's thread count, and the
  // tables' paths (their contents are hashed below).
  root.remove("cost");
  root.remove("name");
  const YAML::Node table = YAML::Clone(root["turbine"]["rotor"]["performance_table"]);
  const YAML::Node ps = YAML::Clone(root["turbine"]["schedule"]["peak_shaving_table"]);
  if (root["linearization"].IsMap()) root["linearization"].remove("threads");
  if (root["turbine"]["rotor"].IsMap()) root["turbine"]["rotor"].remove("performance_table");
  if (root["turbine"]["schedule"].IsMap()) root["turbine"]["schedule"].remove("peak_shaving_table");
  YAML::Emitter e;
  EmitSorted(e, root);
  std::string text = std::string(e.c_str()) + "\n";

  if (!table || !table.IsScalar()) {
    throw InputError(config_path + ": turbine.rotor.performance_table: expected a file name");
  }
  const std::string path = ResolveRelative(table.Scalar(), config_path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read the rotor performance table");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text += "rotor_table_fnv1a=" + Fnv1a64Hex(bytes) + "\n";
  text += "rotor_table_bytes=" + std::to_string(bytes.size()) + "\n";
  if (!ps || !ps.IsScalar()) {
    throw InputError(
        config_path +
        ": turbine.schedule.peak_shaving_table: expected a file name");
  }
  const std::string ps_path = ResolveRelative(ps.Scalar(), config_path);
  std::ifstream ps_in(ps_path, std::ios::binary);
  if (!ps_in)
    throw InputError(ps_path + ": cannot read the peak-shaving table");
  const std::string ps_bytes((std::istreambuf_iterator<char>(ps_in)),
                             std::istreambuf_iterator<char>());
  text += "peak_shaving_table_fnv1a=" + Fnv1a64Hex(ps_bytes) + "\n";
  text += "peak_shaving_table_bytes=" + std::to_string(ps_bytes.size()) + "\n";
  return text;
}

}  // namespace fowtccd
