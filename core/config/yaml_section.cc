#include "core/config/yaml_section.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>

#include "core/util/error.h"
#include "core/util/paths.h"

namespace fowtccd {

std::string Range::Describe() const {
  auto bound = [](double v) {
    return std::abs(v) >= 1e299 ? std::string(v < 0 ? "-inf" : "inf") : Num(v);
  };
  return std::string(min_exclusive ? "(" : "[") + bound(min) + ", " +
         bound(max) + (max_exclusive ? ")" : "]");
}

bool Range::Contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (min_exclusive ? !(v > min) : !(v >= min)) return false;
  if (max_exclusive ? !(v < max) : !(v <= max)) return false;
  return true;
}

namespace {
int LineOf(const YAML::Node& n) { return n.Mark().line + 1; }

// The event stream of one document, refusing what a study file has no use
// for (yaml_section.h). yaml-cpp reports an anchor through OnAnchor and the
// anchor_t of the node events; an alias through OnAlias.
class StructureCheck : public YAML::EventHandler {
 public:
  explicit StructureCheck(const std::string& file) : file_(file) {}
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1) {
      Fail(mark, "a second YAML document (after '---') is not accepted: a "
                 "study file is one document");
    }
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    Node(mark, anchor, "");
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    Fail(mark, "YAML aliases (*name) are not accepted in a study file; "
               "write the value out");
  }
  void OnScalar(const YAML::Mark& mark, const std::string& tag,
                YAML::anchor_t anchor, const std::string&) override {
    Node(mark, anchor, tag);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string& tag,
                       YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    Node(mark, anchor, tag);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string& tag,
                  YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    Node(mark, anchor, tag);
  }
  void OnMapEnd() override {}
  void OnAnchor(const YAML::Mark& mark, const std::string&) override {
    Fail(mark, "YAML anchors (&name) are not accepted in a study file");
  }

 private:
  // Plain nodes carry the tag "?" (plain scalars), "!" (quoted scalars) or
  // "" (collections); anything else was written as an explicit tag.
  void Node(const YAML::Mark& mark, YAML::anchor_t anchor, const std::string& tag) {
    if (anchor != YAML::NullAnchor) {
      Fail(mark, "YAML anchors (&name) are not accepted in a study file");
    }
    if (!tag.empty() && tag != "?" && tag != "!") {
      Fail(mark, "YAML tags (" + tag + ") are not accepted in a study file");
    }
  }
  [[noreturn]] void Fail(const YAML::Mark& mark, const std::string& what) const {
    throw InputError(Located(file_, mark.line + 1, what));
  }
  std::string file_;
  int documents_ = 0;
};

// Checks the structure of `text` (one document, no anchor, alias or tag).
void CheckStructure(const std::string& text, const std::string& file) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  StructureCheck check(file);
  // A second call starts the next document, which the check refuses at its
  // first event, before anything of it is built.
  while (parser.HandleNextDocument(check)) {
  }
}

// The decimal integer `s` (optional sign, digits only), or false.
bool ParseDecimalInt(const std::string& s, long long* value) {
  size_t i = (s.size() > 0 && (s[0] == '+' || s[0] == '-')) ? 1 : 0;
  if (i == s.size()) return false;
  long long v = 0;
  for (size_t k = i; k < s.size(); ++k) {
    if (s[k] < '0' || s[k] > '9') return false;
    if (v > (std::numeric_limits<long long>::max() - (s[k] - '0')) / 10) return false;
    v = 10 * v + (s[k] - '0');
  }
  *value = s[0] == '-' ? -v : v;
  return true;
}

// Throws for a key given twice in one mapping anywhere below `node` (yaml-cpp
// keeps both entries; a lookup would silently take one). `depth` bounds the
// walk, since aliases may make the graph cyclic.
void RejectDuplicateKeys(const YAML::Node& node, const std::string& file,
                         const std::string& path, int depth) {
  if (depth > 64) return;
  if (node.IsMap()) {
    std::map<std::string, int> seen;  // key -> line of its first occurrence
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.IsScalar() ? it->first.Scalar() : "";
      const std::string dotted = path.empty() ? key : path + "." + key;
      if (it->first.IsScalar()) {
        const auto [first, inserted] = seen.emplace(key, LineOf(it->first));
        if (!inserted) {
          throw InputError(Located(file, LineOf(it->first),
                                   dotted + ": key given twice (first on line " +
                                       std::to_string(first->second) + ")"));
        }
      }
      RejectDuplicateKeys(it->second, file, dotted, depth + 1);
    }
  } else if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) {
      RejectDuplicateKeys(node[i], file, path + "[" + std::to_string(i) + "]",
                          depth + 1);
    }
  }
}

