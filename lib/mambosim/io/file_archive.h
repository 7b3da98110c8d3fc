#pragma once
/// One YAML file read and documented through the Archive of mambosim/schema/archive.h: a file
/// format (the sweep, tune and baseline files, flight-log mappings) is a struct whose visit function declares its keys
/// once (kind, required or not, bounds, unit, doc line) with its invariants beside them (Check).
/// FileReader reads one file's mapping through it, every error a ConfigError naming the file, the
/// line and the key path, in the words of yaml::Reader; FileDocumenter lists the keys for the
/// reference (docs/sweeps.md, docs/hardware.md). A loader is: load the YAML, visit, Finish, validate what spans
/// sections. (Scenario files, composed from several files and --set, have their own archives in
/// lib/mambosim/scenario, which blame each value on its origin.)
///
/// Besides the Archive's kinds these files hold keys that the file names itself (a sweep's config
/// keys, a baseline's metrics: Keys), any YAML value passed on as --set text (Value, Values),
/// integers of up to 53 bits (Long), fixed-length lists of numbers, integers and names (Numbers,
/// Integers, Strings; NumberOrNumbers: or one number for all), and a mapping or a list of
/// mappings (Sections). Check(ok, "", message) is an error at the section being visited.
/// A mapping's errors come in this order: a bad value as it is read, then (Finish) an unknown key
/// (a misspelt key is named as such, not as the key it was meant to be), a missing required key,
/// a broken invariant (judged once every key was read).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <mambosim/io/yaml.h>
#include <mambosim/schema/archive.h>

namespace mambosim {

/// Reads one mapping of a study file (the root, or a section) into a struct.
class FileReader final : public Archive {
 public:
  static constexpr bool kReading = true;
  /// The mapping `node` of `reader`'s file, at key path `path` ("" = the root); not a mapping:
  /// a ConfigError at it.
  FileReader(const yaml::Reader& reader, const yaml::Node& node, std::string path);

  // ---- The Archive ----
  bool reading() const override { return true; }
  void Number(const char* key, double& v, const Bounds& b = kAnyNumber, bool required = true,
              const Doc& doc = {}) override;
  void Integer(const char* key, int& v, int lo, int hi, bool required = true, const Doc& doc = {}) override;
  void Bool(const char* key, bool& v, bool required = true, const Doc& doc = {}) override;
  void Vec3(const char* key, Vector3d& v, const Bounds& b = kAnyNumber, bool required = true,
            const Doc& doc = {}) override;
  void String(const char* key, std::string& v, bool required = true, const Doc& doc = {}) override;
  void Choice(const char* key, std::size_t& index, const std::vector<const char*>& names, bool required = true,
              const Doc& doc = {}) override;
  /// An input file relative to this file's folder (yaml::Reader::InputFile: lexically normalised).
  void Path(const char* key, std::string& v, bool required = true, const Doc& doc = {}) override;
  void NumberMap(const char* key, std::map<std::string, double>& v, const Bounds& b = kAnyNumber,
                 bool required = false, const Doc& doc = {}) override;
  void OptionalNumber(const char* key, std::optional<double>& v, const Bounds& b = kAnyNumber,
                      const Doc& doc = {}) override;
  void OptionalVec3(const char* key, std::optional<Vector3d>& v, const Bounds& b = kAnyNumber,
                    const Doc& doc = {}) override;
  void UInt64(const char* key, std::uint64_t& v, bool required = true, const Doc& doc = {}) override;
  void Angle(const char* key, double& radians, const Bounds& b = kAnyNumber, bool required = true,
             const Doc& doc = {}) override;
  void NumberList(const char* key, std::vector<double>& v, const Bounds& b = kAnyNumber, bool required = true,
                  const Doc& doc = {}) override;
  void AngleList(const char* key, std::vector<double>& radians, const Bounds& b = kAnyNumber, bool required = true,
                 const Doc& doc = {}) override;
  void Vec3List(const char* key, std::vector<Vector3d>& v, bool required = true, const Doc& doc = {}) override;
  void Section(const char* key, const std::function<void(Archive&)>& visit, bool required = true,
               const Doc& doc = {}) override;
  /// Whether the file holds `key` (a null value too: the section's reader refuses it).
  bool Visits(const char* key, bool present) override;
  void Check(bool ok, const char* key, const std::string& message) override;

