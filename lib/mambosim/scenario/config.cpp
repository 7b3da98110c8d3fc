#include <mambosim/scenario/config.h>
#include <mambosim/io/text_file.h>
#include <mambosim/io/yaml.h>

#include <cctype>
#include <cmath>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <string_view>
#include <type_traits>
#include <utility>

#include <fmt/format.h>

#include <mambosim/control/pid.h>
#include <mambosim/control/step_timeout.h>
#include <mambosim/io/io_error.h>
#include <mambosim/io/number_format.h>
#include <mambosim/math/so3.h>
#include <mambosim/model/mixer.h>
#include <mambosim/trajectory/takeoff.h>

namespace mambosim {
namespace fs = std::filesystem;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = M_PI / 180.0;

/// How a number's bounds read in errors.
std::string Describe(const Bounds& b) {
  if (b.lo == -kInf && b.hi == kInf) return "a finite number";
  if (b.hi == kInf) return fmt::format("a number {} {}", b.lo_open ? ">" : "≥", b.lo);
  if (b.lo == -kInf) return fmt::format("a number {} {}", b.hi_open ? "<" : "≤", b.hi);
  return fmt::format("a number in {}{}, {}{}", b.lo_open ? "(" : "[", b.lo, b.hi, b.hi_open ? ")" : "]");
}
const Bounds kAny{};

/// Where each part of the composed tree came from (longest key-path prefix wins), and which key
/// paths were set on the command line.
struct Provenance {
  std::map<std::string, std::string> files;      // key-path prefix ("" = root) → file
  std::map<std::string, std::string> overrides;  // key path → "--set k=v"
  /// Sections that only exist because an override named a key below them (--set a.b.c=1 with no
  /// `a` in any file creates a and a.b) → the override's whole key.
  std::map<std::string, std::string> created;

  /// The --set specs that changed keys below `path`, for errors about the whole section.
  std::string OverridesBelow(const std::string& path) const {
    std::string specs;
    for (const auto& [key, spec] : overrides)
      if (key.rfind(path + ".", 0) == 0) specs += (specs.empty() ? "" : ", ") + spec;
    return specs.empty() ? "" : " (after " + specs + ")";
  }

  struct Source {
    std::string origin;        // a file, or "--set KEY=VALUE"
    bool is_override = false;
    std::string override_key;  // the whole dotted key of that --set
  };

  /// Who set the value at `path` (a dotted key path, list items as [i]): the --set of that key or
  /// of a section containing it, the --set that created the section, else the file it came from.
  Source Origin(const std::string& path) const {
    for (std::string p = path;;) {
      if (auto it = overrides.find(p); it != overrides.end()) return {it->second, true, p};
      if (auto it = created.find(p); it != created.end()) return {overrides.at(it->second), true, it->second};
      if (p.empty()) break;
      // Up one level: drop a trailing [i], else the last .part.
      const auto cut = p.back() == ']' ? p.rfind('[') : p.rfind('.');
      p = cut == std::string::npos ? "" : p.substr(0, cut);
    }
    std::string best;
    std::string file = files.at("");
    for (const auto& [prefix, f] : files) {
      if (prefix.empty()) continue;
      if ((path == prefix || path.rfind(prefix + ".", 0) == 0) && prefix.size() > best.size()) {
        best = prefix;
        file = f;
      }
    }
    return {file, false, ""};
  }
};

std::string Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

/// Reads a YAML map into a struct, recording the keys it knows; Finish() rejects the rest.
class Reader final : public Archive {
 public:
  static constexpr bool kReading = true;
  static constexpr bool kDocumenting = false;

  Reader(const yaml::Node& node, std::string path, const Provenance& prov)
      : node_(node), path_(std::move(path)), prov_(prov) {
    if (!node_.IsMap()) Fail(path_, node_, "expected a mapping of keys");
  }

  /// An error at `key_path`, blamed on whoever set it: the file and line, or the --set with its
  /// whole dotted key (an unknown section created by --set a.b.c=1 is reported as a.b.c).
  [[noreturn]] void Fail(const std::string& key_path, const yaml::Node& at, const std::string& msg) const {
    const Provenance::Source src = prov_.Origin(key_path);
    if (src.is_override) {
      const bool below = src.override_key.size() > key_path.size();
      throw ConfigError(src.origin, 0, below ? src.override_key : key_path, below ? "at " + key_path + ": " + msg : msg);
    }
    throw ConfigError(src.origin, at.Line(), key_path, msg);
  }

  /// An error about a relation between values, or about a whole section (`keys`, dotted paths from
  /// the root, values or sections, the first one at `at`), blamed on an override that set one of
  /// them, a section holding one, or a key inside one (--set vehicle.spin=... for `vehicle`), so an
  /// override that broke the relation is named as given, never the file line of a value it left
  /// alone; several overrides inside are named together. Else the first key's file and line.
  [[noreturn]] void FailRelation(std::initializer_list<std::string> keys, const yaml::Node& at, const std::string& msg) const {
    for (const std::string& key : keys)
      if (prov_.Origin(key).is_override) Fail(key, yaml::Node(), msg);
    std::vector<std::pair<std::string, std::string>> inside;  // (key, "--set key=value")
    for (const std::string& key : keys)
      for (const auto& [k, spec] : prov_.overrides)
        if (k.rfind(key + ".", 0) == 0 || k.rfind(key + "[", 0) == 0) inside.emplace_back(k, spec);
    if (inside.size() == 1) throw ConfigError(inside.front().second, 0, inside.front().first, msg);
    if (!inside.empty()) {
      std::string specs;
      for (const auto& [k, spec] : inside) specs += (specs.empty() ? "" : ", ") + spec;
      throw ConfigError(specs, 0, *keys.begin(), msg);
    }
    Fail(*keys.begin(), at, msg);
  }

  /// An error about one key of this section, missing or unknown: when an override changed the
  /// section's `type` (--set reference.type=circle) and the key itself came from a file, the keys
  /// fitted the type the files gave, so the override is named (with the key), not the file line.
  [[noreturn]] void FailKey(const std::string& key_path, const yaml::Node& at, const std::string& msg) const {
    const Provenance::Source type = prov_.Origin(Join(path_, "type"));
    if (type.is_override && !prov_.Origin(key_path).is_override && type.override_key.size() > path_.size())
      throw ConfigError(type.origin, 0, type.override_key, fmt::format("at {}: {}", key_path, msg));
    Fail(key_path, at, msg);
  }

  bool Has(const char* key) const { return node_[key].IsDefined() && !node_[key].IsNull(); }
  void MarkKnown(const char* key) { known_.emplace_back(key); }

  // ---- The Archive (mambosim/schema/archive.h): what registered parameter structs declare ----
  bool reading() const override { return true; }
  void Number(const char* key, double& v, const Bounds& b, bool required, const Doc&) override {
    Num(key, v, b, required);
  }
  void Integer(const char* key, int& v, int lo, int hi, bool required, const Doc&) override {
    Int(key, v, lo, hi, required);
  }
  void Bool(const char* key, bool& v, bool required, const Doc&) override { Bool(key, v, required); }
  void Vec3(const char* key, Vector3d& v, const Bounds& b, bool required, const Doc&) override {
    Vec3(key, v, b, required);
  }
  void String(const char* key, std::string& v, bool required, const Doc&) override { Str(key, v, required); }
  void Choice(const char* key, std::size_t& index, const std::vector<const char*>& names, bool required,
              const Doc&) override {
    const yaml::Node* found = Take(key, required);
    if (!found) return;
    const yaml::Node& n = *found;
    std::string all;
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (n.IsScalar() && n.Scalar() == names[i]) {
        index = i;
        return;
      }
      all += (all.empty() ? "" : ", ") + std::string(names[i]);
    }
    Fail(Join(path_, key), n, fmt::format("expected one of {}, got {}", all, yaml::Show(n)));
  }
  void Path(const char* key, std::string& v, bool required, const Doc&) override {
    const yaml::Node* found = Take(key, required);
    if (!found) return;
    const yaml::Node& n = *found;
    if (!n.IsScalar() || n.Scalar().empty())
      Fail(Join(path_, key), n, fmt::format("expected a file name, got {}", yaml::Show(n)));
    // Relative to the file that names it; a --set's value relative to the current directory.
    const Provenance::Source src = prov_.Origin(Join(path_, key));
    const fs::path dir = src.is_override ? fs::path() : fs::path(src.origin).parent_path();
    const fs::path file = fs::absolute(dir / n.Scalar()).lexically_normal();
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
      Fail(Join(path_, key), n, fmt::format("cannot open '{}' (a file, relative to {})", Printable(file.string()),
                                            src.is_override ? "the current directory" : Printable(src.origin)));
    v = file.string();
  }
  void NumberMap(const char* key, std::map<std::string, double>& v, const Bounds& b, bool required,
                 const Doc&) override {
    const yaml::Node* found = Take(key, required);
    if (!found) return;
    const yaml::Node& n = *found;
    const std::string path = Join(path_, key);
    if (!n.IsMap()) Fail(path, n, fmt::format("expected a mapping of names to numbers, got {}", yaml::Show(n)));
    v.clear();
    for (const auto& kv : n.entries()) {
      const std::string& k = kv.key.Scalar();
      const bool name = !k.empty() && std::all_of(k.begin(), k.end(), [](char ch) {
        return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_';
      });
      if (!name) Fail(Join(path, k), kv.key, "expected a name of letters, digits and _");
      v[k] = ParseNumber(kv.value, [&path, &k] { return Join(path, k); }, b);
    }
  }
  void Section(const char* key, const std::function<void(Archive&)>& visit, bool required, const Doc&) override {
    const yaml::Node* found = Take(key, required);
    if (!found) return;
    Reader sub(*found, Join(path_, key), prov_);
    visit(sub);
    sub.Finish();
  }
  void Check(bool ok, const char* key, const std::string& message) override {
    if (ok) return;
    const yaml::Node& n = node_[key];
    Fail(Join(path_, key), n.IsDefined() ? n : node_, message);
  }
  /// `controller.type`: a registered controller type (control/registry.h).
  void RegisteredType(const char* key, std::string& v) {
    const yaml::Node* found = Take(key, true);
    const yaml::Node& n = *found;
    if (!n.IsScalar() || !FindRegisteredController(n.Scalar()))
      Fail(Join(path_, key), n, n.IsScalar() ? UnknownControllerMessage(n.Scalar())
                                            : fmt::format("expected a controller type, got {}", yaml::Show(n)));
    v = n.Scalar();
  }
  const yaml::Node& Node(const char* key) const { return node_[key]; }

  void Num(const char* key, double& v, const Bounds& b = kAny, bool required = true, const Doc& = {}) {
    const yaml::Node* found = Take(key, required);
    if (!found) return;
    const yaml::Node& n = *found;
    v = ParseNumber(n, At(key), b);
  }
  void Int(const char* key, int& v, int lo, int hi, bool required = true, const Doc& = {}) {
    const yaml::Node* found = Take(key, required);
    if (!found) return;
    const yaml::Node& n = *found;
    const double d = ParseNumber(n, At(key), Range(lo, hi));
    if (d != std::floor(d)) Fail(Join(path_, key), n, fmt::format("expected an integer, got '{}'", n.Scalar()));
    v = static_cast<int>(d);
  }
  void Long(const char* key, long& v, long lo, long hi, bool required = true, const Doc& = {}) {
    const yaml::Node* found = Take(key, required);
    if (!found) return;
    const yaml::Node& n = *found;
    const double d = ParseNumber(n, At(key), Range(static_cast<double>(lo), static_cast<double>(hi)));
    if (d != std::floor(d)) Fail(Join(path_, key), n, fmt::format("expected an integer, got '{}'", n.Scalar()));
    v = static_cast<long>(d);
  }
  void U64(const char* key, std::uint64_t& v, bool required = true, const Doc& = {}) {
    const yaml::Node* found = Take(key, required);
    if (!found) return;
    const yaml::Node& n = *found;
    if (!yaml::ParseSeed(n, v))
      Fail(Join(path_, key), n,
           fmt::format("expected a non-negative integer (decimal digits, at most 2^64 - 1), got {}", yaml::Show(n)));
  }
  /// An angle stored in rad, configured in degrees under `key` (which ends in _deg).
  void Deg(const char* key, double& v_rad, const Bounds& b_deg = kAny, bool required = true, const Doc& = {}) {
    const yaml::Node* found = Take(key, required);
    if (!found) return;
    v_rad = ParseNumber(*found, At(key), b_deg) * kDeg;
  }
  void Bool(const char* key, bool& v, bool required = true) {
    const yaml::Node* found = Take(key, required);
    if (!found) return;
    const yaml::Node& n = *found;
    if (!yaml::ParseBool(n, v)) Fail(Join(path_, key), n, fmt::format("expected true or false, got {}", yaml::Show(n)));
  }
  void Str(const char* key, std::string& v, bool required = true, const Doc& = {}) {
    const yaml::Node* found = Take(key, required);
    if (!found) return;
    const yaml::Node& n = *found;
    if (!n.IsScalar() || n.Scalar().empty())
      Fail(Join(path_, key), n, fmt::format("expected a string, got {}", yaml::Show(n)));
    v = n.Scalar();
  }
  template <class E>
  void Enum(const char* key, E& v, const std::vector<std::pair<const char*, E>>& names, bool required = true,
            const Doc& = {}) {
    const yaml::Node* found = Take(key, required);
    if (!found) return;
    const yaml::Node& n = *found;
    std::string all;
    for (const auto& [name, value] : names) {
      if (n.IsScalar() && n.Scalar() == name) {
        v = value;
        return;
      }
      all += (all.empty() ? "" : ", ") + std::string(name);
    }
    Fail(Join(path_, key), n, fmt::format("expected one of {}, got {}", all, yaml::Show(n)));
  }
  void Vec3(const char* key, Vector3d& v, const Bounds& b = kAny, bool required = true) {
    const yaml::Node* found = Take(key, required);
    if (!found) return;
    const yaml::Node& n = *found;
    v = ParseVec3(n, At(key), b, 1.0);
  }
  void Vec3Deg(const char* key, Vector3d& v_rad, const Bounds& b = kAny, bool required = true, const Doc& = {}) {
    const yaml::Node* found = Take(key, required);
    if (!found) return;
    const yaml::Node& n = *found;
    v_rad = ParseVec3(n, At(key), b, kDeg);
  }
  void Array4(const char* key, std::array<double, 4>& v, const Bounds& b = kAny, bool required = true, const Doc& = {}) {
    const yaml::Node* found = Take(key, required);
    if (!found) return;
    const yaml::Node& n = *found;
    const auto list = ParseList(n, At(key), b, 1.0);
    if (list.size() != 4) Fail(Join(path_, key), n, fmt::format("expected a list of 4 numbers, got {}", list.size()));
    std::copy(list.begin(), list.end(), v.begin());
  }
  void List(const char* key, std::vector<double>& v, const Bounds& b = kAny, bool required = true, double scale = 1.0,
            const Doc& = {}) {
    const yaml::Node* found = Take(key, required);
    if (!found) return;
    const yaml::Node& n = *found;
    v = ParseList(n, At(key), b, scale);
  }
  void Vec3List(const char* key, std::vector<Vector3d>& v, bool required = true, const Doc& = {}) {
    const yaml::Node* found = Take(key, required);
    if (!found) return;
    const yaml::Node& n = *found;
    const auto p = At(key);
    if (!n.IsSequence()) Fail(p(), n, fmt::format("expected a list of [x, y, z] points, got {}", yaml::Show(n)));
    v.clear();
    for (std::size_t i = 0; i < n.size(); ++i) v.push_back(ParseVec3(n[i], Item(p, i), kAny, 1.0));
  }
  /// A number or null (absent = keep the default).
  void OptNum(const char* key, std::optional<double>& v, const Bounds& b = kAny, const Doc& = {}) {
    known_.emplace_back(key);
    const yaml::Node& n = node_[key];
    if (!n.IsDefined()) return;
    if (n.IsNull()) {
      v.reset();
      return;
    }
    v = ParseNumber(n, At(key), b);
  }
  void OptVec3(const char* key, std::optional<Vector3d>& v, const Bounds& b = kAny, const Doc& = {}) {
    known_.emplace_back(key);
    const yaml::Node& n = node_[key];
    if (!n.IsDefined()) return;
    if (n.IsNull()) {
      v.reset();
      return;
    }
    v = ParseVec3(n, At(key), b, 1.0);
  }
  template <class T, class F>
  void Section(const char* key, T& value, F&& visit, bool required = true, const Doc& = {}) {
    const yaml::Node* found = Take(key, required);
    if (!found) return;
    const yaml::Node& n = *found;
    Reader sub(n, Join(path_, key), prov_);
    visit(sub, value);
    sub.Finish();
  }
  /// Reject every key but `keep`, saying why they cannot be given.
  void RejectAllBut(const char* keep, const std::string& why) const {
    for (const auto& kv : node_.entries())
      if (kv.key.Scalar() != keep) Fail(Join(path_, kv.key.Scalar()), kv.key, why);
  }
  /// Reject keys nobody asked for (a key given twice was refused when its file was parsed).
  void Finish() const {
    for (const auto& kv : node_.entries()) {
      const std::string& k = kv.key.Scalar();
      // A key merged in from beside `file:` is a new node without a position: its value has one.
      const yaml::Node& at = kv.key.mark().is_null() ? kv.value : kv.key;
      if (std::find(known_.begin(), known_.end(), std::string_view(k)) == known_.end()) {
        std::string all;
        for (const auto& s : std::set<std::string_view>(known_.begin(), known_.end()))
          all += (all.empty() ? "" : ", ") + std::string(s);
        FailKey(Join(path_, k), at, fmt::format("unknown key (known here: {})", all));
      }
    }
  }