// One file, checked on its own (yaml_section.h): readable, one document
// without anchors, aliases or tags, a mapping at the top, no key twice.
YAML::Node LoadOne(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path + ": is a folder, expected a study YAML file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the study file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read the study file");
  const std::string text = buffer.str();
  YAML::Node root;
  try {
    CheckStructure(text, path);
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(Located(path, e.mark.line + 1,
                             "YAML syntax error: " + e.msg));
  }
  if (!root.IsMap()) {
    throw InputError(Located(path, 1, "expected a mapping at the top level"));
  }
  RejectDuplicateKeys(root, path, "", 0);
  return root;
}

using Origins = std::map<std::string, std::string>;

std::string Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

// Records `file` for `path` and every mapping key below it (a list's items
// share the list's file: a list is replaced whole).
void Record(const YAML::Node& n, const std::string& path, const std::string& file,
            Origins* origins) {
  (*origins)[path] = file;
  if (!n.IsMap()) return;
  for (auto it = n.begin(); it != n.end(); ++it) {
    Record(it->second, Join(path, it->first.Scalar()), file, origins);
  }
}

// Forgets the paths strictly below `path` (a replaced value's old keys).
void Forget(const std::string& path, Origins* origins) {
  const std::string prefix = path + ".";
  auto it = origins->lower_bound(prefix);
  while (it != origins->end() && it->first.compare(0, prefix.size(), prefix) == 0) {
    it = origins->erase(it);
  }
}

// Merges `over`, read from `file`, into the mapping `into` in place
// (yaml_section.h): a mapping over a mapping merges key by key, anything
// else replaces the base's value. The key and value nodes are moved over as
// they were read, so their marks (lines) stay those of `file`.
void MergeInto(YAML::Node into, const YAML::Node& over, const std::string& path,
               const std::string& file, Origins* origins) {
  for (auto it = over.begin(); it != over.end(); ++it) {
    const std::string key = it->first.Scalar();
    const std::string dotted = Join(path, key);
    // The const lookup: a missing key is not added as a placeholder.
    const YAML::Node found = static_cast<const YAML::Node&>(into)[key];
    if (it->second.IsNull()) {  // `key: null` removes what the base gives
      if (!found) {
        throw InputError(Located(file, it->first.Mark().line + 1,
                                 dotted + ": null removes an inherited key, but the base "
                                          "chain has no '" + dotted + "'"));
      }
      into.remove(key);
      Forget(dotted, origins);
      origins->erase(dotted);
      continue;
    }
    if (found && found.IsMap() && it->second.IsMap()) {
      MergeInto(found, it->second, dotted, file, origins);
      continue;
    }
    if (found) into.remove(key);
    into.force_insert(it->first, it->second);
    Forget(dotted, origins);
    Record(it->second, dotted, file, origins);
  }
}

// A file with a base states the base's schema_version (yaml_section.h).
void CheckSchemaVersion(const YAML::Node& own, const std::string& file,
                        const YAML::Node& base, const Origins& origins) {
  const YAML::Node mine = own["schema_version"];
  if (!mine) {
    throw InputError(Located(file, LineOf(own),
                             "top level: missing key 'schema_version' (a file "
                             "with a base states the schema it was written for, "
                             "the same as its base's)"));
  }
  const YAML::Node theirs = base["schema_version"];
  if (!theirs) return;  // the base's own reading names it missing
  long long a = 0, b = 0;
  const bool same = mine.IsScalar() && theirs.IsScalar() &&
                    (mine.Scalar() == theirs.Scalar() ||
                     (ParseDecimalInt(mine.Scalar(), &a) &&
                      ParseDecimalInt(theirs.Scalar(), &b) && a == b));
  if (!same) {
    throw InputError(Located(
        file, LineOf(mine),
        "schema_version: " + (mine.IsScalar() ? mine.Scalar() : "non-scalar") +
            " differs from the base's " +
            (theirs.IsScalar() ? theirs.Scalar() : "non-scalar") + " (" +
            origins.at("schema_version") + ":" + std::to_string(LineOf(theirs)) +
            "); every file of a chain states the same schema_version"));
  }
}