  // ---- The study files' kinds ----
  /// An integer in [lo, hi] (|lo|, |hi| ≤ 2^53).
  void Long(const char* key, long long& v, long long lo, long long hi, bool required = true, const Doc& doc = {});
  /// A list of as many numbers as `items`, item i within items[i].
  void Numbers(const char* key, std::vector<double>& v, const std::vector<Bounds>& items, bool required = true,
               const Doc& doc = {});
  /// A list of `count` integers in [lo, hi].
  void Integers(const char* key, std::vector<long long>& v, std::size_t count, long long lo, long long hi,
                bool required = true, const Doc& doc = {});
  /// A list of `count` strings (names).
  void Strings(const char* key, std::vector<std::string>& v, std::size_t count, bool required = true, const Doc& doc = {});
  /// A number, which stands for all `count` items, or a list of `count` numbers, each within `b`.
  void NumberOrNumbers(const char* key, std::vector<double>& v, std::size_t count, const Bounds& b = kAnyNumber,
                       bool required = true, const Doc& doc = {});
  /// Any value (number, string, list, mapping) as one-line YAML text, as --set takes it.
  void Value(const char* key, std::string& text, bool required = true, const Doc& doc = {});
  /// A non-empty list of values, each as Value's text.
  void Values(const char* key, std::vector<std::string>& texts, bool required = true, const Doc& doc = {});
  /// A nested mapping: visit(FileReader&, value) declares its keys.
  template <class T, class F>
  void Section(const char* key, T& value, F&& visit, bool required = true, const Doc& doc = {}) {
    const yaml::Node* n = Take(key, required, doc);
    if (!n) return;
    FileReader sub(reader_, *n, Join(key));
    visit(sub, value);
    sub.Finish();
  }
  /// A mapping (one T) or a non-empty list of mappings (one T each, at key[i]).
  template <class T, class F>
  void Sections(const char* key, std::vector<T>& v, F&& visit, bool required = true, const Doc& doc = {}) {
    const yaml::Node* n = Take(key, required, doc);
    if (!n) return;
    auto one = [&](const yaml::Node& item, std::string path) {
      FileReader sub(reader_, item, std::move(path));
      T t;
      visit(sub, t);
      sub.Finish();
      v.push_back(std::move(t));
    };
    if (!n->IsSequence()) return one(*n, Join(key));
    if (n->size() == 0) reader_.Fail(*n, Join(key), "expected a mapping, or a non-empty list of mappings");
    for (std::size_t i = 0; i < n->size(); ++i) one((*n)[i], Join(key) + "[" + std::to_string(i) + "]");
  }
  /// Keys the file names itself: each(key) for every key of this mapping, in file order, which
  /// declares it with any kind (FileDocumenter: each(name) for every name of `documented`).
  void Keys(const std::vector<const char*>& documented, const std::function<void(const std::string&)>& each);
  /// `key` of this mapping is a dotted config key (non-empty parts of letters, digits and _).
  void ConfigKey(const std::string& key) const;
  /// The line of `key`'s value ("": of this mapping); 0 when absent.
  int Line(const std::string& key) const;
  /// The line of item `i` of `key`'s list (of its value when that is no list this long); 0 when absent.
  int Line(const std::string& key, std::size_t i) const;
  /// Refuse the keys no visit declared, then a missing required key, then a failed Check.
  void Finish() const;

 private:
  /// The value of `key`, or nullptr when the file has none (missing and `required`: an error
  /// Finish reports).
  const yaml::Node* Take(const char* key, bool required, const Doc& doc);
  std::string Join(const std::string& key) const { return yaml::JoinKey(path_, key); }

  const yaml::Reader& reader_;
  const yaml::Node& node_;
  std::string path_;
  std::vector<std::string> known_;  // declared keys, in order
  std::string missing_, missing_why_;  // the first missing required key, and its error
  struct Broken {
    int line;
    std::string key, message;
  };
  std::optional<Broken> broken_;  // the first failed Check
};

/// The reference of a study file: visits its struct as a reader would, without a file, recording
/// each key's dotted path, kind, default, what is allowed, unit and doc line.
class FileDocumenter final : public Archive {
 public:
  static constexpr bool kReading = false;
  struct Row {
    std::string key, kind, default_value, allowed, unit, doc;
    bool section = false;
  };
  FileDocumenter(std::vector<Row>& rows, std::string path) : rows_(rows), path_(std::move(path)) {}