 private:
  /// The value of `key`, or nullptr when it is absent or null.
  const yaml::Node* Take(const char* key, bool required) {
    known_.emplace_back(key);
    const yaml::Node& n = node_[key];
    if (!n.IsDefined() || n.IsNull()) {
      if (required) FailKey(Join(path_, key), node_, "missing required key");
      return nullptr;
    }
    return &n;
  }
  // Key paths for errors are written only when there is an error: `p` below is a callable that
  // returns the path (At: this mapping's key; Item: an item of a list at path p).
  struct KeyAt {
    const std::string& path;
    const char* key;
    std::string operator()() const { return Join(path, key); }
  };
  template <class P>
  struct ItemAt {
    const P& list;
    std::size_t i;
    std::string operator()() const { return fmt::format("{}[{}]", list(), i); }
  };
  KeyAt At(const char* key) const { return KeyAt{path_, key}; }
  template <class P>
  static ItemAt<P> Item(const P& p, std::size_t i) {
    return ItemAt<P>{p, i};
  }
  /// A number (yaml::ParseNumberText: unquoted, the whole text) within `b`.
  template <class P>
  double ParseNumber(const yaml::Node& n, const P& p, const Bounds& b) const {
    double v = 0.0;
    if (!yaml::ParseNumberText(n, v)) Fail(p(), n, fmt::format("expected {}, got {}", Describe(b), yaml::Show(n)));
    if (!b.Contains(v)) Fail(p(), n, fmt::format("expected {}, got {}", Describe(b), n.Scalar()));
    return v;
  }
  template <class P>
  std::vector<double> ParseList(const yaml::Node& n, const P& p, const Bounds& b, double scale) const {
    if (!n.IsSequence()) Fail(p(), n, fmt::format("expected a list of numbers, got {}", yaml::Show(n)));
    std::vector<double> out;
    out.reserve(n.size());
    for (std::size_t i = 0; i < n.size(); ++i) out.push_back(scale * ParseNumber(n[i], Item(p, i), b));
    return out;
  }
  template <class P>
  Vector3d ParseVec3(const yaml::Node& n, const P& p, const Bounds& b, double scale) const {
    const auto list = ParseList(n, p, b, scale);
    if (list.size() != 3) Fail(p(), n, fmt::format("expected a list of 3 numbers, got {}", list.size()));
    return Vector3d(list[0], list[1], list[2]);
  }

  const yaml::Node& node_;
  std::string path_;
  const Provenance& prov_;
  std::vector<std::string_view> known_;  // keys asked for (string literals, registry names)
};

class Documenter;

/// Writes a struct as YAML with the same visitor; numbers in shortest round-trip form. Block
/// mappings indented by two spaces, number lists in flow style, strings double-quoted: the layout
/// yaml-cpp's Emitter produced, written directly (the Emitter checks every scalar with regular
/// expressions: 3.3M instructions per resolved.yaml, a tenth of a run's fixed cost).
class Writer final : public Archive {
 public:
  static constexpr bool kReading = false;
  static constexpr bool kDocumenting = false;
  explicit Writer(std::string& out) : out_(out) {}

  // ---- The Archive (mambosim/schema/archive.h) ----
  bool reading() const override { return false; }
  void Number(const char* key, double& v, const Bounds&, bool, const Doc&) override { Put(key, Fmt(v)); }
  void Integer(const char* key, int& v, int, int, bool, const Doc&) override { Put(key, fmt::format("{}", v)); }
  void Bool(const char* key, bool& v, bool, const Doc&) override { Put(key, v ? "true" : "false"); }
  void Vec3(const char* key, Vector3d& v, const Bounds&, bool, const Doc&) override {
    PutList(key, {v.x(), v.y(), v.z()}, 1.0);
  }
  void String(const char* key, std::string& v, bool, const Doc&) override { Put(key, DoubleQuoted(v)); }
  void Choice(const char* key, std::size_t& index, const std::vector<const char*>& names, bool, const Doc&) override {
    if (index < names.size()) Put(key, names[index]);
  }
  void Path(const char* key, std::string& v, bool, const Doc&) override { Put(key, DoubleQuoted(v)); }
  void NumberMap(const char* key, std::map<std::string, double>& v, const Bounds&, bool, const Doc&) override {
    if (v.empty()) {
      Put(key, "{}");
      return;
    }
    Line(std::string(key) + ":");
    for (const auto& [k, x] : v) Line("  " + k + ": " + Fmt(x));
  }
  void Section(const char* key, const std::function<void(Archive&)>& visit, bool, const Doc&) override {
    Line(std::string(key) + ":");
    const std::size_t header_end = out_.size();
    indent_ += 2;
    visit(*this);
    indent_ -= 2;
    if (out_.size() == header_end) out_.insert(header_end - 1, " {}");  // nothing inside: an empty mapping
  }
  void Check(bool, const char*, const std::string&) override {}

  bool Has(const char*) const { return true; }
  void Num(const char* key, double& v, const Bounds& = kAny, bool = true, const Doc& = {}) { Put(key, Fmt(v)); }
  void Int(const char* key, int& v, int, int, bool = true, const Doc& = {}) { Put(key, fmt::format("{}", v)); }
  void Long(const char* key, long& v, long, long, bool = true, const Doc& = {}) { Put(key, fmt::format("{}", v)); }
  void U64(const char* key, std::uint64_t& v, bool = true, const Doc& = {}) { Put(key, fmt::format("{}", v)); }
  void Deg(const char* key, double& v_rad, const Bounds& = kAny, bool = true, const Doc& = {}) {
    Put(key, Fmt(ToDegrees(v_rad)));
  }
  void Bool(const char* key, bool& v, bool = true) { Put(key, v ? "true" : "false"); }
  void Str(const char* key, std::string& v, bool = true, const Doc& = {}) { Put(key, DoubleQuoted(v)); }
  template <class E>
  void Enum(const char* key, E& v, const std::vector<std::pair<const char*, E>>& names, bool = true, const Doc& = {}) {
    for (const auto& [name, value] : names)
      if (value == v) Put(key, name);
  }
  /// A name of letters, digits and _ (a registered controller type), unquoted like an Enum's.
  void Name(const char* key, const std::string& v) { Put(key, v); }
  void Vec3(const char* key, Vector3d& v, const Bounds& = kAny, bool = true) { PutList(key, {v.x(), v.y(), v.z()}, 1.0); }
  void Vec3Deg(const char* key, Vector3d& v, const Bounds& = kAny, bool = true, const Doc& = {}) {
    PutDegList(key, {v.x(), v.y(), v.z()});
  }
  void Array4(const char* key, std::array<double, 4>& v, const Bounds& = kAny, bool = true, const Doc& = {}) {
    PutList(key, std::vector<double>(v.begin(), v.end()), 1.0);
  }
  void List(const char* key, std::vector<double>& v, const Bounds& = kAny, bool = true, double scale = 1.0,
            const Doc& = {}) {
    if (scale == kDeg) PutDegList(key, v);
    else PutList(key, v, 1.0 / scale);
  }
  void Vec3List(const char* key, std::vector<Vector3d>& v, bool = true, const Doc& = {}) {
    if (v.empty()) {
      Put(key, "[]");
      return;
    }
    Line(std::string(key) + ":");
    for (const auto& p : v) Line("  - " + FlowList({p.x(), p.y(), p.z()}));
  }
  void OptNum(const char* key, std::optional<double>& v, const Bounds& = kAny, const Doc& = {}) {
    Put(key, v ? Fmt(*v) : std::string("~"));
  }
  void OptVec3(const char* key, std::optional<Vector3d>& v, const Bounds& = kAny, const Doc& = {}) {
    if (v) Vec3(key, *v);
    else Put(key, "~");
  }
  template <class T, class F>
  void Section(const char* key, T& value, F&& visit, bool = true, const Doc& = {}) {
    Line(std::string(key) + ":");
    const std::size_t header_end = out_.size();
    indent_ += 2;
    visit(*this, value);
    indent_ -= 2;
    if (out_.size() == header_end) {  // nothing inside: an empty mapping
      out_.insert(header_end - 1, " {}");
    }
  }

 private:
  friend class Documenter;  // writes defaults as resolved.yaml does
  static std::string Fmt(double v) { return FormatShortestString(v); }
  /// The degree value whose conversion (deg · π/180) gives back exactly v_rad, so resolved.yaml
  /// reproduces runs bit for bit: v/kDeg can be 1 ulp off the value read from the file.
  static double ToDegrees(double v_rad) {
    double up = v_rad / kDeg, down = up;
    for (int i = 0; i < 8; ++i) {
      if (up * kDeg == v_rad) return up;
      if (down * kDeg == v_rad) return down;
      up = std::nextafter(up, kInf);
      down = std::nextafter(down, -kInf);
    }
    return v_rad / kDeg;
  }
  /// A YAML double-quoted scalar: backslash escapes for the quote, the backslash and control
  /// characters; other bytes (UTF-8 included) as they are.
  static std::string DoubleQuoted(const std::string& s) {
    std::string q = "\"";
    for (const char c : s) {
      switch (c) {
        case '"': q += "\\\""; break;
        case '\\': q += "\\\\"; break;
        case '\n': q += "\\n"; break;
        case '\t': q += "\\t"; break;
        case '\r': q += "\\r"; break;
        default:
          if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
            q += fmt::format("\\x{:02x}", static_cast<unsigned char>(c));
          } else {
            q += c;
          }
      }
    }
    return q + "\"";
  }
  static std::string FlowList(const std::vector<double>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + Fmt(v[i]);
    return s + "]";
  }
  void PutDegList(const char* key, const std::vector<double>& v) {
    std::vector<double> deg;
    for (double x : v) deg.push_back(ToDegrees(x));
    Put(key, FlowList(deg));
  }
  void Put(const char* key, const std::string& text) { Line(std::string(key) + ": " + text); }
  void PutList(const char* key, const std::vector<double>& v, double scale) {
    std::vector<double> scaled;
    for (double x : v) scaled.push_back(x * scale);
    Put(key, FlowList(scaled));
  }
  void Line(const std::string& text) {
    out_.append(static_cast<std::size_t>(indent_), ' ');
    out_ += text;
    out_ += '\n';
  }

  std::string& out_;
  int indent_ = 0;
};

/// The configuration reference: visits a struct as a reader would (every key a file may hold,
/// whatever the values: kReading, kDocumenting) without a file, recording each key's dotted path,
/// kind, default (the member's value before reading), what is allowed, unit and doc line.
class Documenter final : public Archive {
 public:
  static constexpr bool kReading = true;  // every key a file may hold
  static constexpr bool kDocumenting = true;
  struct Row {
    std::string key, kind, default_value, allowed, unit, doc;
    bool section = false;
  };
  Documenter(std::vector<Row>& rows, std::string path) : rows_(rows), path_(std::move(path)) {}

