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
//
// Inheritance. A file whose top level has `base: other.yaml` (relative to
// the file's own folder) is read as that base file deep-merged with its own
// keys: where both hold a mapping at a key the two merge key by key,
// recursively; any other value the file gives (a scalar, a list, or a
// mapping over a scalar) replaces the base's whole. Bases chain (a base may
// have its own base); a cycle is an error naming the files. A key given
// `null` (or `~`, or no value) in a derived file removes the base's key (a
// variant switching cost.capital_model drops the other model's keys); null
// for a key no base has is an error. Every file of a
// chain is checked as above, and every file with a base states the same
// `schema_version` as its base (a variant says which schema it was written
// for; a base moved to another schema is not silently reinterpreted). The
// `base` key itself is no setting: it is not in the merged tree.
// The merged tree remembers, per dotted key path, the file each value was
// written in: an error names that file and line (a value inherited from the
// base names the base's line, an overriding one the derived file's), and
// PathValue resolves a file name against that file's folder.
#ifndef FOWTCCD_CORE_CONFIG_YAML_SECTION_H_
#define FOWTCCD_CORE_CONFIG_YAML_SECTION_H_

#include <map>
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
  // Loads a file and its chain of bases, merged (above); throws InputError
  // if a file cannot be read or parsed, if its top level is not a mapping,
  // if any mapping in it repeats a key, for an anchor, alias, tag or second
  // document, for a `base` that is not a readable file or closes a cycle,
  // or for a schema_version that differs from (or is missing beside) a base.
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

  // "file:line: path.key: message" for the value at key (or the mapping),
  // file being the one the value was written in.
  std::string Where(const std::string& key, const std::string& message) const;

  // The file the value at `key` was written in (this mapping's file when
  // there is no such key).
  const std::string& FileOf(const std::string& key) const;
  // String(key) as a file name: relative to the folder of FileOf(key)
  // unless absolute.
  std::string PathValue(const std::string& key) const;

  // The merged tree of this mapping, for a reader that walks it whole
  // (core/config/canonical_settings.cc); marks no key as read.
  const YAML::Node& Tree() const;

  // The file this mapping's own node was written in.
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

 private:
  using Origins = std::map<std::string, std::string>;  // dotted path -> file
  YamlSection(std::unique_ptr<YAML::Node> node, std::string path,
              std::shared_ptr<const Origins> origins);
  YAML::Node Get(const std::string& key) const;
  std::string KeyPath(const std::string& key) const;

  std::unique_ptr<YAML::Node> node_;
  std::string file_;
  std::string path_;
  std::shared_ptr<const Origins> origins_;
  mutable std::set<std::string> used_;
};

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_CONFIG_YAML_SECTION_H_
