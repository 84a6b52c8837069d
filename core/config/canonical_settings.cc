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

#include "core/config/yaml_section.h"
#include "core/util/error.h"
#include "core/util/text.h"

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

// "<name>_fnv1a=<hash>\n<name>_bytes=<size>\n" of the file at `path`.
std::string TableLines(const std::string& name, const std::string& path,
                       const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read the " + what);
  const std::string bytes((std::istreambuf_iterator<char>(in)),
                          std::istreambuf_iterator<char>());
  return name + "_fnv1a=" + Fnv1a64Hex(bytes) + "\n" + name +
         "_bytes=" + std::to_string(bytes.size()) + "\n";
}

}  // namespace

std::string CanonicalSettingsText(const std::string& config_path) {
  // The study file merged over its bases, as LoadStudyConfig reads it.
  const YamlSection file = YamlSection::LoadFile(config_path);
  const YamlSection turbine = file.Section("turbine");
  const std::string table = turbine.Section("rotor").PathValue("performance_table");
  const std::string ps = turbine.Section("schedule").PathValue("peak_shaving_table");
  YAML::Node root = YAML::Clone(file.Tree());
  // What cannot change a result: the economics (recomputed from the stored
  // solves), the study's name, the linearization's thread count, and the
  // tables' paths (their contents are hashed below).
  root.remove("cost");
  root.remove("name");
  if (root["linearization"].IsMap()) root["linearization"].remove("threads");
  root["turbine"]["rotor"].remove("performance_table");
  root["turbine"]["schedule"].remove("peak_shaving_table");
  YAML::Emitter e;
  EmitSorted(e, root);
  return std::string(e.c_str()) + "\n" +
         TableLines("rotor_table", table, "rotor performance table") +
         TableLines("peak_shaving_table", ps, "peak-shaving table");
}

}  // namespace fowtccd