  // ---- The Archive: a registered type's keys. reading() is false: nothing is loaded or checked. ----
  bool reading() const override { return false; }
  void Number(const char* key, double& v, const Bounds& b, bool required, const Doc& doc) override {
    Num(key, v, b, required, doc);
  }
  void Integer(const char* key, int& v, int lo, int hi, bool required, const Doc& doc) override {
    Int(key, v, lo, hi, required, doc);
  }
  void Bool(const char* key, bool& v, bool required, const Doc& doc) override {
    Add(key, "bool", required ? "required" : (v ? "true" : "false"), "true, false", doc);
  }
  void Vec3(const char* key, Vector3d& v, const Bounds& b, bool required, const Doc& doc) override {
    Add(key, "[x, y, z]", required ? "required" : Writer::FlowList({v.x(), v.y(), v.z()}), Allowed(b), doc);
  }
  void String(const char* key, std::string& v, bool required, const Doc& doc) override { Str(key, v, required, doc); }
  void Choice(const char* key, std::size_t& index, const std::vector<const char*>& names, bool required,
              const Doc& doc) override {
    std::string all;
    for (const char* n : names) all += (all.empty() ? "" : ", ") + std::string(n);
    Add(key, "choice", required || index >= names.size() ? "required" : names[index], all, doc);
  }
  void Path(const char* key, std::string& v, bool required, const Doc& doc) override {
    Add(key, "file", required ? "required" : Writer::DoubleQuoted(v), "an existing file", doc);
  }
  void NumberMap(const char* key, std::map<std::string, double>&, const Bounds& b, bool required,
                 const Doc& doc) override {
    Add(key, "name: number, …", required ? "required" : "{}", Allowed(b), doc);
  }
  void Section(const char* key, const std::function<void(Archive&)>& visit, bool required, const Doc& doc) override {
    AddSection(key, required, doc);
    Documenter sub(rows_, Join(path_, key));
    visit(sub);
  }
  void Check(bool, const char*, const std::string&) override {}

  // ---- The scenario schema's kinds ----
  bool Has(const char*) const { return true; }
  void Fail(const std::string&, const yaml::Node&, const std::string&) const {}
  const yaml::Node& Node(const char*) const { return none_; }
  void MarkKnown(const char*) {}
  void RegisteredType(const char* key, std::string& v) {
    Add(key, "choice", "required", "a registered controller type (below)", {"", "the controller"});
    (void)v;
  }
  void RejectAllBut(const char*, const std::string&) const {}
  void Num(const char* key, double& v, const Bounds& b = kAny, bool required = true, const Doc& doc = {}) {
    Add(key, "number", required ? "required" : Writer::Fmt(v), Allowed(b), doc);
  }
  void Int(const char* key, int& v, int lo, int hi, bool required = true, const Doc& doc = {}) {
    Add(key, "integer", required ? "required" : fmt::format("{}", v), fmt::format("[{}, {}]", lo, hi), doc);
  }
  void Long(const char* key, long& v, long lo, long hi, bool required = true, const Doc& doc = {}) {
    Add(key, "integer", required ? "required" : fmt::format("{}", v), fmt::format("[{}, {}]", lo, hi), doc);
  }
  void U64(const char* key, std::uint64_t& v, bool required = true, const Doc& doc = {}) {
    Add(key, "integer", required ? "required" : fmt::format("{}", v), "[0, 2⁶⁴ − 1]", doc);
  }
  void Deg(const char* key, double& v_rad, const Bounds& b_deg = kAny, bool required = true, const Doc& doc = {}) {
    Add(key, "number", required ? "required" : Writer::Fmt(Writer::ToDegrees(v_rad)), Allowed(b_deg), doc);
  }
  void Bool(const char* key, bool& v, bool required = true) { Bool(key, v, required, Doc{}); }
  void Str(const char* key, std::string& v, bool required = true, const Doc& doc = {}) {
    Add(key, "string", required ? "required" : Writer::DoubleQuoted(v), "non-empty", doc);
  }
  template <class E>
  void Enum(const char* key, E& v, const std::vector<std::pair<const char*, E>>& names, bool required = true,
            const Doc& doc = {}) {
    std::size_t index = names.size();
    std::vector<const char*> keys;
    for (std::size_t i = 0; i < names.size(); ++i) {
      keys.push_back(names[i].first);
      if (names[i].second == v) index = i;
    }
    Choice(key, index, keys, required, doc);
  }
  void Vec3(const char* key, Vector3d& v, const Bounds& b = kAny, bool required = true) { Vec3(key, v, b, required, Doc{}); }
  void Vec3Deg(const char* key, Vector3d& v, const Bounds& b = kAny, bool required = true, const Doc& doc = {}) {
    Add(key, "[x, y, z]", required ? "required" : DegList({v.x(), v.y(), v.z()}), Allowed(b), doc);
  }
  void Array4(const char* key, std::array<double, 4>& v, const Bounds& b = kAny, bool required = true,
              const Doc& doc = {}) {
    Add(key, "4 numbers", required ? "required" : Writer::FlowList(std::vector<double>(v.begin(), v.end())), Allowed(b),
        doc);
  }
  void List(const char* key, std::vector<double>& v, const Bounds& b = kAny, bool required = true, double scale = 1.0,
            const Doc& doc = {}) {
    std::vector<double> shown;
    for (double x : v) shown.push_back(x / scale);
    Add(key, "list of numbers", required ? "required" : (scale == kDeg ? DegList(v) : Writer::FlowList(shown)),
        Allowed(b), doc);
  }
  void Vec3List(const char* key, std::vector<Vector3d>&, bool required = true, const Doc& doc = {}) {
    Add(key, "list of [x, y, z]", required ? "required" : "[]", "any numbers", doc);
  }
  void OptNum(const char* key, std::optional<double>& v, const Bounds& b = kAny, const Doc& doc = {}) {
    Add(key, "number or ~", v ? Writer::Fmt(*v) : "~", Allowed(b), doc);
  }
  void OptVec3(const char* key, std::optional<Vector3d>& v, const Bounds& b = kAny, const Doc& doc = {}) {
    Add(key, "[x, y, z] or ~", v ? Writer::FlowList({v->x(), v->y(), v->z()}) : "~", Allowed(b), doc);
  }
  template <class T, class F>
  void Section(const char* key, T& value, F&& visit, bool required = true, const Doc& doc = {}) {
    AddSection(key, required, doc);
    Documenter sub(rows_, Join(path_, key));
    visit(sub, value);
  }

 private:
  static std::string Allowed(const Bounds& b) {
    if (b.lo == -kInf && b.hi == kInf) return "any";
    if (b.hi == kInf) return fmt::format("{} {}", b.lo_open ? ">" : "≥", b.lo);
    if (b.lo == -kInf) return fmt::format("{} {}", b.hi_open ? "<" : "≤", b.hi);
    return fmt::format("{}{}, {}{}", b.lo_open ? "(" : "[", b.lo, b.hi, b.hi_open ? ")" : "]");
  }
  static std::string DegList(const std::vector<double>& rad) {
    std::vector<double> deg;
    for (double x : rad) deg.push_back(Writer::ToDegrees(x));
    return Writer::FlowList(deg);
  }
  void Add(const char* key, std::string kind, std::string default_value, std::string allowed, const Doc& doc) {
    rows_.push_back({Join(path_, key), std::move(kind), std::move(default_value), std::move(allowed), doc.unit, doc.text});
  }
  void AddSection(const char* key, bool required, const Doc& doc) {
    rows_.push_back({Join(path_, key), "section", required ? "required" : "", "", doc.unit, doc.text, true});
  }

  std::vector<Row>& rows_;
  std::string path_;
  const yaml::Node none_;
};

// ---- The schema: one visitor per struct serves reading, writing and documenting. ----

template <class A>
void VisitVehicle(A& a, VehicleConfig& c) {
  a.Str("name", c.name, false, {"", "the vehicle's name"});
  a.Num("mass", c.mass, kPositive, true, {"kg", "mass m"});
  a.Vec3("inertia", c.inertia_diag, kPositive, true, {"kg·m²", "diagonal of the inertia J (about x_B, y_B, z_B)"});
  a.Num("arm_length", c.arm_length, kPositive, true, {"m", "hub to rotor; rotors at ±45° (X layout)"});
  a.Num("rotor_height", c.rotor_height, kAny, true, {"m", "z_B of the rotor plane (negative: above the CoM)"});
  a.Num("rotor_radius", c.rotor_radius, kPositive, true, {"m", "rotor radius r"});
  a.Num("air_density", c.air_density, kPositive, true, {"kg/m³", "air density ρ"});
  a.Num("thrust_coefficient", c.thrust_coefficient, kPositive, true, {"", "Ct: b = Ct ρ A r² (A = π r²)"});
  a.Num("torque_coefficient", c.torque_coefficient, kPositive, true, {"", "Cq: k = Cq ρ A r³"});
  a.Array4("spin", c.spin, Range(-1, 1), true, {"", "each rotor's spin, +1 clockwise seen from above, −1 counter-clockwise"});
  if constexpr (A::kReading) {
    for (int i = 0; i < 4; ++i)
      if (c.spin[i] != 1.0 && c.spin[i] != -1.0)
        a.Fail(fmt::format("vehicle.spin[{}]", i), a.Node("spin"), "expected +1 (clockwise from above) or -1");
  }
  a.Num("command_to_speed_sq", c.command_to_speed_sq, kPositive, true,
        {"(rad/s)²", "rotor speed squared per motor command unit (ω² = c·cmd)"});
  a.Num("command_min", c.command_min, kNonNegative, true, {"", "least motor command"});
  a.Num("command_max", c.command_max, kPositive, true, {"", "greatest motor command (above command_min)"});
  a.Num("motor_time_constant", c.motor_time_constant, Range(0.0, 1.0), true,
        {"s", "first-order motor lag τ_m; 0 = Simulink's static map (rotor speeds leave the ODE state)"});
  a.Num("gravity", c.gravity, kPositive, true, {"m/s²", "gravity g"});
}

const std::vector<std::pair<const char*, TimeseriesFormat>> kTimeseriesFormats = TimeseriesFormatNames();
const std::vector<std::pair<const char*, AttitudeMode>> kAttitudeModes = {{"heading", AttitudeMode::kHeading}, {"minimum_tilt", AttitudeMode::kMinimumTilt}};

template <class A>
void VisitModelOverride(A& a, ModelOverride& m) {
  a.OptNum("mass", m.mass, kPositive, {"kg", "the controller's mass; ~ = the plant's"});
  a.OptVec3("inertia", m.inertia_diag, kPositive, {"kg·m²", "the controller's inertia diagonal; ~ = the plant's"});
  a.OptNum("thrust_scale", m.thrust_scale, kPositive, {"", "multiplies the plant's b and k in the controller's model"});
}

template <class A>
void VisitController(A& a, ControllerConfig& c) {
  if constexpr (A::kReading) {
    a.RegisteredType("type", c.type);
    c.params = FindRegisteredController(c.type)->defaults;
  } else {
    a.Name("type", c.type);
  }
  a.Str("name", c.name, false, {"", "names the output directory runs/<scenario>-<name>/; default: the file stem or the type"});
  const Doc model_doc{"", "the controller's own model of the vehicle (default: the plant's), or `nominal`"};
  if constexpr (A::kReading) {
    const yaml::Node& m = a.Node("model");
    if (m.IsDefined() && m.IsScalar() && !m.IsNull()) {
      if (m.Scalar() != "nominal")
        a.Fail("controller.model", m, fmt::format("expected a mapping (mass, inertia, thrust_scale) or nominal, got '{}'",
                                                  m.Scalar()));
      a.MarkKnown("model");
      c.model.nominal = true;
    } else {
      a.Section("model", c.model, [](auto& s, ModelOverride& mo) { VisitModelOverride(s, mo); }, false, model_doc);
    }
  } else {
    a.Section("model", c.model, [](auto& s, ModelOverride& mo) { VisitModelOverride(s, mo); }, false, model_doc);
  }
  // A bound on a step's wall time: written only when given, so resolved.yaml is as before.
  if constexpr (A::kReading)
    a.OptNum("timeout", c.timeout, kPositive,
             {"s", "a control step taking longer (wall time) ends the run controller_failed; ~ = no bound"});
  else if (c.timeout) a.Num("timeout", *c.timeout);
  // The type's own keys, declared once with its registration (control/registry.h).
  const ControllerRegistration* r = FindRegisteredController(c.type);
  if (!r) throw std::invalid_argument("controller type '" + c.type + "' is not registered");
  r->visit(a, c.params);
}

const std::vector<std::pair<const char*, ReferenceType>> kReferenceTypes = {
    {"hover", ReferenceType::kHover}, {"step", ReferenceType::kStep},
    {"lemniscate", ReferenceType::kLemniscate}, {"circle", ReferenceType::kCircle},
    {"waypoints", ReferenceType::kWaypoints}};

template <class A>
void VisitReference(A& a, ReferenceConfig& c) {
  a.Enum("type", c.type, kReferenceTypes, true, {"", "the reference trajectory"});
  switch (c.type) {
    case ReferenceType::kHover:
      a.Vec3("position", c.position_I, kAny, true, {"m", "the point held, in I (NED)"});
      a.Deg("yaw_deg", c.yaw, kAny, false, {"deg", "heading"});
      break;
    case ReferenceType::kStep:
      a.Vec3("position", c.position_I, kAny, true, {"m", "the start, in I (NED)"});
      a.Deg("yaw_deg", c.yaw, kAny, false, {"deg", "heading at the start"});
      a.Vec3("step", c.step_I, kAny, false, {"m", "added to the position at step_time"});
      a.Deg("step_yaw_deg", c.step_yaw, kAny, false, {"deg", "added to the heading at step_time"});
      a.Num("step_time", c.step_time, kNonNegative, true, {"s", "when the step is taken"});
      break;
    case ReferenceType::kLemniscate: {
      auto& l = c.lemniscate;
      a.Vec3("center", l.center_I, kAny, true, {"m", "[cx, cy, z0]: x = cx + A sin ωt, y = cy + A sin ωt cos ωt, z = z0 + Az sin ωz t"});
      a.Num("amplitude", l.amplitude, kNonNegative, true, {"m", "A"});
      a.Num("frequency", l.frequency, kNonNegative, true, {"rad/s", "ω"});
      a.Num("z_amplitude", l.z_amplitude, kNonNegative, true, {"m", "Az"});
      a.Num("z_frequency", l.z_frequency, kNonNegative, true, {"rad/s", "ωz"});
      a.Deg("yaw_deg", l.yaw, kAny, false, {"deg", "constant heading"});
      break;
    }
    case ReferenceType::kCircle: {
      auto& ci = c.circle;
      a.Vec3("center", ci.center_I, kAny, true, {"m", "centre: x = cx + R cos(ωt + φ), y = cy + R sin(ωt + φ)"});
      a.Num("radius", ci.radius, kNonNegative, true, {"m", "R"});
      a.Num("frequency", ci.frequency, kAny, true, {"rad/s", "ω (positive: clockwise seen from above)"});
      a.Deg("phase_deg", ci.phase, kAny, false, {"deg", "φ"});
      a.Deg("yaw_deg", ci.yaw, kAny, false, {"deg", "initial heading"});
      a.Deg("yaw_rate_deg", ci.yaw_rate, kAny, false, {"deg/s", "constant yaw rate"});
      break;
    }
    case ReferenceType::kWaypoints: {
      auto& w = c.waypoints;
      a.Vec3List("waypoints", w.waypoints_I, true, {"m", "at least 2 points [x, y, z] in I, no two consecutive equal"});
      a.List("yaw_deg", w.yaw, kAny, false, kDeg, {"deg", "one heading per waypoint; [] = 0 throughout"});
      a.List("times", w.times, kNonNegative, false, 1.0,
             {"s", "arrival times, the first 0, increasing; [] = allocated from max_speed and max_acceleration"});
      a.Num("max_speed", w.max_speed, kPositive, false, {"m/s", "v_max of the time allocation"});
      a.Num("max_acceleration", w.max_acceleration, kPositive, false, {"m/s²", "a_max of the time allocation"});
      a.OptNum("time_factor", w.time_factor, kPositive,
               {"", "~: stretch the times to meet the binding limit exactly; else a fixed factor on the trapezoid times"});
      a.Num("min_segment_time", w.min_segment_time, kPositive, false, {"s", "floor on an allocated segment time"});
      a.Bool("free_end_snap", w.free_end_snap, false, {"", "false: snap 0 at both ends"});
      break;
    }
  }
}