  bool reading() const override { return false; }
  void Number(const char* key, double& v, const Bounds& b = kAnyNumber, bool required = true,
              const Doc& doc = {}) override;
  void Integer(const char* key, int& v, int lo, int hi, bool required = true, const Doc& doc = {}) override;
  void Bool(const char* key, bool& v, bool required = true, const Doc& doc = {}) override;
  void Vec3(const char* key, Vector3d& v, const Bounds& b = kAnyNumber, bool required = true,
            const Doc& doc = {}) override;
  void String(const char* key, std::string& v, bool required = true, const Doc& doc = {}) override;
  void Choice(const char* key, std::size_t& index, const std::vector<const char*>& names, bool required = true,
              const Doc& doc = {}) override;
  void Path(const char* key, std::string& v, bool required = true, const Doc& doc = {}) override;
  void NumberMap(const char* key, std::map<std::string, double>& v, const Bounds& b = kAnyNumber,
                 bool required = false, const Doc& doc = {}) override;
  void OptionalNumber(const char* key, std::optional<double>& v, const Bounds& b = kAnyNumber,
                      const Doc& doc = {}) override;
  void OptionalVec3(const char* key, std::optional<Vector3d>& v, const Bounds& b = kAnyNumber,
                    const Doc& doc = {}) override;
  void UInt64(const char* key, std::uint64_t& v, bool required = true, const Doc& doc = {}) override;
  void Angle(const char* key, double& radians, const Bounds& b = kAnyNumber, bool required = true,
             const Doc& doc = {}) override;
  void NumberList(const char* key, std::vector<double>& v, const Bounds& b = kAnyNumber, bool required = true,
                  const Doc& doc = {}) override;
  void AngleList(const char* key, std::vector<double>& radians, const Bounds& b = kAnyNumber, bool required = true,
                 const Doc& doc = {}) override;
  void Vec3List(const char* key, std::vector<Vector3d>& v, bool required = true, const Doc& doc = {}) override;
  void Section(const char* key, const std::function<void(Archive&)>& visit, bool required = true,
               const Doc& doc = {}) override;
  bool Visits(const char*, bool) override { return true; }
  void Check(bool, const char*, const std::string&) override {}

  void Long(const char* key, long long& v, long long lo, long long hi, bool required = true, const Doc& doc = {});
  void Numbers(const char* key, std::vector<double>& v, const std::vector<Bounds>& items, bool required = true,
               const Doc& doc = {});
  void Integers(const char* key, std::vector<long long>& v, std::size_t count, long long lo, long long hi,
                bool required = true, const Doc& doc = {});
  void Strings(const char* key, std::vector<std::string>& v, std::size_t count, bool required = true, const Doc& doc = {});
  void NumberOrNumbers(const char* key, std::vector<double>& v, std::size_t count, const Bounds& b = kAnyNumber,
                       bool required = true, const Doc& doc = {});
  void Value(const char* key, std::string& text, bool required = true, const Doc& doc = {});
  void Values(const char* key, std::vector<std::string>& texts, bool required = true, const Doc& doc = {});
  template <class T, class F>
  void Section(const char* key, T& value, F&& visit, bool required = true, const Doc& doc = {}) {
    AddSection(key, required, doc);
    FileDocumenter sub(rows_, yaml::JoinKey(path_, key));
    visit(sub, value);
  }
  template <class T, class F>
  void Sections(const char* key, std::vector<T>&, F&& visit, bool required = true, const Doc& doc = {}) {
    AddSection(key, required, doc);
    FileDocumenter sub(rows_, yaml::JoinKey(path_, key));
    T t;
    visit(sub, t);
  }
  void Keys(const std::vector<const char*>& documented, const std::function<void(const std::string&)>& each) {
    for (const char* name : documented) each(name);
  }
  void ConfigKey(const std::string&) const {}
  int Line(const std::string&) const { return 0; }
  int Line(const std::string&, std::size_t) const { return 0; }
  void Finish() const {}

 private:
  void Add(const char* key, std::string kind, std::string default_value, std::string allowed, const Doc& doc);
  void AddSection(const char* key, bool required, const Doc& doc);

  std::vector<Row>& rows_;
  std::string path_;
};

/// `rows` as a Markdown table (key, kind, default, allowed, unit, meaning), keys relative to `prefix`.
std::string FileKeyTable(const std::vector<FileDocumenter::Row>& rows, const std::string& prefix = "");

}  // namespace mambosim
