#pragma once
/// How a parameter struct declares its keys once. A struct's visit function names each key with
/// its kind, bounds, unit and doc line, and reads or writes the member through one `Archive`:
/// the scenario reader (values from YAML, every error a ConfigError naming file, line and key
/// path), the resolved.yaml writer and the configuration-reference writer are Archives, so the
/// one function reads, validates, writes and documents the struct.
///
///   void Visit(Archive& a, MyGains& g) {
///     a.Number("kp", g.kp, kPositive, true, {"1/s", "position gain"});
///     a.Vec3("kr", g.kr, kPositive, true, {"1/s²", "attitude gains (roll, pitch, yaw)"});
///     a.Enum("mode", g.mode, {{"fast", Mode::kFast}, {"slow", Mode::kSlow}}, false);
///     a.Section("limits", [&](Archive& s) { s.Number("tilt", g.tilt, Range(0, 1)); });
///     a.Check(g.kp < 100 * g.kd, "kp", "must be below 100 kd");   // an invariant, beside its keys
///   }
///
/// Keys are relative to the section being visited. `required = false`: an absent key keeps the
/// member's value (its default). A value read from a file is checked against its bounds before
/// it is stored; Check is the place for relations between keys (only a reader acts on it).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <functional>

#include <mambosim/math/so3.h>

namespace mambosim {

/// An allowed interval for a number, open or closed at each end; always finite values.
struct Bounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  bool Contains(double v) const;
};
inline const Bounds kAnyNumber{};
inline const Bounds kPositive{0.0, std::numeric_limits<double>::infinity(), true, false};
inline const Bounds kNonNegative{0.0, std::numeric_limits<double>::infinity(), false, false};
/// [lo, hi], both ends included.
inline Bounds Range(double lo, double hi) { return Bounds{lo, hi, false, false}; }

/// Radians per degree: an Angle read as d degrees is d · kRadiansPerDegree.
inline constexpr double kRadiansPerDegree = M_PI / 180.0;
/// The degrees whose conversion (· kRadiansPerDegree) gives back exactly `radians` (radians /
/// kRadiansPerDegree can be 1 ulp off), so an angle written in degrees reads back bit for bit.
double DegreesOf(double radians);

/// What a key means, for the configuration reference: its unit ("" if none) and one line.
struct Doc {
  const char* unit = "";
  const char* text = "";
  /// The resolved.yaml writer leaves the key out where it holds its default (a section: where every
  /// key in it does), so that a configuration without it is written as before the key existed.
  bool omit_default = false;
};
/// Doc::omit_default, named at the declaration: {"m", "…", kOmitDefault}.
inline constexpr bool kOmitDefault = true;

/// One archive: a reader (fills members from a file), a writer or a documentation writer (reads
/// members). A visit function calls these once per key, in the order the writer writes them.
class Archive {
 public:
  virtual ~Archive() = default;
  /// true while reading a file: members are set from it. Writers read members.
  virtual bool reading() const = 0;

