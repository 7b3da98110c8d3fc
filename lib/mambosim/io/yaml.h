#pragma once
/// mambosim's one YAML archive. Every YAML text mambosim reads (scenario, vehicle, controller and
/// estimator files, --set values, sweep, baseline and tune files) is parsed here into a yaml::Node
/// tree that owns its values and their positions, and read through the one strict reader below.
/// yaml-cpp is a private dependency of lib/mambosim/io: no other module sees it (docs/contributing.md,
/// "Module dependencies").
///
/// What is refused for every file, at parse time with file, key path and line (ConfigError):
/// a second document, a key given twice, a key that is not a scalar (a list, a mapping, null), an
/// alias inside the node it names, and aliases that expand to more than kMaxAliasExpansion values.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace mambosim::yaml {

/// A position in the text, 0-based like the parser's; all −1 when unknown (a node made by the
/// program rather than read from text).
struct Mark {
  int pos = -1;
  int line = -1;
  int column = -1;
  bool is_null() const { return pos == -1 && line == -1 && column == -1; }
};

/// How a collection was written: [a, b] / {a: b} (flow) or one item a line (block).
enum class Style { kDefault, kBlock, kFlow };

/// One YAML value: undefined (what a missing key reads as), null, a scalar, a sequence or a
/// mapping (its entries in document order). A plain value type: a copy is an independent value
/// with the same marks. The items and entries of a copy are shared with the original until
/// either is changed (Find, Set, Append copy the one level they change first), so copying a
/// parsed tree to override a few keys, as a sweep does for each run, copies only the path to
/// those keys. Copies may be changed on different threads; one node is not for two threads.
/// A level once shared is never changed in place, even after its other sharers are gone: nothing
/// orders another thread's last reads of it before such a change (shared_ptr::use_count is a
/// relaxed load; ThreadSanitizer reports the in-place change as a data race).
class Node {
 public:
  enum class Type { kUndefined, kNull, kScalar, kSequence, kMap };
  struct Entry;

  Node() = default;
  /// Shares `other`'s items and entries and marks them shared (Children::shared).
  Node(const Node& other);
  Node& operator=(const Node& other);
  Node(Node&&) noexcept = default;
  Node& operator=(Node&&) noexcept = default;
  ~Node() = default;
  static Node MakeNull(Mark m = {});
  /// `tag` as the parser reports it: "!" for a quoted scalar, "?" for a plain one.
  static Node MakeScalar(std::string text, std::string tag, Mark m = {});
  static Node MakeSequence(Style style = Style::kDefault, Mark m = {}, std::string tag = "?");
  static Node MakeMap(Style style = Style::kDefault, Mark m = {}, std::string tag = "?");

  Type type() const { return type_; }
  bool IsDefined() const { return type_ != Type::kUndefined; }
  bool IsNull() const { return type_ == Type::kNull; }
  bool IsScalar() const { return type_ == Type::kScalar; }
  bool IsSequence() const { return type_ == Type::kSequence; }
  bool IsMap() const { return type_ == Type::kMap; }
  /// A scalar's text as written (quotes removed); "" for every other node.
  const std::string& Scalar() const { return text_; }
  const std::string& Tag() const { return tag_; }
  /// Written in quotes ('a' or "a"): a string even when it reads as a number or a boolean.
  bool IsQuoted() const { return tag_ == "!"; }
  Style style() const { return style_; }
  const Mark& mark() const { return mark_; }
  /// The 1-based line of the node, 0 when unknown.
  int Line() const { return IsDefined() && mark_.line >= 0 ? mark_.line + 1 : 0; }

  /// Items of a sequence or entries of a mapping; 0 for other nodes.
  std::size_t size() const;
  const std::vector<Node>& items() const;
  const std::vector<Entry>& entries() const;
  /// A sequence's item `i`, else an undefined node.
  const Node& Item(std::size_t i) const;
  template <class I, std::enable_if_t<std::is_integral_v<I>, int> = 0>
  const Node& operator[](I i) const {
    return Item(static_cast<std::size_t>(i));  // a negative i is past the end: undefined
  }
  /// The value of a mapping's key `key`, else an undefined node.
  const Node& operator[](const std::string& key) const { return (*this)[std::string_view(key)]; }
  const Node& operator[](const char* key) const { return (*this)[std::string_view(key)]; }
  const Node& operator[](std::string_view key) const;

  // ---- Building and composing (the reader is the one user) ----
  /// The value of `key` to change in place, else nullptr.
  Node* Find(const std::string& key);
  /// Replace the value of `key`, or append the key (made here, so without a position).
  Node& Set(const std::string& key, Node value);
  void Append(Node item);
  void Append(Node key, Node value);

 private:
  Type type_ = Type::kUndefined;
  std::string text_;
  std::string tag_;
  Style style_ = Style::kDefault;
  Mark mark_;
  struct Children;
  /// This level's items and entries (null: none yet), before a change made this node's own.
  Children& OwnChildren();
  std::shared_ptr<Children> children_;
};