template <class A>
void VisitInitialState(A& a, InitialStateConfig& c) {
  a.Enum("mode", c.mode,
         std::vector<std::pair<const char*, InitialMode>>{{"on_reference", InitialMode::kOnReference},
                                                          {"level_hover", InitialMode::kLevelHover},
                                                          {"on_ground", InitialMode::kOnGround}},
         false,
         {"", "on_reference: the reference's full flat state; level_hover: level at its start, rotors at hover "
              "speed; on_ground: at rest on the feet below it (needs ground)"});
  a.Vec3("position_offset", c.position_offset, kAny, false, {"m", "added to the position"});
  a.Vec3("velocity_offset", c.velocity_offset, kAny, false, {"m/s", "added to the velocity"});
  a.Vec3Deg("attitude_offset_deg", c.attitude_offset, kAny, false,
            {"deg", "roll, pitch, yaw, applied on the right (body frame)"});
  a.Vec3("rate_offset", c.rate_offset, kAny, false, {"rad/s", "added to the body rates"});
}

const std::vector<std::pair<const char*, CvodeMethod>> kMethods = {{"adams", CvodeMethod::kAdams}, {"bdf", CvodeMethod::kBdf}};
const std::vector<std::pair<const char*, CvodeRestart>> kRestarts = {{"reinit", CvodeRestart::kReinit}, {"continue", CvodeRestart::kContinue}};
template <class A>
void VisitIntegrator(A& a, CvodeOptions& c) {
  a.Enum("method", c.method, kMethods, false, {"", "adams (fixed-point iteration) or bdf (Newton, dense direct solver)"});
  a.Enum("restart", c.restart, kRestarts, false,
         {"", "continue: CVODE's history kept across the control instants (stop time); reinit: restarted each period"});
  a.Num("rtol", c.rtol, Range(1e-14, 1e-1), false, {"", "relative tolerance"});
  a.Num("atol", c.atol, Bounds{0.0, 1.0, true, false}, false, {"", "absolute tolerance (state units)"});
  a.Num("max_step", c.max_step, kNonNegative, false, {"s", "largest step; 0 = none"});
  a.Long("max_steps", c.max_steps, 1, 100000000, false, {"", "steps per control period before the run fails"});
  a.Int("max_order", c.max_order, 0, 12, false, {"", "0 = CVODE's default (Adams 12, BDF 5)"});
  a.Bool("initial_step_hint", c.initial_step_hint, false, {"", "reinit: start each period with the last step size"});
  a.Bool("fast_vector_ops", c.fast_vector_ops, false, {"", "the optimised N_Vector kernels; false = SUNDIALS' own"});
}

template <class A>
void VisitTermination(A& a, TerminationBounds& c) {
  a.Num("max_position", c.max_position, kPositive, false, {"m", "|p_I| beyond it: diverged"});
  a.Num("max_speed", c.max_speed, kPositive, false, {"m/s", "|v_I| beyond it: diverged"});
  a.Num("max_rate", c.max_rate, kPositive, false, {"rad/s", "|w_B| beyond it: diverged"});
  a.OptNum("ground_z", c.ground_z, kAny, {"m", "the ground plane (NED: z > ground_z is a ground strike); ~ = none"});
}

template <class A>
void VisitSensor(A& a, SensorOptions& c) {
  a.Int("delay_steps", c.delay_steps, 0, 1000, false, {"", "control periods the true state reaches the controller late"});
  a.Num("position_noise", c.position_noise, kNonNegative, false, {"m", "1σ white noise on the position"});
  a.Num("velocity_noise", c.velocity_noise, kNonNegative, false, {"m/s", "1σ white noise on the velocity"});
  a.Num("attitude_noise", c.attitude_noise, kNonNegative, false, {"rad", "1σ white noise on the attitude"});
  a.Num("rate_noise", c.rate_noise, kNonNegative, false, {"rad/s", "1σ white noise on the body rates"});
  a.U64("seed", c.seed, false, {"", "seed of the noise"});
}

// A bound that is absent by default: null (or no key) in YAML is +∞ in the model, and +∞ is
// written back as null, so resolved.yaml round-trips.
template <class A>
void NumOrInfinity(A& a, const char* key, double& v, const Bounds& b, const Doc& doc) {
  std::optional<double> o;
  if (std::isfinite(v)) o = v;
  a.OptNum(key, o, b, doc);
  v = o ? *o : kInf;
}

template <class A>
void VisitInertialSensor(A& a, InertialSensorParams& c) {
  a.Num("rate", c.rate, kPositive, false, {"Hz", "sample rate (at most the control rate)"});
  a.Num("noise_density", c.noise_density, kNonNegative, false, {"unit/√Hz", "white noise; 1σ per sample = density·√rate"});
  a.Vec3("bias", c.bias, kAny, false, {"unit", "constant bias (the residual after start-up calibration)"});
  a.Num("bias_random_walk", c.bias_random_walk, kNonNegative, false, {"unit/√s", "bias random walk"});
  NumOrInfinity(a, "range", c.range, kPositive, {"unit", "each axis saturates at ±range; ~ = none"});
  a.Num("resolution", c.resolution, kNonNegative, false, {"unit", "quantisation step; 0 = none"});
  a.Int("delay_steps", c.delay_steps, 0, 1000, false, {"", "control periods of delay"});
  // In-flight vibration (docs/design.md §13.4), written only when on.
  if (A::kReading || c.vibration.enabled())
    a.Section("vibration", c.vibration, [](auto& g, VibrationParams& v) {
      g.Vec3("sigma", v.sigma, kNonNegative, true, {"unit", "1σ per axis at reference_speed"});
      g.Num("frequency", v.frequency, kPositive, true, {"Hz", "centre of the sampled band (below rate/2)"});
      g.Num("bandwidth", v.bandwidth, kPositive, true, {"Hz", "the resonance's width"});
      g.Num("reference_speed", v.reference_speed, kPositive, true, {"rad/s", "mean rotor speed at which sigma holds"});
    }, false, {"", "in-flight vibration, a resonance scaled by the rotor speed (docs/design.md §13.4); absent = none"});
}

template <class A>
void VisitEstimator(A& a, EstimatorParams& e, SensorSuiteParams& s) {
  a.Enum("type", e.type,
         std::vector<std::pair<const char*, EstimatorType>>{
             {"truth", EstimatorType::kTruth}, {"simulink", EstimatorType::kSimulink}, {"mocap", EstimatorType::kMocap}},
         false,
         {"", "truth: the controller sees the true state (through sensor:); simulink: the Simulink flight software's "
              "estimator on the sensors below; mocap: motion capture. The keys below need simulink or mocap"});
  if (e.type == EstimatorType::kTruth && !A::kDocumenting) {
    if constexpr (A::kReading)
      a.RejectAllBut("type", "has no effect with estimator.type: truth (the controller sees the true state, "
                             "through the sensor: section)");
    return;
  }
  a.Num("attitude_time_constant", e.attitude_time_constant, kPositive, false,
        {"s", "complementary filter: roll and pitch pulled towards the accelerometer's gravity direction"});
  a.Num("accelerometer_gate", e.accelerometer_gate, kPositive, false,
        {"", "the accelerometer corrects the attitude only while | |f_B|/g − 1 | is below it"});
  a.Num("mocap_yaw_time_constant", e.mocap_yaw_time_constant, kPositive, false,
        {"s", "yaw pulled towards a fused motion-capture yaw (simulink)"});
  a.Num("process_noise_density", e.process_noise_density, kNonNegative, false,
        {"(m/s²)/√Hz", "extra white acceleration noise the Kalman filter allows"});
  a.Num("baro_bias_sigma", e.baro_bias_sigma, kPositive, false, {"m", "prior 1σ of the barometer bias"});
  // The near-ground keys are written only when set, so resolved.yaml of a run without them is as before.
  if (A::kReading || e.ground_z)
    a.OptNum("ground_z", e.ground_z, kAny, {"m", "the floor the flight software measures altitude from; ~ = termination.ground_z"});
  if (A::kReading || e.floor_reset_height)
    a.OptNum("floor_reset_height", e.floor_reset_height, kNonNegative,
             {"m", "an altitude estimate below the floor resets to resting this high (simulink); ~ = no reset"});
  if (A::kReading || e.min_height_for_acceleration)
    a.OptNum("min_height_for_acceleration", e.min_height_for_acceleration, kNonNegative,
             {"m", "below it the horizontal velocity is not propagated with the accelerometer (simulink); ~ = always"});
  if (A::kReading || e.accelerometer_prefilter)
    a.Bool("accelerometer_prefilter", e.accelerometer_prefilter, false,
           {"", "the flight software's 6-tap FIR on every accelerometer sample"});
  a.U64("seed", s.seed, false, {"", "seed of the sensors' noise"});
  // The start-up calibration (docs/design.md §13.3), written only when on.
  if (A::kReading || s.calibration.enabled)
    a.Section("calibration", s.calibration, [](auto& g, StartupCalibration& c) {
      g.Bool("enabled", c.enabled, false, {"", "average the sensors at rest before flight"});
      g.Int("samples", c.samples, 1, 1000000, false, {"", "readings averaged"});
      g.Deg("floor_roll_deg", c.floor_tilt.x(), Range(-45.0, 45.0), false, {"deg", "roll of the floor it rests on"});
      g.Deg("floor_pitch_deg", c.floor_tilt.y(), Range(-45.0, 45.0), false, {"deg", "pitch of the floor it rests on"});
    }, false, {"", "the start-up calibration (docs/design.md §13.3)"});
  a.Section("gyro", s.gyro, [](auto& g, InertialSensorParams& p) { VisitInertialSensor(g, p); }, false,
            {"", "the gyroscope (unit: rad/s)"});
  a.Section("accelerometer", s.accelerometer, [](auto& g, InertialSensorParams& p) { VisitInertialSensor(g, p); }, false,
            {"", "the accelerometer (unit: m/s²)"});
  a.Section("sonar", s.sonar, [](auto& g, RangeSensorParams& p) {
    g.Bool("enabled", p.enabled, false, {"", "the downward range sensor"});
    g.Num("rate", p.rate, kPositive, false, {"Hz", "sample rate"});
    g.Num("noise_density", p.noise_density, kNonNegative, false, {"m/√Hz", "white noise"});
    g.Num("min_range", p.min_range, kNonNegative, false, {"m", "closer is invalid"});
    NumOrInfinity(g, "max_range", p.max_range, kPositive, {"m", "farther is invalid; ~ = none"});
    g.Deg("max_tilt_deg", p.max_tilt, Bounds{0.0, 90.0, true, false}, false, {"deg", "beyond it the echo is lost"});
    g.Num("dropout_probability", p.dropout_probability, Range(0.0, 1.0), false, {"", "per sample"});
    g.Num("resolution", p.resolution, kNonNegative, false, {"m", "quantisation step; 0 = none"});
    g.Int("delay_steps", p.delay_steps, 0, 1000, false, {"", "control periods of delay"});
    if (std::decay_t<decltype(g)>::kReading || !p.position_B.isZero())
      g.Vec3("position", p.position_B, kAny, false, {"m", "mounting point in B"});
  }, false, {"", "the sonar"});
  a.Section("optical_flow", s.optical_flow, [](auto& g, FlowSensorParams& p) {
    g.Bool("enabled", p.enabled, false, {"", "the downward camera's optical flow"});
    g.Num("rate", p.rate, kPositive, false, {"Hz", "sample rate"});
    g.Num("noise_density", p.noise_density, kNonNegative, false, {"(rad/s)/√Hz", "white noise"});
    g.Num("min_height", p.min_height, kNonNegative, false, {"m", "below it the image is out of focus (invalid)"});
    NumOrInfinity(g, "max_flow", p.max_flow, kPositive, {"rad/s", "per axis, beyond it invalid; ~ = none"});
    g.Int("delay_steps", p.delay_steps, 0, 1000, false, {"", "control periods of delay"});
    if (std::decay_t<decltype(g)>::kReading || !p.position_B.isZero())
      g.Vec3("position", p.position_B, kAny, false, {"m", "mounting point in B"});
  }, false, {"", "the optical flow"});
  a.Section("barometer", s.barometer, [](auto& g, BarometerParams& p) {
    g.Bool("enabled", p.enabled, false, {"", "the barometric altimeter"});
    g.Num("rate", p.rate, kPositive, false, {"Hz", "sample rate"});
    g.Num("noise_density", p.noise_density, kNonNegative, false, {"m/√Hz", "white noise"});
    g.Num("bias", p.bias, kAny, false, {"m", "constant bias"});
    g.Num("bias_random_walk", p.bias_random_walk, kNonNegative, false, {"m/√s", "bias random walk"});
    g.Num("resolution", p.resolution, kNonNegative, false, {"m", "quantisation step; 0 = none"});
    g.Int("delay_steps", p.delay_steps, 0, 1000, false, {"", "control periods of delay"});
  }, false, {"", "the barometer"});
  a.Section("mocap", s.mocap, [](auto& g, MocapParams& p) {
    g.Bool("enabled", p.enabled, false, {"", "a motion-capture pose"});
    g.Num("rate", p.rate, kPositive, false, {"Hz", "sample rate"});
    g.Num("position_noise_density", p.position_noise_density, kNonNegative, false, {"m/√Hz", "white noise on the position"});
    g.Num("attitude_noise_density", p.attitude_noise_density, kNonNegative, false,
          {"rad/√Hz", "white noise on the attitude (a body-frame rotation vector)"});
    g.Int("delay_steps", p.delay_steps, 0, 1000, false, {"", "control periods of delay"});
  }, false, {"", "motion capture"});
}