  virtual void Number(const char* key, double& v, const Bounds& b = kAnyNumber, bool required = true,
                      const Doc& doc = {}) = 0;
  virtual void Integer(const char* key, int& v, int lo, int hi, bool required = true, const Doc& doc = {}) = 0;
  virtual void Bool(const char* key, bool& v, bool required = true, const Doc& doc = {}) = 0;
  /// Three numbers, each within `b`: [x, y, z].
  virtual void Vec3(const char* key, Vector3d& v, const Bounds& b = kAnyNumber, bool required = true,
                    const Doc& doc = {}) = 0;
  /// A non-empty string.
  virtual void String(const char* key, std::string& v, bool required = true, const Doc& doc = {}) = 0;
  /// One of `names` (unquoted in YAML); `index` is its position in `names`.
  virtual void Choice(const char* key, std::size_t& index, const std::vector<const char*>& names,
                      bool required = true, const Doc& doc = {}) = 0;
  /// A file path, resolved relative to the folder of the file that names it (the current
  /// directory for --set); read as an absolute, normalised path to an existing regular file, so
  /// resolved.yaml names the same file from wherever it is loaded.
  virtual void Path(const char* key, std::string& v, bool required = true, const Doc& doc = {}) = 0;
  /// An open mapping of names (letters, digits, _) to numbers within `b`, e.g. a plugin's own
  /// `params:`; every key is accepted.
  virtual void NumberMap(const char* key, std::map<std::string, double>& v, const Bounds& b = kAnyNumber,
                         bool required = false, const Doc& doc = {}) = 0;
  /// A number or null (`~`): null, or no key, is none.
  virtual void OptionalNumber(const char* key, std::optional<double>& v, const Bounds& b = kAnyNumber,
                              const Doc& doc = {}) = 0;
  /// Three numbers or null.
  virtual void OptionalVec3(const char* key, std::optional<Vector3d>& v, const Bounds& b = kAnyNumber,
                            const Doc& doc = {}) = 0;
  /// A non-negative integer of up to 64 bits (a seed): decimal digits.
  virtual void UInt64(const char* key, std::uint64_t& v, bool required = true, const Doc& doc = {}) = 0;
  /// An angle: degrees in the file (the key ends in _deg), radians in `radians`; `b` bounds the
  /// degrees. Written back as the degrees that convert to exactly `radians`.
  virtual void Angle(const char* key, double& radians, const Bounds& b = kAnyNumber, bool required = true,
                     const Doc& doc = {}) = 0;
  /// A list of numbers, each within `b`: [a, b, ...] (may be empty).
  virtual void NumberList(const char* key, std::vector<double>& v, const Bounds& b = kAnyNumber,
                          bool required = true, const Doc& doc = {}) = 0;
  /// A list of angles, degrees in the file, radians in `radians`; `b` bounds the degrees.
  virtual void AngleList(const char* key, std::vector<double>& radians, const Bounds& b = kAnyNumber,
                         bool required = true, const Doc& doc = {}) = 0;
  /// A list of points [x, y, z] (any numbers; may be empty).
  virtual void Vec3List(const char* key, std::vector<Vector3d>& v, bool required = true, const Doc& doc = {}) = 0;
  /// A nested mapping whose keys `visit` declares (an unknown key in it is an error).
  virtual void Section(const char* key, const std::function<void(Archive&)>& visit, bool required = true,
                       const Doc& doc = {}) = 0;
  /// Whether the optional section `key` is visited: a reader, when the file holds it (not null);
  /// a writer, when `present` (the member holds a value); a documentation writer, always.
  virtual bool Visits(const char* key, bool present) = 0;
  /// An invariant: when reading and !ok, an error at `key` of this section saying `message`.
  virtual void Check(bool ok, const char* key, const std::string& message) = 0;
  /// Whether the keys the section declares after this call apply (with estimator.type: truth no
  /// other key does): a writer, when `applies`; a documentation writer, always; a reader, when
  /// `applies`, and when not, a key of this section not declared so far is an error saying
  /// `why_not` (this default leaves it to the reader's unknown-key error).
  virtual bool Applies(bool applies, const std::string& why_not) {
    (void)why_not;
    return applies;
  }

  /// A bound that is absent by default: a number, or null (or no key) for +∞, which is written
  /// back as null, so that the file round-trips.
  void NumberOrInfinity(const char* key, double& v, const Bounds& b = kAnyNumber, const Doc& doc = {}) {
    std::optional<double> o;
    if (std::isfinite(v)) o = v;
    OptionalNumber(key, o, b, doc);
    v = o ? *o : std::numeric_limits<double>::infinity();
  }

  /// A section that may be absent: `v` is empty without it (read: the file has no `key`, or null),
  /// and the writer writes it only when `v` holds a value. `visit(Archive&, T&)` declares its keys.
  template <class T, class F>
  void OptionalSection(const char* key, std::optional<T>& v, F&& visit, const Doc& doc = {}) {
    if (!Visits(key, v.has_value())) return;
    if (!v) v.emplace();
    Section(key, [&](Archive& s) { visit(s, *v); }, false, doc);
  }

  /// Choice for an enumeration: `names` pairs each YAML name with its value.
  template <class E>
  void Enum(const char* key, E& v, const std::vector<std::pair<const char*, E>>& names, bool required = true,
            const Doc& doc = {}) {
    std::vector<const char*> keys;
    std::size_t index = names.size();
    for (std::size_t i = 0; i < names.size(); ++i) {
      keys.push_back(names[i].first);
      if (names[i].second == v) index = i;
    }
    Choice(key, index, keys, required, doc);
    if (index < names.size()) v = names[index].second;
  }
};

}  // namespace mambosim