struct Merged {
  YAML::Node root;
  Origins origins;
};

// `path` merged over its chain of bases. `chain` holds the files that
// named it as their base, outermost first (for the cycle check).
Merged LoadChain(const std::string& path, std::vector<std::string>* chain) {
  YAML::Node own = LoadOne(path);
  const YAML::Node base = static_cast<const YAML::Node&>(own)["base"];
  if (!base) {
    Merged m{own, {}};
    Record(own, "", path, &m.origins);
    return m;
  }
  if (!base.IsScalar() || base.Scalar().empty()) {
    throw InputError(Located(path, LineOf(base),
                             "base: expected the file name of the base study file"));
  }
  const std::string base_path = ResolveRelative(base.Scalar(), path);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(base_path, ec)) {
    throw InputError(Located(path, LineOf(base),
                             "base: cannot open the base study file '" + base_path + "'"));
  }
  chain->push_back(path);
  const auto same_file = [&](const std::string& other) {
    return std::filesystem::equivalent(other, base_path, ec);
  };
  if (std::any_of(chain->begin(), chain->end(), same_file)) {
    std::string cycle;
    for (const std::string& f : *chain) cycle += f + " -> ";
    throw InputError(Located(path, LineOf(base),
                             "base: the chain of bases is a cycle: " + cycle + base_path));
  }
  Merged m = LoadChain(base_path, chain);
  CheckSchemaVersion(own, path, m.root, m.origins);
  own.remove("base");
  MergeInto(m.root, own, "", path, &m.origins);
  return m;
}
}  // namespace

YamlSection::YamlSection(std::unique_ptr<YAML::Node> node, std::string path,
                         std::shared_ptr<const Origins> origins)
    : node_(std::move(node)), path_(std::move(path)), origins_(std::move(origins)) {
  const auto it = origins_->find(path_);
  file_ = it != origins_->end() ? it->second : origins_->at("");
}

YamlSection YamlSection::LoadFile(const std::string& path) {
  std::vector<std::string> chain;
  Merged m = LoadChain(path, &chain);
  return YamlSection(std::make_unique<YAML::Node>(m.root), "",
                     std::make_shared<const Origins>(std::move(m.origins)));
}

const std::string& YamlSection::FileOf(const std::string& key) const {
  const auto it = origins_->find(KeyPath(key));
  return it != origins_->end() && Has(key) ? it->second : file_;
}

std::string YamlSection::PathValue(const std::string& key) const {
  return ResolveRelative(String(key), FileOf(key));
}

const YAML::Node& YamlSection::Tree() const { return *node_; }

YamlSection::YamlSection(YamlSection&&) noexcept = default;
YamlSection::~YamlSection() = default;

std::string YamlSection::KeyPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

std::string YamlSection::Where(const std::string& key,
                               const std::string& message) const {
  int line = LineOf(*node_);
  if (!key.empty()) {
    const YAML::Node v = (*node_)[key];
    if (v) line = LineOf(v);
  }
  return Located(key.empty() ? file_ : FileOf(key), line,
                 (key.empty() ? path_ : KeyPath(key)) + ": " + message);
}

bool YamlSection::Has(const std::string& key) const {
  return static_cast<bool>((*node_)[key]);
}

YAML::Node YamlSection::Get(const std::string& key) const {
  const YAML::Node v = (*node_)[key];
  if (!v) {
    throw InputError(Located(file_, LineOf(*node_),
                             (path_.empty() ? std::string("top level")
                                            : path_) +
                                 ": missing key '" + key + "'"));
  }
  used_.insert(key);
  return v;
}

