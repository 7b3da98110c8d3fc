#pragma once
/// Internal to lib/mambosim/scenario: the scenario schema's archives over the YAML tree. Reader
/// (YAML → structs; every error a ConfigError blamed on the file line or the --set that set the
/// value, through Provenance), Writer (structs → resolved.yaml) and Documenter (the configuration
/// reference's rows). The visit functions (schema.cpp) call them once per key.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include <mambosim/control/registry.h>
#include <mambosim/io/config_error.h>
#include <mambosim/io/bounds_text.h>
#include <mambosim/io/number_format.h>
#include <mambosim/io/text_file.h>
#include <mambosim/io/yaml.h>
#include <mambosim/schema/archive.h>

namespace mambosim::detail {
namespace fs = std::filesystem;

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kDeg = kRadiansPerDegree;

inline const Bounds kAny{};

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

inline std::string Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

/// Reads a YAML map into a struct, recording the keys it knows; Finish() rejects the rest.
class Reader final : public Archive {
 public:
  static constexpr bool kReading = true;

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
    if (const std::string why = RegularFileProblem(file.string()); !why.empty())
      Fail(Join(path_, key), n, fmt::format("cannot open '{}' (a file, relative to {}): {}", Printable(file.string()),
                                            src.is_override ? "the current directory" : Printable(src.origin), why));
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
  void OptionalNumber(const char* key, std::optional<double>& v, const Bounds& b, const Doc&) override { OptNum(key, v, b); }
  void OptionalVec3(const char* key, std::optional<Vector3d>& v, const Bounds& b, const Doc&) override {
    OptVec3(key, v, b);
  }
  void UInt64(const char* key, std::uint64_t& v, bool required, const Doc&) override { U64(key, v, required); }
  void Angle(const char* key, double& radians, const Bounds& b, bool required, const Doc&) override {
    Deg(key, radians, b, required);
  }
  void NumberList(const char* key, std::vector<double>& v, const Bounds& b, bool required, const Doc&) override {
    List(key, v, b, required, 1.0);
  }
  void AngleList(const char* key, std::vector<double>& radians, const Bounds& b, bool required, const Doc&) override {
    List(key, radians, b, required, kDeg);
  }
  bool Visits(const char* key, bool) override {
    MarkKnown(key);
    return Has(key);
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
  bool Applies(bool applies, const std::string& why_not) override {
    if (!applies)
      for (const auto& kv : node_.entries())
        if (std::find(known_.begin(), known_.end(), std::string_view(kv.key.Scalar())) == known_.end())
          Fail(Join(path_, kv.key.Scalar()), kv.key, why_not);
    return applies;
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
  void Vec3List(const char* key, std::vector<Vector3d>& v, bool required, const Doc&) override {
    const yaml::Node* found = Take(key, required);
    if (!found) return;
    const yaml::Node& n = *found;
    const auto p = At(key);
    if (!n.IsSequence()) Fail(p(), n, fmt::format("expected a list of [x, y, z] points, got {}", yaml::Show(n)));
    v.clear();
    for (std::size_t i = 0; i < n.size(); ++i) v.push_back(ParseVec3(n[i], Item(p, i), kAny, 1.0));
  }
  /// A value or null: absent keeps the default, null resets it, else `parse(node, key path)`.
  template <class T, class Parse>
  void OptionalValue(const char* key, std::optional<T>& v, Parse&& parse) {
    known_.emplace_back(key);
    const yaml::Node& n = node_[key];
    if (!n.IsDefined()) return;
    if (n.IsNull()) {
      v.reset();
      return;
    }
    v = parse(n, At(key));
  }
  /// A number or null.
  void OptNum(const char* key, std::optional<double>& v, const Bounds& b = kAny, const Doc& = {}) {
    OptionalValue(key, v, [this, &b](const yaml::Node& n, const auto& at) { return ParseNumber(n, at, b); });
  }
  /// An [x, y, z] or null.
  void OptVec3(const char* key, std::optional<Vector3d>& v, const Bounds& b = kAny, const Doc& = {}) {
    OptionalValue(key, v, [this, &b](const yaml::Node& n, const auto& at) { return ParseVec3(n, at, b, 1.0); });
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
    if (!yaml::ParseNumberText(n, v)) Fail(p(), n, fmt::format("expected {}, got {}", DescribeBounds(b), yaml::Show(n)));
    if (!b.Contains(v)) Fail(p(), n, fmt::format("expected {}, got {}", DescribeBounds(b), n.Scalar()));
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
/// expressions; docs/design.md §14).
class Writer final : public Archive {
 public:
  static constexpr bool kReading = false;
  /// The text each key of the default configuration is written with, by dotted key path.
  using Defaults = std::map<std::string, std::string, std::less<>>;
  /// Writes to `out`, leaving out what holds its default according to `defaults` (none: writes
  /// every key). With `record`, writes nothing but records each key's text there (the first kept).
  explicit Writer(std::string& out, const Defaults* defaults = nullptr, Defaults* record = nullptr)
      : out_(out), defaults_(defaults), record_(record) {}

  // ---- The Archive (mambosim/schema/archive.h) ----
  bool reading() const override { return false; }
  void Number(const char* key, double& v, const Bounds&, bool, const Doc& doc) override { Put(key, Fmt(v), doc); }
  void Integer(const char* key, int& v, int, int, bool, const Doc& doc) override {
    Put(key, fmt::format("{}", v), doc);
  }
  void Bool(const char* key, bool& v, bool, const Doc& doc) override { Put(key, v ? "true" : "false", doc); }
  void Vec3(const char* key, Vector3d& v, const Bounds&, bool, const Doc& doc) override {
    PutList(key, {v.x(), v.y(), v.z()}, 1.0, doc);
  }
  void String(const char* key, std::string& v, bool, const Doc& doc) override { Put(key, DoubleQuoted(v), doc); }
  void Choice(const char* key, std::size_t& index, const std::vector<const char*>& names, bool,
              const Doc& doc) override {
    if (index < names.size()) Put(key, names[index], doc);
  }
  void Path(const char* key, std::string& v, bool, const Doc& doc) override { Put(key, DoubleQuoted(v), doc); }
  void NumberMap(const char* key, std::map<std::string, double>& v, const Bounds&, bool, const Doc&) override {
    if (v.empty()) {
      Put(key, "{}");
      return;
    }
    Touch();
    Line(std::string(key) + ":");
    for (const auto& [k, x] : v) Line("  " + k + ": " + Fmt(x));
  }
  void OptionalNumber(const char* key, std::optional<double>& v, const Bounds& b, const Doc& doc) override {
    OptNum(key, v, b, doc);
  }
  void OptionalVec3(const char* key, std::optional<Vector3d>& v, const Bounds& b, const Doc& doc) override {
    OptVec3(key, v, b, doc);
  }
  void UInt64(const char* key, std::uint64_t& v, bool required, const Doc& doc) override { U64(key, v, required, doc); }
  void Angle(const char* key, double& radians, const Bounds& b, bool required, const Doc& doc) override {
    Deg(key, radians, b, required, doc);
  }
  void NumberList(const char* key, std::vector<double>& v, const Bounds& b, bool required, const Doc& doc) override {
    List(key, v, b, required, 1.0, doc);
  }
  void AngleList(const char* key, std::vector<double>& radians, const Bounds& b, bool required,
                 const Doc& doc) override {
    List(key, radians, b, required, kDeg, doc);
  }
  bool Visits(const char*, bool present) override { return present; }
  void Section(const char* key, const std::function<void(Archive&)>& visit, bool, const Doc& doc) override {
    WriteSection(key, doc, [&] { visit(*this); });
  }
  void Check(bool, const char*, const std::string&) override {}

  bool Has(const char*) const { return true; }
  void Num(const char* key, double& v, const Bounds& = kAny, bool = true, const Doc& doc = {}) { Put(key, Fmt(v), doc); }
  void Int(const char* key, int& v, int, int, bool = true, const Doc& doc = {}) { Put(key, fmt::format("{}", v), doc); }
  void Long(const char* key, long& v, long, long, bool = true, const Doc& doc = {}) {
    Put(key, fmt::format("{}", v), doc);
  }
  void U64(const char* key, std::uint64_t& v, bool = true, const Doc& doc = {}) { Put(key, fmt::format("{}", v), doc); }
  void Deg(const char* key, double& v_rad, const Bounds& = kAny, bool = true, const Doc& doc = {}) {
    Put(key, Fmt(ToDegrees(v_rad)), doc);
  }
  void Bool(const char* key, bool& v, bool = true) { Put(key, v ? "true" : "false"); }
  void Str(const char* key, std::string& v, bool = true, const Doc& doc = {}) { Put(key, DoubleQuoted(v), doc); }
  template <class E>
  void Enum(const char* key, E& v, const std::vector<std::pair<const char*, E>>& names, bool = true,
            const Doc& doc = {}) {
    for (const auto& [name, value] : names)
      if (value == v) Put(key, name, doc);
  }
  /// A name of letters, digits and _ (a registered controller type), unquoted like an Enum's.
  void Name(const char* key, const std::string& v) { Put(key, v); }
  void Vec3(const char* key, Vector3d& v, const Bounds& = kAny, bool = true) { PutList(key, {v.x(), v.y(), v.z()}, 1.0); }
  void Vec3Deg(const char* key, Vector3d& v, const Bounds& = kAny, bool = true, const Doc& doc = {}) {
    PutDegList(key, {v.x(), v.y(), v.z()}, doc);
  }
  void Array4(const char* key, std::array<double, 4>& v, const Bounds& = kAny, bool = true, const Doc& doc = {}) {
    PutList(key, std::vector<double>(v.begin(), v.end()), 1.0, doc);
  }
  void List(const char* key, std::vector<double>& v, const Bounds& = kAny, bool = true, double scale = 1.0,
            const Doc& doc = {}) {
    if (scale == kDeg) PutDegList(key, v, doc);
    else PutList(key, v, 1.0 / scale, doc);
  }
  void Vec3List(const char* key, std::vector<Vector3d>& v, bool, const Doc&) override {
    if (v.empty()) {
      Put(key, "[]");
      return;
    }
    Touch();
    Line(std::string(key) + ":");
    for (const auto& p : v) Line("  - " + FlowList({p.x(), p.y(), p.z()}));
  }
  void OptNum(const char* key, std::optional<double>& v, const Bounds& = kAny, const Doc& doc = {}) {
    Put(key, v ? Fmt(*v) : std::string("~"), doc);
  }
  void OptVec3(const char* key, std::optional<Vector3d>& v, const Bounds& = kAny, const Doc& doc = {}) {
    if (v) PutList(key, {v->x(), v->y(), v->z()}, 1.0, doc);
    else Put(key, "~", doc);
  }
  template <class T, class F>
  void Section(const char* key, T& value, F&& visit, bool = true, const Doc& doc = {}) {
    WriteSection(key, doc, [&] { visit(*this, value); });
  }

 private:
  friend class Documenter;  // writes defaults as resolved.yaml does
  static std::string Fmt(double v) { return FormatShortestString(v); }
  /// The degrees that read back as exactly v_rad (schema/archive.h), so resolved.yaml reproduces
  /// runs bit for bit.
  static double ToDegrees(double v_rad) { return DegreesOf(v_rad); }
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
  void PutDegList(const char* key, const std::vector<double>& v, const Doc& doc) {
    std::vector<double> deg;
    for (double x : v) deg.push_back(ToDegrees(x));
    Put(key, FlowList(deg), doc);
  }
  /// One `key: text` line, left out where `doc` says so and it is the default's text. Inside a
  /// section that may be left out, every key is compared with its default.
  void Put(const char* key, const std::string& text, const Doc& doc = {}) {
    if (record_) {
      record_->emplace(PathOf(key), text);
      return;
    }
    if (defaults_ && (doc.omit_default || !omittable_.empty())) {
      const auto it = defaults_->find(PathOf(key));
      const bool is_default = it != defaults_->end() && it->second == text;
      if (!is_default) Touch();
      if (doc.omit_default && is_default) return;
    }
    Line(std::string(key) + ": " + text);
  }
  void PutList(const char* key, const std::vector<double>& v, double scale, const Doc& doc = {}) {
    std::vector<double> scaled;
    for (double x : v) scaled.push_back(x * scale);
    Put(key, FlowList(scaled), doc);
  }
  /// A section: its header, then `body` indented. One declared omit_default is removed again when
  /// every key in it held its default.
  template <class Body>
  void WriteSection(const char* key, const Doc& doc, const Body& body) {
    const bool omittable = doc.omit_default && defaults_ && !record_;
    if (omittable) omittable_.push_back({out_.size(), true});
    Line(std::string(key) + ":");
    const std::size_t header_end = out_.size();
    keys_.push_back(key);
    indent_ += 2;
    body();
    indent_ -= 2;
    keys_.pop_back();
    if (out_.size() == header_end) out_.insert(header_end - 1, " {}");  // nothing inside: an empty mapping
    if (!omittable) return;
    const Omittable section = omittable_.back();
    omittable_.pop_back();
    if (section.all_default) out_.resize(section.start);
    else Touch();
  }
  /// What was written differs from the default: the enclosing omittable section stays.
  void Touch() {
    if (!omittable_.empty()) omittable_.back().all_default = false;
  }
  std::string PathOf(const char* key) const {
    std::string path;
    for (const char* k : keys_) path.append(k).push_back('.');
    return path.append(key);
  }
  void Line(const std::string& text) {
    out_.append(static_cast<std::size_t>(indent_), ' ');
    out_ += text;
    out_ += '\n';
  }

  std::string& out_;
  int indent_ = 0;
  const Defaults* defaults_ = nullptr;
  Defaults* record_ = nullptr;
  std::vector<const char*> keys_;  // the sections being written
  struct Omittable {
    std::size_t start;  // where its header begins in out_
    bool all_default;
  };
  std::vector<Omittable> omittable_;  // the omit_default sections being written, innermost last
};

/// The configuration reference: visits a struct as a reader would (every key a file may hold,
/// whatever the values: kReading) without a file, recording each key's dotted path,
/// kind, default (the member's value before reading), what is allowed, unit and doc line.
class Documenter final : public Archive {
 public:
  static constexpr bool kReading = true;  // every key a file may hold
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
    Add(key, "[x, y, z]", required ? "required" : FlowList({v.x(), v.y(), v.z()}), AllowedBounds(b), doc);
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
    Add(key, "name: number, …", required ? "required" : "{}", AllowedBounds(b), doc);
  }
  void OptionalNumber(const char* key, std::optional<double>& v, const Bounds& b, const Doc& doc) override {
    OptNum(key, v, b, doc);
  }
  void OptionalVec3(const char* key, std::optional<Vector3d>& v, const Bounds& b, const Doc& doc) override {
    OptVec3(key, v, b, doc);
  }
  void UInt64(const char* key, std::uint64_t& v, bool required, const Doc& doc) override { U64(key, v, required, doc); }
  void Angle(const char* key, double& radians, const Bounds& b, bool required, const Doc& doc) override {
    Deg(key, radians, b, required, doc);
  }
  void NumberList(const char* key, std::vector<double>& v, const Bounds& b, bool required, const Doc& doc) override {
    List(key, v, b, required, 1.0, doc);
  }
  void AngleList(const char* key, std::vector<double>& radians, const Bounds& b, bool required,
                 const Doc& doc) override {
    List(key, radians, b, required, kDeg, doc);
  }
  bool Visits(const char*, bool) override { return true; }
  void Section(const char* key, const std::function<void(Archive&)>& visit, bool required, const Doc& doc) override {
    AddSection(key, required, doc);
    Documenter sub(rows_, Join(path_, key));
    visit(sub);
  }
  void Check(bool, const char*, const std::string&) override {}
  bool Applies(bool, const std::string&) override { return true; }  // every key a file may hold

  // ---- The scenario schema's kinds ----
  bool Has(const char*) const { return true; }
  void Fail(const std::string&, const yaml::Node&, const std::string&) const {}
  const yaml::Node& Node(const char*) const { return none_; }
  void MarkKnown(const char*) {}
  void RegisteredType(const char* key, std::string& v) {
    Add(key, "choice", "required", "a registered controller type (below)", {"", "the controller"});
    (void)v;
  }
  void Num(const char* key, double& v, const Bounds& b = kAny, bool required = true, const Doc& doc = {}) {
    Add(key, "number", required ? "required" : Writer::Fmt(v), AllowedBounds(b), doc);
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
    Add(key, "number", required ? "required" : Writer::Fmt(Writer::ToDegrees(v_rad)), AllowedBounds(b_deg), doc);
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
    Add(key, "[x, y, z]", required ? "required" : DegList({v.x(), v.y(), v.z()}), AllowedBounds(b), doc);
  }
  void Array4(const char* key, std::array<double, 4>& v, const Bounds& b = kAny, bool required = true,
              const Doc& doc = {}) {
    Add(key, "4 numbers", required ? "required" : FlowList(std::vector<double>(v.begin(), v.end())), AllowedBounds(b),
        doc);
  }
  void List(const char* key, std::vector<double>& v, const Bounds& b = kAny, bool required = true, double scale = 1.0,
            const Doc& doc = {}) {
    std::vector<double> shown;
    for (double x : v) shown.push_back(x / scale);
    Add(key, "list of numbers", required ? "required" : (scale == kDeg ? DegList(v) : FlowList(shown)),
        AllowedBounds(b), doc);
  }
  void Vec3List(const char* key, std::vector<Vector3d>&, bool required, const Doc& doc) override {
    Add(key, "list of [x, y, z]", required ? "required" : "[]", "any numbers", doc);
  }
  void OptNum(const char* key, std::optional<double>& v, const Bounds& b = kAny, const Doc& doc = {}) {
    Add(key, "number or ~", v ? Writer::Fmt(*v) : "~", AllowedBounds(b), doc);
  }
  void OptVec3(const char* key, std::optional<Vector3d>& v, const Bounds& b = kAny, const Doc& doc = {}) {
    Add(key, "[x, y, z] or ~", v ? FlowList({v->x(), v->y(), v->z()}) : "~", AllowedBounds(b), doc);
  }
  template <class T, class F>
  void Section(const char* key, T& value, F&& visit, bool required = true, const Doc& doc = {}) {
    AddSection(key, required, doc);
    Documenter sub(rows_, Join(path_, key));
    visit(sub, value);
  }

 private:
  static std::string DegList(const std::vector<double>& rad) {
    std::vector<double> deg;
    for (double x : rad) deg.push_back(Writer::ToDegrees(x));
    return FlowList(deg);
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

}  // namespace mambosim::detail