template <class A>
void VisitDisturbance(A& a, DisturbanceOptions& c) {
  a.Vec3("force", c.force_I, kAny, false, {"N", "constant force, in I"});
  a.Vec3("torque", c.torque_B, kAny, false, {"N·m", "constant torque, in B"});
  a.Vec3("wind", c.wind_I, kAny, false, {"m/s", "constant wind for drag_coefficient, in I"});
  a.Num("drag_coefficient", c.drag_coefficient, kNonNegative, false, {"N/(m/s)", "f = −c (v − wind)"});
}

/// A section that may be absent: absent (or null) on reading leaves `v` empty, and the writer
/// writes it only when `v` holds a value.
template <class A, class T, class F>
void OptionalSection(A& a, const char* key, std::optional<T>& v, F&& visit, const Doc& doc) {
  if constexpr (A::kReading) {
    if (a.Has(key)) v.emplace();
  }
  if (A::kReading || v) {
    T none{};
    a.Section(key, v ? *v : none, visit, false, doc);
  }
}

template <class A>
void VisitWind(A& a, WindConfig& w) {
  a.Vec3("mean", w.mean_I, kAny, false, {"m/s", "constant wind in I (or disturbance.wind, not both)"});
  a.Num("airspeed_floor", w.airspeed_floor, kPositive, false,
        {"m/s", "V of the frozen turbulence field = max(|mean|, airspeed_floor)"});
  OptionalSection(a, "gust", w.gust, [](auto& s, DiscreteGust& g) {
    s.Num("start_time", g.start_time, kNonNegative, true, {"s", "when the gust starts"});
    s.Num("length", g.length, kPositive, true, {"m", "d_m: it builds up over x = V (t − start_time) ∈ [0, d_m]"});
    s.Vec3("amplitude", g.amplitude_I, kAny, true, {"m/s", "V_m, in I"});
    s.OptNum("hold_time", g.hold_time, kNonNegative, {"s", "at V_m, then the mirror-image ramp down; ~ = stays (the standard)"});
  }, {"", "a MIL-F-8785C discrete (1 − cos) gust; absent = none"});
  OptionalSection(a, "dryden", w.dryden, [](auto& s, DrydenConfig& d) {
    s.OptNum("wind_speed_20ft", d.wind_speed_20ft, kNonNegative,
             {"m/s", "W20: MIL-F-8785C low-altitude intensities and scales (or sigma and length_scale)"});
    s.Num("height", d.height, kPositive, false, {"m", "above ground, for the low-altitude forms (clamped to [10, 1000] ft)"});
    s.OptVec3("sigma", d.sigma, kNonNegative, {"m/s", "[σu, σv, σw], replaces the W20 values"});
    s.OptVec3("length_scale", d.length_scale, kPositive, {"m", "[Lu, Lv, Lw], replaces the W20 values"});
    s.U64("seed", d.seed, false, {"", "seed of the turbulence"});
  }, {"", "Dryden turbulence; absent = none"});
}

template <class A>
void VisitPlantMismatch(A& a, PlantMismatch& m) {
  a.Num("mass", m.mass, kPositive, false, {"", "× m (1.1: the plant is 10 % heavier than the controller believes)"});
  a.Num("inertia", m.inertia, kPositive, false, {"", "× J, every axis"});
  a.Num("thrust", m.thrust, kPositive, false, {"", "× b, thrust per ω² (0.9: rotors 10 % weaker)"});
  a.Num("torque", m.torque, kPositive, false, {"", "× k, reaction torque per ω² (yaw authority)"});
  a.Num("motor_time_constant", m.motor_time_constant, kPositive, false, {"", "× τ_m"});
}

template <class A>
void VisitScenario(A& a, ScenarioConfig& c) {
  a.Str("name", c.name, false, {"", "names the output directory runs/<name>-<controller>/; default: the file stem"});
  a.Num("duration", c.sim.duration, Bounds{0.0, kMaxDuration, true, false}, true,
        {"s", "a whole number of control periods, at most 3600 s and 10⁷ periods"});
  a.Num("control_period", c.sim.ts, Range(1e-5, 1.0), false, {"s", "the controller's period Ts"});
  a.Section("vehicle", c.vehicle, [](auto& s, VehicleConfig& v) { VisitVehicle(s, v); }, true,
            {"", "the vehicle (a file name, a mapping, or a mapping with file: and keys that replace the file's)"});
  a.Section("controller", c.controller, [](auto& s, ControllerConfig& v) { VisitController(s, v); }, true,
            {"", "the controller: a registered type and its keys (file, mapping or file: as for vehicle)"});
  a.Section("reference", c.reference, [](auto& s, ReferenceConfig& v) { VisitReference(s, v); }, true,
            {"", "the reference trajectory"});
  a.Enum("reference_attitude", c.sim.reference_attitude, kAttitudeModes, false,
         {"", "the reference attitude the metrics and the initial state use"});
  a.Section("initial_state", c.initial_state, [](auto& s, InitialStateConfig& v) { VisitInitialState(s, v); }, false,
            {"", "where the run starts"});
  a.Section("integrator", c.sim.cvode, [](auto& s, CvodeOptions& v) { VisitIntegrator(s, v); }, false,
            {"", "CVODE's options"});
  a.Num("quaternion_tolerance", c.sim.quaternion_tolerance, kPositive, false,
        {"", "renormalise (and restart CVODE) when |1 − |q|| exceeds it"});
  a.Section("termination", c.sim.bounds, [](auto& s, TerminationBounds& v) { VisitTermination(s, v); }, false,
            {"", "a run ends diverged or crashed beyond these"});
  a.Section("sensor", c.sim.sensor, [](auto& s, SensorOptions& v) { VisitSensor(s, v); }, false,
            {"", "what the controller sees with estimator.type: truth"});
  // Written only when an estimator is on, so that resolved.yaml of a truth run is as before.
  if (A::kReading || c.sim.estimator.type != EstimatorType::kTruth)
    a.Section("estimator", c.sim, [](auto& s, SimOptions& v) { VisitEstimator(s, v.estimator, v.sensors); }, false,
              {"", "onboard sensors and estimator in the loop (docs/design.md §11.1–11.2; a file name or a mapping)"});
  a.Section("disturbance", c.sim.disturbance, [](auto& s, DisturbanceOptions& v) { VisitDisturbance(s, v); }, false,
            {"", "constant external loads"});
  // Hardware-like effects (docs/design.md §11): written to resolved.yaml only when switched on, so
  // the resolved configuration of a nominal scenario is what it was before they existed.
  if (A::kReading || !c.plant_mismatch.IsNone())
    a.Section("plant_mismatch", c.plant_mismatch, [](auto& s, PlantMismatch& m) { VisitPlantMismatch(s, m); }, false,
              {"", "the flown plant as factors on the vehicle, which is what the controller believes"});
  if (A::kReading || c.sim.actuator.delay_steps != 0)
    a.Section("actuator", c.sim.actuator, [](auto& s, ActuatorOptions& o) {
      s.Int("delay_steps", o.delay_steps, 0, 1000, false,
            {"", "control periods from a command to the motors (they hold the initial speeds until the first)"});
    }, false, {"", "the actuators"});
  OptionalSection(a, "wind", c.wind, [](auto& s, WindConfig& w) { VisitWind(s, w); },
                  {"", "a wind model (docs/design.md §11.3); absent = none"});
  OptionalSection(a, "ground", c.ground, [](auto& s, GroundConfig& g) {
    s.Num("foot_height", g.foot_height, kPositive, false, {"m", "z_B of the four feet (at the rotors' x, y)"});
    s.Num("stiffness", g.stiffness, kPositive, false, {"N/m^1.5", "per foot: f_n = k δ^1.5 (1 + d δ̇)"});
    s.Num("damping", g.damping, kNonNegative, false, {"s/m", "d"});
    s.Num("friction", g.friction, kNonNegative, false, {"", "μ, Coulomb"});
    s.Num("slip_speed", g.slip_speed, kPositive, false, {"m/s", "regularisation of the friction's direction"});
    s.Num("crash_speed", g.crash_speed, kPositive, false, {"m/s", "a foot arriving faster ends the run crashed"});
    s.Bool("ground_effect", g.ground_effect, false, {"", "the Cheeseman–Bennett thrust gain near the ground"});
  }, {"", "contact with the plane termination.ground_z (docs/design.md §11.5); absent = none"});
  OptionalSection(a, "takeoff", c.takeoff, [](auto& s, TakeoffConfig& t) {
    s.Num("duration", t.duration, kPositive, true, {"s", "from rest on the ground to the reference's start"});
  }, {"", "a vertical take-off segment before the reference (needs initial_state.mode: on_ground); absent = none"});
  OptionalSection(a, "aerodynamics", c.sim.aerodynamics, [](auto& s, AeroParams& p) {
    s.Num("rotor_drag", p.rotor_drag, kNonNegative, true, {"kg/rad", "k_d: in-plane H-force −ω_i k_d v_i"});
    s.Num("inflow_drag", p.inflow_drag, kNonNegative, true, {"kg/rad", "k_z: axial H-force −ω_i k_z v_i,z"});
    s.Num("flapping", p.flapping, kNonNegative, true, {"kg·m/rad", "k_flap: moment −k_flap ω_i (v_i × e3)"});
    s.Num("body_drag", p.body_drag, kNonNegative, true, {"kg/m", "c_D: −c_D |v| v"});
  }, {"", "rotor drag, flapping and body drag (docs/design.md §11.4); absent = none"});
  a.Section("metrics", c.metrics, [](auto& s, MetricsWindow& w) {
    s.Num("start", w.start, kNonNegative, false, {"s", "the evaluation window's start"});
    NumOrInfinity(s, "end", w.end, kNonNegative, {"s", "its end; ~ = the end of the run"});
  }, false, {"", "the window the metrics are computed over"});
  a.Section("output", c.output, [](auto& s, OutputConfig& o) {
    s.Int("decimation", o.decimation, 1, 1000000, false, {"", "write every n-th control step to the time series"});
    // Written only when switched on: resolved.yaml of a CSV run stays what it was before the key.
    if (std::decay_t<decltype(s)>::kReading || o.format != TimeseriesFormat::kCsv)
      s.Enum("format", o.format, kTimeseriesFormats, false, {"", "the time series' file format (docs/outputs.md)"});
  }, false, {"", "the time series written"});
}

// ---- Composition: files, --controller, --set. ----

/// `over`'s keys replace `base`'s, recursing into mappings present in both.
void MergeInto(yaml::Node& base, const yaml::Node& over) {
  for (const auto& kv : over.entries()) {
    const std::string& k = kv.key.Scalar();
    yaml::Node* b = base.Find(k);
    if (kv.value.IsMap() && b && b->IsMap()) MergeInto(*b, kv.value);
    else base.Set(k, kv.value);
  }
}

/// If tree[key] is a string, replace it by the file it names (relative to `base_dir`); if it is a
/// mapping with `file:`, load that file and apply the mapping's other keys on top (their errors
/// name the scenario and their line). Returns a copy of the file's own tree (the nominal values),
/// or of the inline mapping when there is no file.
yaml::Node InlineFile(yaml::Node& tree, const std::string& key, const fs::path& base_dir,
                      const std::string& scenario_file, Provenance& prov) {
  const yaml::Node& n = std::as_const(tree)[key];
  if (!n.IsDefined()) return yaml::Node();
  yaml::Node keys_beside = yaml::Node::MakeMap();
  bool has_file_key = false;
  std::string name;
  if (n.IsScalar()) {
    name = n.Scalar();
  } else if (n.IsMap() && n["file"].IsDefined()) {
    const yaml::Node& f = n["file"];
    if (!f.IsScalar() || f.Scalar().empty())
      throw ConfigError(scenario_file, f.Line(), key + ".file", "expected a file name");
    name = f.Scalar();
    has_file_key = true;
    // (A key given twice beside it was refused when the scenario was parsed.)
    for (const auto& kv : n.entries())
      if (kv.key.Scalar() != "file") keys_beside.Set(kv.key.Scalar(), kv.value);
  } else {
    return n;
  }
  const fs::path file = (base_dir / name).lexically_normal();
  // Named by `--set KEY=FILE`: a file that cannot be read is that override's error; once read,
  // its values are the file's, blamed on its lines (and replace what earlier overrides set inside).
  const Provenance::Source named_by = prov.Origin(key);
  yaml::Node loaded = yaml::LoadFile(file.string(), named_by.is_override ? named_by.origin : scenario_file, key);
  if (!loaded.IsMap()) throw ConfigError(file.string(), 1, "", "expected a mapping of keys");
  if (named_by.is_override) {
    const auto at_or_below = [&key](const std::string& k) { return k == key || k.rfind(key + ".", 0) == 0; };
    for (auto it = prov.overrides.begin(); it != prov.overrides.end();)
      it = at_or_below(it->first) ? prov.overrides.erase(it) : std::next(it);
    for (auto it = prov.created.begin(); it != prov.created.end();)  // (created: section → its override's key)
      it = at_or_below(it->first) || at_or_below(it->second) ? prov.created.erase(it) : std::next(it);
    for (auto it = prov.files.begin(); it != prov.files.end();)
      it = it->first.rfind(key + ".", 0) == 0 ? prov.files.erase(it) : std::next(it);
  }
  const yaml::Node nominal = loaded;
  yaml::Node& inlined = tree.Set(key, std::move(loaded));
  prov.files[key] = file.string();
  if (has_file_key) {
    MergeInto(inlined, keys_beside);
    for (const auto& kv : keys_beside.entries()) prov.files[key + "." + kv.key.Scalar()] = scenario_file;
  }
  return nominal;
}

/// `controller.model: nominal`: the controller's mass and inertia from the nominal vehicle. Other
/// vehicle values must not differ from it (the model cannot represent them).
void ApplyNominalModel(ScenarioConfig& c, const yaml::Node& nominal_tree, const Provenance& prov) {
  VehicleConfig nominal;
  Reader r(nominal_tree, "vehicle", prov);
  VisitVehicle(r, nominal);
  r.Finish();
  const VehicleConfig& v = c.vehicle;
  std::vector<std::string> differ;
  auto check = [&](const char* key, bool same) {
    if (!same) differ.emplace_back(key);
  };
  check("arm_length", v.arm_length == nominal.arm_length);
  check("rotor_height", v.rotor_height == nominal.rotor_height);
  check("rotor_radius", v.rotor_radius == nominal.rotor_radius);
  check("air_density", v.air_density == nominal.air_density);
  check("thrust_coefficient", v.thrust_coefficient == nominal.thrust_coefficient);
  check("torque_coefficient", v.torque_coefficient == nominal.torque_coefficient);
  check("spin", v.spin == nominal.spin);
  check("command_to_speed_sq", v.command_to_speed_sq == nominal.command_to_speed_sq);
  check("command_min", v.command_min == nominal.command_min);
  check("command_max", v.command_max == nominal.command_max);
  check("motor_time_constant", v.motor_time_constant == nominal.motor_time_constant);
  check("gravity", v.gravity == nominal.gravity);
  if (!differ.empty()) {
    std::string list;
    for (const auto& d : differ) list += (list.empty() ? "vehicle." : ", vehicle.") + d;
    const std::string origin = prov.Origin("vehicle." + differ.front()).origin;
    throw ConfigError(origin, 0, "controller.model",
                      fmt::format("nominal covers the vehicle's mass and inertia only, but {} differ{} from the "
                                  "nominal vehicle; set controller.model.mass/inertia/thrust_scale instead",
                                  list, differ.size() == 1 ? "s" : ""));
  }
  c.controller.model.mass = nominal.mass;
  c.controller.model.inertia_diag = nominal.inertia_diag;
  c.controller.model.thrust_scale.reset();
}