struct Node::Entry {
  Node key;
  Node value;
};

struct Node::Children {
  std::vector<Node> items;
  std::vector<Entry> entries;
  /// Set when a second node shares this level (a copy); from then on it is only read, and a
  /// change copies it first. Atomic: copies of one shared level are made on several threads.
  std::atomic<bool> shared{false};
};

/// The most values that aliases (*name) may add to one document: a few aliased lists cannot make
/// a file of a few lines expand into gigabytes ("billion laughs"). Shipped files use none; 10⁵ is
/// a 10⁵-point waypoint list, far beyond any flight, and quick to expand.
constexpr std::size_t kMaxAliasExpansion = 100'000;

/// Parse the file `path`. A missing file is a ConfigError naming `referenced_from` and `key` when
/// given (the file and key that named it), else `path`; invalid UTF-8 and YAML errors name `path`
/// and the line.
Node LoadFile(const std::string& path, const std::string& referenced_from = "", const std::string& key = "");

/// `text` as one YAML document. Errors are ConfigErrors naming `origin`: with the line when `key`
/// is empty (a file), else with `key` (a --set KEY=VALUE). Refuses a second document, and a ','
/// where a value should begin outside [ ] and { }, on which yaml-cpp 0.7's LoadAll never returns.
Node ParseDocument(const std::string& text, const std::string& origin, const std::string& key = "");

/// `n` in YAML flow style on one line ([1, 2], {a: 1}, ~), as yaml-cpp's emitter writes it.
std::string FlowText(const Node& n);

/// How a node is named in errors: 'text', a list, a mapping, nothing.
std::string Show(const Node& n);

/// Every leaf of a YAML file as (dotted key path, value as FlowText), in document order; for
/// comparing resolved.yaml files (the labels of `compare`). ConfigError if unreadable.
std::vector<std::pair<std::string, std::string>> FlattenFile(const std::string& path);

/// `s`, a mapping's or a sweep's key path, with `key` appended ("a" + "b" → "a.b").
std::string JoinKey(const std::string& path, const std::string& key);

// ---- The strict scalar rules, one definition for every file ----

/// A number: a plain (unquoted) scalar that std::strtod reads whole, or one of YAML's spellings of
/// infinity and NaN (.inf, -.inf, .nan, ...); `v` may be non-finite, which callers refuse.
bool ParseNumberText(const Node& n, double& v);
/// A finite number (ParseNumberText and std::isfinite).
bool ParseFiniteNumber(const Node& n, double& v);
/// A seed: a plain scalar of decimal digits (an optional '+'), no leading zero, at most 2^64 − 1.
/// yaml-cpp's reader took 0x10 as 16 and 010 as 8 (octal), unlike every other integer key: both
/// are refused rather than read differently.
bool ParseSeed(const Node& n, std::uint64_t& v);
/// true or false, unquoted.
bool ParseBool(const Node& n, bool& v);

/// A strict reader for one file that is not a scenario (sweep, baseline and tune files; the
/// scenario's schema reader, lib/mambosim/scenario/internal/archives.h, uses the same rules
/// through the same functions): every error is a ConfigError naming the file, the key path and
/// the line.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const Node& at, const std::string& key, const std::string& msg) const;

  Node LoadFile() const { return yaml::LoadFile(file_); }

  /// Refuse YAML anchors (&a) and aliases (*a) anywhere in the file: a file that is rewritten in
  /// place (regress --update) cannot give an aliased value two different new values.
  void RejectAnchorsAndAliases(const std::string& why) const;

  /// One entry of a mapping: its key and (a reference into the tree) its value.
  struct Field {
    std::string key;
    const Node& value;
  };
  /// The keys of a mapping in document order; rejects keys outside `known` (when given). Duplicate
  /// keys were refused when the file was parsed.
  std::vector<Field> Entries(const Node& map, const std::string& path, const std::vector<std::string>& known = {}) const;

  /// A non-empty string.
  std::string String(const Node& n, const std::string& key) const;
  /// A string naming an input file relative to this file's folder: the path, lexically
  /// normalised; refused ("cannot open 'PATH': why", RegularFileProblem) unless it is a regular file.
  std::string InputFile(const Node& n, const std::string& key) const;
  double Number(const Node& n, const std::string& key) const;
  long long Integer(const Node& n, const std::string& key, long long lo, long long hi) const;
  std::uint64_t Seed(const Node& n, const std::string& key) const;
  bool Bool(const Node& n, const std::string& key) const;

  /// A dotted config key: non-empty parts of letters, digits and underscores.
  void CheckKey(const Node& at, const std::string& key, const std::string& path) const;

  /// A parameter value as YAML text: numbers in shortest round-trip form, strings as written,
  /// lists as flow sequences, mappings as flow mappings.
  std::string ValueText(const Node& n, const std::string& key) const;

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace mambosim::yaml