double YamlSection::Number(const std::string& key, const Range& range) const {
  const YAML::Node v = Get(key);
  double x = 0;
  bool ok = v.IsScalar();
  if (ok) {
    try {
      x = v.as<double>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok) {
    throw InputError(Where(key, "expected a number in " + range.Describe() +
                                    ", got '" +
                                    (v.IsScalar() ? v.Scalar() : "non-scalar") +
                                    "'"));
  }
  if (!range.Contains(x)) {
    throw InputError(Where(key, "value " + v.Scalar() + " is out of range " +
                                    range.Describe()));
  }
  return x;
}

int YamlSection::Integer(const std::string& key, int min, int max) const {
  const YAML::Node v = Get(key);
  long long wide = 0;
  const bool ok = v.IsScalar() && ParseDecimalInt(v.Scalar(), &wide);
  if (!ok) {
    throw InputError(Where(key, "expected an integer in [" +
                                    std::to_string(min) + ", " +
                                    std::to_string(max) + "], got '" +
                                    (v.IsScalar() ? v.Scalar() : "non-scalar") +
                                    "'"));
  }
  if (wide < min || wide > max) {
    throw InputError(Where(key, "value " + v.Scalar() + " is out of range [" +
                                    std::to_string(min) + ", " +
                                    std::to_string(max) + "]"));
  }
  return static_cast<int>(wide);
}

std::string YamlSection::String(const std::string& key) const {
  const YAML::Node v = Get(key);
  if (!v.IsScalar() || v.Scalar().empty()) {
    throw InputError(Where(key, "expected a non-empty string"));
  }
  return v.Scalar();
}

std::string YamlSection::Choice(const std::string& key,
                                const std::vector<std::string>& choices) const {
  const std::string s = String(key);
  std::string list;
  for (const auto& c : choices) {
    if (c == s) return s;
    list += (list.empty() ? "" : ", ") + c;
  }
  throw InputError(Where(key, "expected one of {" + list + "}, got '" + s + "'"));
}

bool YamlSection::Bool(const std::string& key) const {
  const YAML::Node v = Get(key);
  try {
    if (v.IsScalar()) return v.as<bool>();
  } catch (const YAML::Exception&) {
  }
  throw InputError(Where(key, "expected true or false, got '" +
                                  (v.IsScalar() ? v.Scalar() : "non-scalar") +
                                  "'"));
}

std::vector<double> YamlSection::NumberList(const std::string& key,
                                            const Range& range,
                                            size_t min_count) const {
  const YAML::Node v = Get(key);
  if (!v.IsSequence() || v.size() < min_count) {
    throw InputError(Where(key, "expected a list of at least " +
                                    std::to_string(min_count) + " numbers"));
  }
  std::vector<double> out;
  for (size_t i = 0; i < v.size(); ++i) {
    double x = 0;
    bool ok = v[i].IsScalar();
    if (ok) {
      try {
        x = v[i].as<double>();
      } catch (const YAML::Exception&) {
        ok = false;
      }
    }
    if (!ok || !range.Contains(x)) {
      throw InputError(Located(
          FileOf(key), LineOf(v[i]),
          KeyPath(key) + "[" + std::to_string(i) + "]: expected a number in " +
              range.Describe() + ", got '" +
              (v[i].IsScalar() ? v[i].Scalar() : "non-scalar") + "'"));
    }
    out.push_back(x);
  }
  return out;
}

std::vector<int> YamlSection::IntegerList(const std::string& key, int min,
                                          int max, size_t min_count) const {
  const std::vector<double> xs =
      NumberList(key, Range::Closed(min, max), min_count);
  std::vector<int> out;
  for (size_t i = 0; i < xs.size(); ++i) {
    if (xs[i] != std::floor(xs[i])) {
      throw InputError(Where(key, "entry " + std::to_string(i) +
                                      " must be an integer, got " + Num(xs[i])));
    }
    out.push_back(static_cast<int>(xs[i]));
  }
  return out;
}

YamlSection YamlSection::Section(const std::string& key) const {
  const YAML::Node v = Get(key);
  if (!v.IsMap()) {
    throw InputError(Where(key, "expected a mapping (a block of key: value)"));
  }
  return YamlSection(std::make_unique<YAML::Node>(v), KeyPath(key), origins_);
}

void YamlSection::Finish() const {
  for (auto it = node_->begin(); it != node_->end(); ++it) {
    const std::string k = it->first.Scalar();
    if (!used_.count(k)) {
      throw InputError(Located(FileOf(k), LineOf(it->first),
                               KeyPath(k) + ": unknown key"));
    }
  }
}

}  // namespace fowtccd