/// LoadOptions::search_dirs: the scenario's folder and its parent, then `dirs`.
std::string FindControllerFile(const std::string& name, const fs::path& scenario_dir, const std::vector<std::string>& dirs) {
  if (name.find('/') != std::string::npos || (name.size() > 5 && name.substr(name.size() - 5) == ".yaml")) return name;
  // A scenario given by a bare file name has an empty folder: the current one.
  const fs::path folder = (scenario_dir.empty() ? fs::current_path() : fs::absolute(scenario_dir)).lexically_normal();
  std::vector<fs::path> roots = {folder, folder.parent_path()};
  for (const auto& d : dirs) roots.push_back(d);
  std::set<std::string> available;
  for (const auto& r : roots) {
    const fs::path f = r / "configs" / "controllers" / (name + ".yaml");
    if (fs::exists(f)) return f.lexically_normal().string();
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(r / "configs" / "controllers", ec))
      if (e.path().extension() == ".yaml") available.insert(e.path().stem().string());
  }
  std::string names, searched;
  for (const auto& a : available) names += (names.empty() ? "" : ", ") + a;
  for (const auto& r : roots) searched += (searched.empty() ? "" : ", ") + Printable(r.string());
  throw ConfigError("--controller " + Printable(name), 0, "",
                    fmt::format("no configs/controllers/{}.yaml in {} (the scenario's folder and its parent, then the "
                                "search directories); available: {}",
                                Printable(name), searched, names.empty() ? "none" : names));
}

/// Apply one --set KEY=VALUE. Every error names the override as given, "--set KEY=VALUE", with
/// its whole dotted key.
void ApplyOverride(yaml::Node& root, const std::string& spec, Provenance& prov) {
  const std::string origin = "--set " + Printable(spec);
  if (const std::string why = Utf8Problem(spec); !why.empty()) throw ConfigError(origin, 0, "", why);
  const auto eq = spec.find('=');
  if (eq == std::string::npos) throw ConfigError(origin, 0, "", "expected KEY=VALUE (e.g. --set vehicle.mass=0.07)");
  const std::string key = spec.substr(0, eq);
  const std::string value = spec.substr(eq + 1);
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  for (const auto& part : parts) {
    bool ok = !part.empty();
    for (const char ch : part) ok = ok && (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_');
    if (!ok)
      throw ConfigError(origin, 0, key, "expected a dotted key: names of letters, digits and _ joined by '.' "
                                        "(e.g. controller.lqr.max_error.z)");
  }
  if (value.find_first_not_of(" \t") == std::string::npos)
    throw ConfigError(origin, 0, key, "expected a value after '=' (null or ~ for none)");
  yaml::Node parsed = yaml::ParseDocument(value, origin, key);
  yaml::Node* section = &root;
  std::string path;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    path = Join(path, parts[i]);
    yaml::Node* child = section->Find(parts[i]);
    if (!child || child->IsNull()) {
      child = &section->Set(parts[i], yaml::Node::MakeMap());
      if (!prov.created.count(path)) prov.created[path] = key;
    } else if (!child->IsMap()) {
      throw ConfigError(origin, 0, key, fmt::format("{} is not a section (it holds {})", path,
                                                    child->IsSequence() ? "a list" : "a value"));
    }
    section = child;
  }
  section->Set(parts.back(), std::move(parsed));
  prov.overrides[key] = origin;
}

}  // namespace

/// Makes a Scenario of the parts ResolveScenario validated and built.
struct ScenarioBuilder {
  static Scenario Make(ScenarioConfig config, FlownReference reference, ControllerMaker controller) {
    return Scenario(std::move(config), std::move(reference), std::move(controller));
  }
};

namespace {

/// The scenario tree with its vehicle and controller files inlined (before --set overrides).
struct ComposedScenario {
  yaml::Node root;
  Provenance prov;
  yaml::Node nominal_vehicle;  // the vehicle as its file (or the inline mapping) wrote it
};

ComposedScenario ComposeScenario(const std::string& path, const LoadOptions& options) {
  Provenance prov;
  prov.files[""] = path;
  yaml::Node root = yaml::LoadFile(path);
  if (!root.IsMap()) throw ConfigError(path, 1, "", "expected a mapping of keys");
  const fs::path base = fs::path(path).parent_path();
  yaml::Node nominal_vehicle = InlineFile(root, "vehicle", base, path, prov);
  InlineFile(root, "estimator", base, path, prov);
  if (!options.controller.empty()) {
    if (const std::string why = Utf8Problem(options.controller); !why.empty())
      throw ConfigError("--controller " + Printable(options.controller), 0, "", why);
    const std::string file = FindControllerFile(options.controller, base, options.search_dirs);
    yaml::Node loaded = yaml::LoadFile(file, "--controller " + options.controller, "");
    if (!loaded.IsMap()) throw ConfigError(file, 1, "", "expected a mapping of keys");
    root.Set("controller", std::move(loaded));
    prov.files["controller"] = file;
  } else {
    InlineFile(root, "controller", base, path, prov);
  }
  return {std::move(root), std::move(prov), std::move(nominal_vehicle)};
}

/// What identifies the configured reference (without a take-off segment) and the grid it is
/// checked and sampled on: the duration, control period and gravity, and the reference section.
std::string FlightKey(const ScenarioConfig& c) {
  std::string key = fmt::format("{} {} {}\n", c.sim.duration, c.sim.ts, BuildPlant(c).gravity);
  ReferenceConfig rc = c.reference;
  Writer w(key);
  VisitReference(w, rc);
  return key;
}

/// What a take-off segment adds to FlightKey: its duration and the ground start it rises from
/// (which depends on the plant's weight and the ground).
std::string TakeoffKey(const ScenarioConfig& c, const Vector3d& start_I) {
  return fmt::format("takeoff {} from {} {} {}\n", c.takeoff->duration, start_I.x(), start_I.y(), start_I.z());
}

/// BuildFlownReference with each part (the configured reference under its FlightKey, then the
/// take-off rising to it under the flown key) obtained through share(key, make): make() builds it,
/// and a cache may return what it built before under the same key.
template <typename Share>
FlownReference AssembleFlownReference(const ScenarioConfig& c, const Share& share) {
  std::string key = FlightKey(c);
  std::shared_ptr<const Reference> flight =
      share(key, [&c] { return std::shared_ptr<const Reference>(BuildReference(c.reference)); });
  if (!c.takeoff) return {std::move(flight), std::move(key)};
  const Vector3d start = GroundStartPosition(c, BuildPlant(c), *flight);
  key += TakeoffKey(c, start);
  std::shared_ptr<const Reference> takeoff = share(key, [&] {
    return std::shared_ptr<const Reference>(std::make_shared<const TakeoffReference>(flight, start, c.takeoff->duration));
  });
  return {std::move(takeoff), std::move(key)};
}

std::shared_ptr<const ThrustSamples> SampleNow(const ScenarioConfig& c, const Reference& ref, const VehicleParams& plant) {
  return std::make_shared<const ThrustSamples>(SampleSpecificThrust(ref, c.sim.duration, plant.gravity, c.sim.ts));
}

/// The bytes of a reference's thrust-feasibility samples: SampleNow's, t and ‖g e3 − a‖ at
/// floor(duration / ts) + 2 instants (SampleSpecificThrust), known before sampling.
std::size_t ThrustSampleBytes(const ScenarioConfig& c) {
  const auto instants = static_cast<std::size_t>(std::floor(c.sim.duration / c.sim.ts)) + 2;
  return 2 * instants * sizeof(double);
}

/// Where a load's reference and its thrust-feasibility samples come from: built now
/// (LoadScenario), or shared through a sweep's cache (ScenarioLoader).
struct ReferenceSource {
  std::function<FlownReference(const ScenarioConfig&)> build;
  std::function<std::shared_ptr<const ThrustSamples>(const ScenarioConfig&, const FlownReference&, const VehicleParams& plant)>
      thrust;
};

ReferenceSource BuildAfresh() {
  return {BuildFlownReference, [](const ScenarioConfig& c, const FlownReference& f, const VehicleParams& plant) {
            return SampleNow(c, *f.reference, plant);
          }};
}

/// Overrides, reading, validation: everything after composition.
Scenario ResolveScenario(const std::string& path, yaml::Node tree, Provenance prov, const yaml::Node& nominal_vehicle,
                         const LoadOptions& options, const ReferenceSource& source,
                         std::optional<std::string> source_file = std::nullopt) {
  const fs::path base = fs::path(path).parent_path();
  yaml::Node nominal = nominal_vehicle;
  for (const auto& spec : options.overrides) {
    ApplyOverride(tree, spec, prov);
    // `--set vehicle=FILE`, `--set controller=FILE` and `--set estimator=FILE` name a file like
    // the scenario's own keys do (at once, so that later `--set KEY.x=...` change it); a vehicle
    // file named so is then the nominal vehicle too (controller.model: nominal).
    for (const char* key : {"vehicle", "controller", "estimator"}) {
      const yaml::Node& n = std::as_const(tree)[key];
      if (!n.IsScalar() && !(n.IsMap() && n["file"].IsDefined())) continue;
      yaml::Node loaded = InlineFile(tree, key, base, path, prov);
      if (std::string_view(key) == "vehicle") nominal = std::move(loaded);
    }
  }
  const yaml::Node& root = tree;

  ScenarioConfig c;
  c.source_file = source_file ? *source_file : path;
  Reader reader(root, "", prov);
  VisitScenario(reader, c);
  reader.Finish();
  if (c.name.empty()) c.name = fs::path(path).stem().string();
  if (c.controller.model.nominal) ApplyNominalModel(c, nominal, prov);
  if (c.controller.name.empty()) {
    const auto it = prov.files.find("controller");
    c.controller.name = it != prov.files.end() ? fs::path(it->second).stem().string() : c.controller.type;
  }
  // Names become output directories (runs/<scenario>-<controller>/).
  if (const std::string why = PathNameProblem(c.name); !why.empty())
    reader.Fail("name", root["name"], root["name"].IsDefined() ? why : "the file name's stem " + why);
  if (const std::string why = PathNameProblem(c.controller.name); !why.empty())
    reader.Fail("controller.name", root["controller"]["name"], why);
  if (c.vehicle.command_min >= c.vehicle.command_max)
    reader.FailRelation({"vehicle.command_max", "vehicle.command_min"}, root["vehicle"]["command_max"],
                        fmt::format("vehicle.command_max ({}) must exceed vehicle.command_min ({})", c.vehicle.command_max,
                                    c.vehicle.command_min));
  // Relations between sensor values: each value alone is in range, together they must make sense.
  if (!(c.sim.sensors.sonar.min_range < c.sim.sensors.sonar.max_range))
    reader.FailRelation({"estimator.sonar.min_range", "estimator.sonar.max_range"}, root["estimator"]["sonar"]["min_range"],
                        fmt::format("estimator.sonar.min_range ({} m) must be below estimator.sonar.max_range ({} m)",
                                    c.sim.sensors.sonar.min_range, c.sim.sensors.sonar.max_range));
  if (c.metrics.end < c.metrics.start)
    reader.FailRelation({"metrics.end", "metrics.start"}, root["metrics"]["end"],
                        fmt::format("metrics.end ({} s) must not be before metrics.start ({} s)", c.metrics.end,
                                    c.metrics.start));
  if (c.metrics.start > c.sim.duration)
    reader.FailRelation({"metrics.start", "duration"}, root["metrics"]["start"],
                        fmt::format("metrics.start ({} s) is after the end of the run (duration {} s)", c.metrics.start,
                                    c.sim.duration));
  // The engine steps whole control periods: a duration between two of them is ambiguous.
  const double periods = c.sim.duration / c.sim.ts;
  if (std::round(periods) > kMaxControlPeriods)
    reader.FailRelation({"duration", "control_period"}, root["duration"],
                        fmt::format("duration {} s is {:.6g} control periods of {} s; at most {:g} fit one run",
                                    c.sim.duration, periods, c.sim.ts, kMaxControlPeriods));
  if (std::abs(periods - std::round(periods)) > 1e-9 * std::max(1.0, periods) || std::round(periods) < 1.0)
    reader.FailRelation({"duration", "control_period"}, root["duration"],
                        fmt::format("duration must be a whole number (≥ 1) of control periods ({} s), got {} s = {} "
                                    "periods", c.sim.ts, c.sim.duration, periods));
  if (c.sim.estimator.type != EstimatorType::kTruth) {
    const SensorOptions& so = c.sim.sensor;
    if (so.delay_steps != 0 || so.position_noise > 0 || so.velocity_noise > 0 || so.attitude_noise > 0 ||
        so.rate_noise > 0)
      reader.FailRelation({"sensor", "estimator.type"}, root["sensor"],
                          "noise and delay of the sensor: section act on the true state only (estimator.type: "
                          "truth); with an estimator, configure its sensors under estimator:");
    // Sensors are sampled on the control grid: at most one reading per control period.
    const SensorSuiteParams& s = c.sim.sensors;
    const std::pair<const char*, double> rates[] = {
        {"gyro", s.gyro.rate}, {"accelerometer", s.accelerometer.rate}, {"sonar", s.sonar.rate},
        {"optical_flow", s.optical_flow.rate}, {"barometer", s.barometer.rate}, {"mocap", s.mocap.rate}};
    for (const auto& [name, sensor] : {std::pair<const char*, const InertialSensorParams*>{"gyro", &s.gyro},
                                       {"accelerometer", &s.accelerometer}}) {
      if (sensor->vibration.enabled() && !(sensor->vibration.frequency < 0.5 * sensor->rate))
        reader.FailRelation({fmt::format("estimator.{}.vibration.frequency", name), fmt::format("estimator.{}.rate", name)},
                            root["estimator"][name]["vibration"]["frequency"],
                            fmt::format("estimator.{}.vibration.frequency {} Hz is not below the sensor's Nyquist "
                                        "frequency {} Hz (give the band as sampled, folded)",
                                        name, sensor->vibration.frequency, 0.5 * sensor->rate));
    }
    for (const auto& [name, rate] : rates) {
      if (rate * c.sim.ts > 1.0 + 1e-9) {
        const yaml::Node& section = root["estimator"][name];
        reader.FailRelation({fmt::format("estimator.{}.rate", name), "control_period"},
                            section.IsDefined() ? section["rate"] : root["estimator"],
                            fmt::format("estimator.{}.rate {} Hz is above the control rate {} Hz (control_period {} s; "
                                        "sensors are read once per control period)",
                                        name, rate, 1.0 / c.sim.ts, c.sim.ts));
      }
    }
    if (c.sim.estimator.type == EstimatorType::kMocap && !s.mocap.enabled)
      reader.FailRelation({"estimator.mocap.enabled", "estimator.type"}, root["estimator"],
                          "estimator.type: mocap needs the motion-capture pose (estimator.mocap.enabled: true)");
  }
  // Build the reference now so bad waypoint data is reported as a configuration error, and
  // check that the vehicle can fly it: F = m ‖g e3 − a‖ within its rotor thrust range.
  if (c.ground) {
    if (!c.sim.bounds.ground_z)
      reader.FailRelation({"ground", "termination.ground_z"}, root["ground"],
                          "ground contact needs the plane: termination.ground_z is null");
  }
  if (c.initial_state.mode == InitialMode::kOnGround && !c.ground)
    reader.FailRelation({"initial_state.mode", "ground"}, root["initial_state"]["mode"],
                        "initial_state.mode: on_ground needs the `ground` section (contact)");
  if (c.takeoff && c.initial_state.mode != InitialMode::kOnGround)
    reader.FailRelation({"takeoff", "initial_state.mode"}, root["takeoff"],
                        "a take-off starts on the ground: set initial_state.mode: on_ground");
  FlownReference flown;
  try {
    flown = source.build(c);
  } catch (const std::invalid_argument& e) {
    reader.FailRelation({"reference"}, root["reference"], e.what());
  }
  if (c.plant_mismatch.motor_time_constant != 1.0 && c.vehicle.motor_time_constant == 0.0)
    reader.FailRelation({"plant_mismatch.motor_time_constant", "vehicle.motor_time_constant"},
                        root["plant_mismatch"]["motor_time_constant"], "the vehicle has no motor lag (vehicle.motor_time_constant: 0, the static map): a factor cannot "
                "give the plant one; set vehicle.motor_time_constant instead");
  if (c.wind) {
    const WindConfig& w = *c.wind;
    if (w.dryden && !w.dryden->wind_speed_20ft && !(w.dryden->sigma && w.dryden->length_scale))
      reader.FailRelation({"wind.dryden"}, root["wind"]["dryden"],
                          "give wind_speed_20ft (the MIL-F-8785C low-altitude intensities and scale lengths) or "
                          "both sigma and length_scale");
    if (w.mean_I != Vector3d::Zero() && c.sim.disturbance.wind_I != Vector3d::Zero())
      reader.FailRelation({"wind.mean", "disturbance.wind"}, root["wind"]["mean"],
                          "wind.mean and disturbance.wind are both set: give the constant wind once");
  }
  // Wind acts only through the air-relative velocity; a wind nothing feels is a mistake.
  const bool has_wind = c.wind || c.sim.disturbance.wind_I != Vector3d::Zero();
  const auto& aero = c.sim.aerodynamics;
  const bool wind_coupled = c.sim.disturbance.drag_coefficient > 0.0 ||
                            (aero && (aero->rotor_drag > 0.0 || aero->inflow_drag > 0.0 || aero->flapping > 0.0 ||
                                      aero->body_drag > 0.0));
  if (has_wind && !wind_coupled) {
    const char* key = c.wind ? "wind" : "disturbance.wind";
    reader.FailRelation({key, "disturbance.drag_coefficient", "aerodynamics"},
                        c.wind ? root["wind"] : root["disturbance"]["wind"], "nothing couples the wind to the vehicle: set disturbance.drag_coefficient > 0 (linear body drag) "
                "or switch on aerodynamics");
  }
  const VehicleParams vehicle = BuildVehicle(c.vehicle);
  if (Eigen::FullPivLU<Matrix4d>(AllocationMatrix(vehicle)).rank() < 4)
    reader.FailRelation({"vehicle"}, root["vehicle"],
                        "rotor geometry and spin directions cannot produce independent thrust, roll, pitch and yaw "
                        "(singular allocation matrix)");
  const VehicleParams plant = BuildPlant(c);
  const VehicleParams model = BuildControllerModel(vehicle, c.controller.model);
  if (Eigen::FullPivLU<Matrix4d>(AllocationMatrix(model)).rank() < 4)
    reader.FailRelation({"controller.model", "vehicle"}, root["controller"],
                        "the controller's vehicle model has a singular allocation matrix");
  // Design the controller now, as the run will: a design that fails (an LQR whose CARE has no
  // stabilising solution for these weights and this model) is a configuration error, reported by
  // `validate` and as config_error in sweeps. One hover CARE solve, microseconds.
  ControllerMaker controller;
  try {
    controller = DesignController(c.controller, ControllerContext{model, c.sim.ts});
  } catch (const std::invalid_argument& e) {
    // Blame the one override that can have caused it, if there is one; else the section.
    std::vector<std::string> suspects;
    for (const auto& [key, spec] : prov.overrides)
      if (key == "controller" || key == "vehicle" || key.rfind("controller.", 0) == 0 || key.rfind("vehicle.", 0) == 0)
        suspects.push_back(key);
    std::string what = e.what();
    if (what.rfind("tgelqr: ", 0) == 0) what = what.substr(8);
    if (suspects.size() == 1)
      throw ConfigError(prov.overrides.at(suspects.front()), 0, suspects.front(),
                        fmt::format("the controller cannot be designed with this override: {}", what));
    // A plugin's create() said why in its own words; a built-in design depends on these keys.
    const std::string depends = c.controller.type == "plugin" ? std::string()
                                                              : " (it depends on controller.lqr, controller.integral, "
                                                                "controller.model and the vehicle's mass, inertia and "
                                                                "gravity)";
    reader.Fail("controller", root["controller"],
                fmt::format("the controller cannot be designed from this configuration: {}{}{}", what, depends,
                            prov.OverridesBelow("controller") + prov.OverridesBelow("vehicle")));
  }
  const double thrust_per_cmd = 4.0 * plant.thrust_coefficient * plant.command_to_speed_sq;
  const ThrustCheck check = CheckThrustLimits(*source.thrust(c, flown, plant), *flown.reference, plant.mass,
                                              thrust_per_cmd * plant.command_min, thrust_per_cmd * plant.command_max);
  if (!check.ok)
    reader.FailRelation({"reference", "vehicle", "plant_mismatch"}, root["reference"],
                        "the vehicle cannot fly this reference: " + check.message);
  return ScenarioBuilder::Make(std::move(c), std::move(flown), std::move(controller));
}

}  // namespace

