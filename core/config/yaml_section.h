// Strict, located reading of one YAML mapping.
//
// YamlSection wraps a YAML mapping and hands out typed values by key. Every
// failure throws InputError "file:line: dotted.key: what was expected, what was
// found": a missing key names the mapping's line, a bad value its own line.
// Finish() rejects keys that were never asked for, so a misspelt key is an
// error instead of a silently ignored setting; LoadFile() rejects a key given
// twice in one mapping (naming the second occurrence), so one of two values
// never wins silently.
//
// What a study file has no use for is refused by LoadFile() before any value
// is read, each naming its line: an anchor or alias (`&name`, `*name`: 9 KB
// of nested aliases expand to 10^10 nodes for any walk that follows them,
// and a study file is short enough to repeat a value), a second document
// (`---` after the first: its keys would be ignored), a tag (`!!int`).
// Integers are decimal (YAML 1.2's core schema): `0241` is 241, never the
// octal 161 of YAML 1.1; `0x10`, `0o7`, `1_000` and `+` alone are errors.
#ifndef FOWTCCD_CORE_CONFIG_YAML_SECTION_H_
#define FOWTCCD_CORE_CONFIG_YAML_SECTION_H_

#include <memory>
#include <set>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace fowtccd {

// Closed or open numeric range for validation. Inclusive by default.
struct Range {
  double min;
  double max;
  bool min_exclusive = false;
  bool max_exclusive = false;
  static Range Positive(double max = 1e300) { return {0.0, max, true, false}; }
  static Range NonNegative(double max = 1e300) { return {0.0, max}; }
  static Range Closed(double lo, double hi) { return {lo, hi}; }
  std::string Describe() const;
  bool Contains(double v) const;
};

class YamlSection {
 public:
  // Loads a file; throws InputError if it cannot be read or parsed, if its
  // top level is not a mapping, if any mapping in it repeats a key, or for
  // an anchor, alias, tag or second document (above).
  static YamlSection LoadFile(const std::string& path);

  YamlSection(const YamlSection&) = delete;
  YamlSection(YamlSection&&) noexcept;
  ~YamlSection();

  double Number(const std::string& key, const Range& range) const;
  int Integer(const std::string& key, int min, int max) const;
  std::string String(const std::string& key) const;
  // One of `choices`.
  std::string Choice(const std::string& key,
                     const std::vector<std::string>& choices) const;
  bool Bool(const std::string& key) const;
  std::vector<double> NumberList(const std::string& key, const Range& range,
                                 size_t min_count) const;
  std::vector<int> IntegerList(const std::string& key, int min, int max,
                               size_t min_count) const;
  bool Has(const std::string& key) const;
  YamlSection Section(const std::string& key) const;

  // Throws for every key of this mapping that was not read.
  void Finish() const;

  // "file:line: path.key: message" for the value at key (or the mapping).
  std::string Where(const std::string& key, const std::string& message) const;

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

 private:
  YamlSection(std::unique_ptr<YAML::Node> node, std::string file,
              std::string path);
  YAML::Node Get(const std::string& key) const;
  std::string KeyPath(const std::string& key) const;

  std::unique_ptr<YAML::Node> node_;
  std::string file_;
  std::string path_;
  mutable std::set<std::string> used_;
};

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_CONFIG_YAML_SECTION_H_