Scenario LoadScenario(const std::string& path, const LoadOptions& options) {
  ComposedScenario composed = ComposeScenario(path, options);
  return ResolveScenario(path, composed.root, std::move(composed.prov), composed.nominal_vehicle, options, BuildAfresh());
}

ScenarioConfig LoadScenarioConfig(const std::string& path, const LoadOptions& options) {
  return LoadScenario(path, options).config();
}

struct ScenarioLoader::Cache {
  explicit Cache(std::size_t budget_bytes) : budget(budget_bytes) {}
  const std::size_t budget;  // the most `bytes` may reach
  std::mutex mutex;
  std::map<std::string, ComposedScenario> composed;  // by path, --controller, search dirs
  // By FlightKey (the configured references) and FlownReference::key (the take-offs rising to
  // them, which share the flight): each built once, and kept only while the budget can take its
  // thrust samples too. The references are not counted in `bytes` (a few hundred bytes each; a
  // waypoint plan ~400 a segment), so tying them to their samples is what bounds their number.
  std::map<std::string, std::shared_ptr<const Reference>> references;
  std::map<std::string, std::shared_ptr<const ThrustSamples>> thrust;  // by FlownReference::key
  // ReferenceSamplesFor: by FlownReference::key and the logged attitude mode, and how often each
  // was asked for.
  std::map<std::string, std::shared_ptr<const ReferenceSamples>> flight_samples;
  std::map<std::string, int> flight_requests;
  std::size_t bytes = 0;  // thrust and flight samples held

  // The cached reference under `key`, or make() built, and cached if the budget can still take
  // `sample_bytes`, the thrust samples of the load that asks for it.
  template <typename Make>
  std::shared_ptr<const Reference> SharedReference(const std::string& key, std::size_t sample_bytes, const Make& make) {
    {
      const std::lock_guard<std::mutex> lock(mutex);
      if (const auto it = references.find(key); it != references.end()) return it->second;
    }
    std::shared_ptr<const Reference> built = make();  // outside the lock: a waypoint plan is a QP
    const std::lock_guard<std::mutex> lock(mutex);
    if (bytes + sample_bytes > budget) return built;
    return references.emplace(key, std::move(built)).first->second;
  }
};

ScenarioLoader::ScenarioLoader(std::size_t budget_bytes) : cache_(std::make_shared<Cache>(budget_bytes)) {}

Scenario ScenarioLoader::Load(const std::string& path, const LoadOptions& options) const {
  std::string key = path + '\n' + options.controller;
  for (const auto& d : options.search_dirs) key += '\n' + d;
  yaml::Node root, nominal_vehicle;
  Provenance prov;
  {
    const std::lock_guard<std::mutex> lock(cache_->mutex);
    auto it = cache_->composed.find(key);
    if (it == cache_->composed.end()) it = cache_->composed.emplace(key, ComposeScenario(path, options)).first;
    // A copy, marks included (so a rejected configuration is reported as LoadScenario
    // reports it): the overrides change it (and copy only the path to what they change).
    root = it->second.root;
    prov = it->second.prov;
    nominal_vehicle = it->second.nominal_vehicle;
  }
  Cache& cache = *cache_;
  ReferenceSource shared;
  shared.build = [&cache](const ScenarioConfig& c) {
    const std::size_t sample_bytes = ThrustSampleBytes(c);
    return AssembleFlownReference(c, [&cache, sample_bytes](const std::string& reference_key, const auto& make) {
      return cache.SharedReference(reference_key, sample_bytes, make);
    });
  };
  shared.thrust = [&cache](const ScenarioConfig& c, const FlownReference& flown, const VehicleParams& plant) {
    {
      const std::lock_guard<std::mutex> lock(cache.mutex);
      if (const auto it = cache.thrust.find(flown.key); it != cache.thrust.end()) return it->second;
    }
    std::shared_ptr<const ThrustSamples> sampled = SampleNow(c, *flown.reference, plant);
    const std::size_t size = ThrustSampleBytes(c);
    const std::lock_guard<std::mutex> lock(cache.mutex);
    if (cache.bytes + size > cache.budget) return sampled;
    const auto [it, inserted] = cache.thrust.emplace(flown.key, std::move(sampled));
    if (inserted) cache.bytes += size;
    return it->second;
  };
  return ResolveScenario(path, std::move(root), std::move(prov), nominal_vehicle, options, shared);
}

std::shared_ptr<const ReferenceSamples> ScenarioLoader::ReferenceSamplesFor(const Scenario& scenario) const {
  const ScenarioConfig& c = scenario.config();
  const std::string key =
      scenario.reference_key() + (c.sim.reference_attitude == AttitudeMode::kHeading ? "heading" : "minimum_tilt");
  const long n = std::llround(c.sim.duration / c.sim.ts);
  const std::size_t bytes = static_cast<std::size_t>(n + 1) * sizeof(FlatReference);
  {
    const std::lock_guard<std::mutex> lock(cache_->mutex);
    if (const auto it = cache_->flight_samples.find(key); it != cache_->flight_samples.end()) return it->second;
    // Once the budget cannot take them, nothing more is counted either (the counts are keys too).
    if (cache_->bytes + bytes > cache_->budget) return nullptr;
    // The first run of a reference flies without: a reference no other run shares is not worth
    // sampling ahead (that costs what evaluating it in flight costs, plus the memory).
    if (++cache_->flight_requests[key] < 2) return nullptr;
  }
  auto sampled = std::make_shared<const ReferenceSamples>(scenario.reference(), c.sim.ts, n, scenario.plant().gravity,
                                                          c.sim.reference_attitude);
  const std::lock_guard<std::mutex> lock(cache_->mutex);
  // Checked again: other threads may have filled the budget meanwhile. This run flies with its samples.
  if (cache_->bytes + sampled->bytes() > cache_->budget) return sampled;
  const auto [it, inserted] = cache_->flight_samples.emplace(key, std::move(sampled));
  if (inserted) cache_->bytes += it->second->bytes();
  return it->second;
}

std::string PathNameProblem(const std::string& name) {
  if (name.empty()) return "must not be empty (it names the output directory)";
  if (name.find('/') != std::string::npos) return fmt::format("'{}' must not contain '/' (it names one output directory)", name);
  if (name.find("..") != std::string::npos) return fmt::format("'{}' must not contain '..' (it names one output directory)", name);
  if (name == ".") return "'.' is the directory itself, not a name for one";
  if (name.size() > kMaxNameBytes)
    return fmt::format("is {} bytes long, at most {} (runs/<scenario>-<controller>/ and sweeps/<name>-shard-K-of-N/ "
                       "must fit a file name's 255 bytes)",
                       name.size(), kMaxNameBytes);
  for (const char ch : name) {
    const auto u = static_cast<unsigned char>(ch);
    if (u < 0x20 || u == 0x7f)
      return fmt::format("must not contain control characters (byte 0x{:02X}; it names an output directory)", u);
  }
  return "";
}

namespace {

/// Markdown text, for a table cell: pipes and angle brackets escaped.
std::string Cell(const std::string& s) {
  std::string out;
  for (const char ch : s) {
    if (ch == '|') out += "\\|";
    else if (ch == '<') out += "&lt;";  // not an HTML tag (runs/<name>/, <mambosim/plugin.h>)
    else if (ch == '>') out += "&gt;";
    else out += ch;
  }
  return out;
}

/// One table of `rows` (keys shown relative to `prefix`, which ends in '.').
std::string KeyTable(const std::vector<Documenter::Row>& rows, const std::string& prefix) {
  std::string out = "| key | kind | default | allowed | unit | meaning |\n|---|---|---|---|---|---|\n";
  for (const Documenter::Row& r : rows) {
    const std::string key = r.key.substr(prefix.size());
    if (r.section) {
      out += fmt::format("| `{}` | section | {} | | | {} |\n", key, r.default_value.empty() ? "optional" : "required",
                         Cell(r.doc));
      continue;
    }
    const std::string shown =
        r.default_value == "required" ? "required" : (r.default_value.empty() ? "" : "`" + r.default_value + "`");
    out += fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", key, Cell(r.kind), Cell(shown), Cell(r.allowed),
                       Cell(r.unit), Cell(r.doc));
  }
  return out;
}

/// `s` as a sentence: its first letter upper case (ASCII), a full stop after it.
std::string Sentence(std::string s) {
  if (!s.empty() && s[0] >= 'a' && s[0] <= 'z') s[0] = static_cast<char>(s[0] - 'a' + 'A');
  return Cell(s) + ".";
}

bool Below(const std::string& key, const std::string& section) { return key.rfind(section + ".", 0) == 0; }

/// The rows of `rows` below `section` (dotted), in order.
std::vector<Documenter::Row> RowsBelow(const std::vector<Documenter::Row>& rows, const std::string& section) {
  std::vector<Documenter::Row> out;
  for (const auto& r : rows)
    if (Below(r.key, section)) out.push_back(r);
  return out;
}

const std::map<std::string, std::string> kReferenceDocs = {
    {"hover", "a fixed point and heading"},
    {"step", "hover at `position`, then the step added at `step_time`"},
    {"lemniscate", "the paper's benchmark figure eight"},
    {"circle", "a horizontal circle with a constant yaw rate"},
    {"waypoints", "minimum-snap polynomials through waypoints, minimum-jerk yaw (below)"}};

}  // namespace

std::string ConfigurationReference() {
  using Row = Documenter::Row;
  std::vector<Row> rows;
  ScenarioConfig defaults;
  {
    Documenter d(rows, "");
    VisitScenario(d, defaults);
  }
  std::string out =
      "<!-- Generated from the schema (ConfigurationReference, lib/mambosim/scenario/config.cpp): every key's\n"
      "     kind, default, bounds, unit and meaning as the reader declares them. MAMBOSIM_WRITE_DOCS=1\n"
      "     build/release/tests/test_configuration_docs rewrites this part, and that test fails when it and\n"
      "     the schema differ. Do not edit it by hand. -->\n\n"
      "## Every key\n\n"
      "Each table lists one section's keys in the order `resolved.yaml` writes them: the kind of value, the\n"
      "default (*required*: none, the key must be given), the values allowed, the unit (`unit`: the\n"
      "sensor's own, rad/s for the gyroscope, m/s² for the accelerometer) and the meaning. Keys of nested\n"
      "sections are dotted (`gust.length` is `wind: {gust: {length: ...}}`); `~` is YAML's null.\n\n";
  // The top level's own keys, then each section.
  std::vector<Row> top;
  for (const Row& r : rows)
    if (r.key.find('.') == std::string::npos && !r.section) top.push_back(r);
  out += "### Top level\n\n" + KeyTable(top, "") + "\n";
  for (const Row& section : rows) {
    if (!section.section || section.key.find('.') != std::string::npos) continue;
    out += fmt::format("### `{}`\n\n{}{}\n\n", section.key, section.default_value.empty() ? "Optional: " : "Required: ",
                       Cell(section.doc) + ".");
    std::vector<Row> below = RowsBelow(rows, section.key);
    if (section.key == "reference") {
      // The keys depend on `type`: one table per reference type.
      std::vector<Row> type;
      for (const Row& r : below)
        if (r.key == "reference.type") type.push_back(r);
      out += KeyTable(type, "reference.") + "\n";
      for (const auto& [name, value] : kReferenceTypes) {
        std::vector<Row> typed;
        ReferenceConfig rc;
        rc.type = value;
        Documenter d(typed, "reference");
        VisitReference(d, rc);
        typed.erase(typed.begin());  // `type` itself
        out += fmt::format("#### `type: {}`\n\n{}\n\n", name, Sentence(kReferenceDocs.at(name))) +
               KeyTable(typed, "reference.") + "\n";
      }
      continue;
    }
    if (section.key == "controller") {
      // The common keys, then each registered type's own (control/registry.h).
      const auto common = [](const std::string& key) {
        return key == "controller.type" || key == "controller.name" || key == "controller.model" ||
               Below(key, "controller.model") || key == "controller.timeout";
      };
      std::vector<Row> shared;
      for (const Row& r : below)
        if (common(r.key)) shared.push_back(r);
      out += KeyTable(shared, "controller.") + "\n";
      for (const std::string& type : RegisteredControllerTypes()) {
        std::vector<Row> typed;
        ControllerConfig cc;
        cc.type = type;
        Documenter d(typed, "controller");
        VisitController(d, cc);
        std::vector<Row> own;
        for (const Row& r : typed)
          if (!common(r.key)) own.push_back(r);
        out += fmt::format("#### `type: {}`\n\n{}\n\n", type, Sentence(FindRegisteredController(type)->doc)) +
               (own.empty() ? std::string("No keys of its own.\n") : KeyTable(own, "controller.")) + "\n";
      }
      continue;
    }
    out += KeyTable(below, section.key + ".") + "\n";
  }
  return out;
}

std::string ResolvedYaml(const ScenarioConfig& config) {
  ScenarioConfig c = config;
  std::string out = "# mambosim resolved configuration: `mambosim run` on this file reproduces the run.\n";
  Writer w(out);
  VisitScenario(w, c);
  return out;
}

VehicleParams BuildVehicle(const VehicleConfig& c) {
  VehicleParams v;
  v.mass = c.mass;
  v.inertia = c.inertia_diag.asDiagonal();
  const double xy = c.arm_length * std::sqrt(0.5);
  // X layout, FRD: 1 front-left, 2 front-right, 3 rear-right, 4 rear-left (docs/design.md §2 table;
  // the table's "front-left" is +x, −y).
  v.rotor_position_B = {Vector3d(xy, -xy, c.rotor_height), Vector3d(xy, xy, c.rotor_height),
                        Vector3d(-xy, xy, c.rotor_height), Vector3d(-xy, -xy, c.rotor_height)};
  v.spin = c.spin;
  // Simulink asbQuadcopter: b = Ct ρ A r², k = Cq ρ A r³ with A = π r².
  const double area = M_PI * c.rotor_radius * c.rotor_radius;
  v.thrust_coefficient = c.thrust_coefficient * c.air_density * area * c.rotor_radius * c.rotor_radius;
  v.torque_coefficient = c.torque_coefficient * c.air_density * area * std::pow(c.rotor_radius, 3);
  v.command_to_speed_sq = c.command_to_speed_sq;
  v.command_min = c.command_min;
  v.command_max = c.command_max;
  v.motor_time_constant = c.motor_time_constant;
  v.gravity = c.gravity;
  return v;
}

WindParams BuildWind(const WindConfig& c) {
  WindParams w;
  w.mean_I = c.mean_I;
  w.airspeed_floor = c.airspeed_floor;
  w.gust = c.gust;
  if (c.dryden) {
    const DrydenConfig& d = *c.dryden;
    DrydenParams p = DrydenLowAltitude(d.wind_speed_20ft.value_or(0.0), d.height, d.seed);
    if (d.sigma) p.sigma = *d.sigma;
    if (d.length_scale) p.length_scale = *d.length_scale;
    w.dryden = p;
  }
  return w;
}

VehicleParams BuildPlant(const ScenarioConfig& c) { return ApplyMismatch(BuildVehicle(c.vehicle), c.plant_mismatch); }

VehicleParams BuildControllerModel(const VehicleParams& vehicle, const ModelOverride& o) {
  VehicleParams m = vehicle;
  if (o.mass) m.mass = *o.mass;
  if (o.inertia_diag) m.inertia = o.inertia_diag->asDiagonal();
  if (o.thrust_scale) {
    m.thrust_coefficient *= *o.thrust_scale;
    m.torque_coefficient *= *o.thrust_scale;
  }
  return m;
}

std::unique_ptr<Reference> BuildReference(const ReferenceConfig& c) {
  switch (c.type) {
    case ReferenceType::kHover: return std::make_unique<HoverReference>(c.position_I, c.yaw);
    case ReferenceType::kStep:
      return std::make_unique<StepReference>(c.position_I, c.yaw, c.step_I, c.step_yaw, c.step_time);
    case ReferenceType::kLemniscate: return std::make_unique<LemniscateReference>(c.lemniscate);
    case ReferenceType::kCircle: return std::make_unique<CircleReference>(c.circle);
    case ReferenceType::kWaypoints: return std::make_unique<WaypointReference>(c.waypoints);
  }
  throw std::invalid_argument("unknown reference type");
}

GroundParams BuildGround(const ScenarioConfig& c) {
  if (!c.ground) throw std::invalid_argument("BuildGround: no ground section");
  if (!c.sim.bounds.ground_z) throw std::invalid_argument("ground contact needs the plane: termination.ground_z is null");
  const GroundConfig& g = *c.ground;
  GroundParams p;
  p.z = *c.sim.bounds.ground_z;
  const double xy = c.vehicle.arm_length * std::sqrt(0.5);
  p.feet_B = {Vector3d(xy, -xy, g.foot_height), Vector3d(xy, xy, g.foot_height), Vector3d(-xy, xy, g.foot_height),
              Vector3d(-xy, -xy, g.foot_height)};
  p.stiffness = g.stiffness;
  p.damping = g.damping;
  p.friction = g.friction;
  p.slip_speed = g.slip_speed;
  p.crash_speed = g.crash_speed;
  p.ground_effect = g.ground_effect;
  p.rotor_radius = c.vehicle.rotor_radius;
  return p;
}

SimOptions BuildSimOptions(const ScenarioConfig& c) {
  SimOptions o = c.sim;
  if (c.wind) o.wind = BuildWind(*c.wind);
  if (c.ground) o.ground = BuildGround(c);
  return o;
}

Vector3d GroundStartPosition(const ScenarioConfig& c, const VehicleParams& plant, const Reference& flight) {
  const GroundParams g = BuildGround(c);
  const Vector3d p0 = flight.Evaluate(0.0).p_I;
  const double foot_height = g.feet_B[0].z();
  return Vector3d(p0.x(), p0.y(), g.z - foot_height + RestingPenetration(g, plant.mass * plant.gravity));
}

FlownReference BuildFlownReference(const ScenarioConfig& c) {
  return AssembleFlownReference(c, [](const std::string&, const auto& make) { return make(); });
}

std::shared_ptr<const Reference> BuildScenarioReference(const ScenarioConfig& c) { return BuildFlownReference(c).reference; }

ControllerMaker DesignController(const ControllerConfig& c, const ControllerContext& context) {
  const ControllerRegistration* r = FindRegisteredController(c.type);
  if (!r) throw std::invalid_argument(UnknownControllerMessage(c.type));
  return r->design(c.params, context);
}

std::unique_ptr<Controller> BuildController(const ControllerConfig& c, const ControllerContext& context) {
  return DesignController(c, context)();
}

State BuildInitialState(const ScenarioConfig& c, const VehicleParams& plant, const Reference& ref) {
  const InitialStateConfig& ic = c.initial_state;
  State x;
  if (ic.mode == InitialMode::kOnReference) {
    x = InitialStateOnReference(plant, ref, 0.0, c.sim.reference_attitude);
  } else if (ic.mode == InitialMode::kOnGround) {
    const FlatOutput f = ref.Evaluate(0.0);
    x.p_I = c.takeoff ? f.p_I : GroundStartPosition(c, plant, ref);
    x.q_IB = QuaternionFromEulerZyx(0.0, 0.0, f.yaw);
    x.rotor_speed = RotorSpeedFromCommand(plant, Vector4d::Constant(plant.command_min));
  } else {
    const FlatOutput f = ref.Evaluate(0.0);
    x.p_I = f.p_I;
    x.q_IB = QuaternionFromEulerZyx(0.0, 0.0, f.yaw);
    x.rotor_speed.setConstant(Hover(plant).rotor_speed);
  }
  x.p_I += ic.position_offset;
  x.v_I += ic.velocity_offset;
  x.q_IB = (x.q_IB * QuaternionFromEulerZyx(ic.attitude_offset.x(), ic.attitude_offset.y(), ic.attitude_offset.z())).normalized();
  x.w_B += ic.rate_offset;
  return x;
}

namespace {

/// `text` without the "FILE:LINE: KEY: " that ConfigError put before the message.
std::string ErrorMessage(const ConfigError& e) {
  std::string prefix = e.file() + (e.line() > 0 ? ":" + std::to_string(e.line()) : "") + ": ";
  if (!e.key().empty()) prefix += e.key() + ": ";
  const std::string what = e.what();
  return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
}

/// LoadScenario's validation and build for a configuration made in code: the configuration as
/// resolved.yaml writes it (all of it: loading resolved.yaml reproduces a run bit for bit), read
/// back through the one reader, validated and built like a file. Errors name the key path.
Scenario ResolveInCode(const ScenarioConfig& config) {
  const std::string origin = "configuration '" + Printable(config.name) + "' (built in code)";
  if (config.sim.wind || config.sim.ground)
    throw ConfigError(origin, 0, config.sim.wind ? "sim.wind" : "sim.ground",
                      config.sim.wind ? "is built from the wind section: set config.wind instead"
                                      : "is built from the ground section: set config.ground instead");
  try {
    Provenance prov;
    prov.files[""] = origin;
    Scenario scenario = ResolveScenario(origin, yaml::ParseDocument(ResolvedYaml(config), origin), std::move(prov),
                                        yaml::Node(), LoadOptions{}, BuildAfresh(), config.source_file);
    return scenario;
  } catch (const ConfigError& e) {
    if (e.file() != origin) throw;
    throw ConfigError(origin, 0, e.key(), ErrorMessage(e));
  }
}

}  // namespace

Scenario::Scenario(const ScenarioConfig& config) : Scenario(ResolveInCode(config)) {}

Scenario::Scenario(ScenarioConfig config, FlownReference reference, ControllerMaker controller)
    : config_(std::move(config)),
      sim_(BuildSimOptions(config_)),
      plant_(BuildPlant(config_)),
      model_(BuildControllerModel(BuildVehicle(config_.vehicle), config_.controller.model)),
      reference_(std::move(reference)),
      controller_(std::move(controller)) {
  if (!reference_.reference) throw std::invalid_argument("Scenario: no reference");
  if (!controller_) throw std::invalid_argument("Scenario: no controller design");
  initial_state_ = BuildInitialState(config_, plant_, *reference_.reference);
}

std::unique_ptr<Controller> Scenario::MakeController() const {
  std::unique_ptr<Controller> controller = controller_();
  if (!controller) throw std::invalid_argument("controller type '" + config_.controller.type + "': its factory made none");
  if (config_.controller.timeout) return WithStepTimeout(std::move(controller), *config_.controller.timeout);
  return controller;
}

}  // namespace mambosim
