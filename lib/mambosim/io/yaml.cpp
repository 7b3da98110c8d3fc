#include <mambosim/io/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <map>
#include <optional>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <mambosim/io/config_error.h>
#include <mambosim/io/number_format.h>
#include <mambosim/io/text_file.h>

namespace mambosim {
namespace {

/// The key path of the first key or scalar in `n` that is not valid UTF-8, if any.
std::optional<std::string> NonUtf8Key(const YAML::Node& n, const std::string& path) {
  if (n.IsScalar()) return InvalidUtf8Offset(n.Scalar()) == std::string_view::npos ? std::nullopt : std::optional(path);
  if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i)
      if (auto k = NonUtf8Key(n[i], fmt::format("{}[{}]", path, i))) return k;
  }
  if (n.IsMap()) {
    for (const auto& kv : n) {
      const std::string k = yaml::JoinKey(path, Printable(kv.first.Scalar()));
      if (kv.first.IsScalar() && InvalidUtf8Offset(kv.first.Scalar()) != std::string_view::npos) return k;
      if (auto found = NonUtf8Key(kv.second, k)) return found;
    }
  }
  return std::nullopt;
}

/// Where each document yaml-cpp's event parser reads begins, and where its first node is.
class DocumentMarks : public YAML::EventHandler {
 public:
  YAML::Mark start;       // the document's first token
  YAML::Mark first_node;  // its first node (null() until one is seen)

  void OnDocumentStart(const YAML::Mark& m) override {
    start = m;
    first_node = YAML::Mark::null_mark();
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { Node(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { Node(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string&) override { Node(m); }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    Node(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    Node(m);
  }
  void OnMapEnd() override {}

 private:
  void Node(const YAML::Mark& m) {
    if (first_node.is_null()) first_node = m;
  }
};

/// `load()` once `text` is known to hold one document (every error a ConfigError naming `origin`).
template <class Load>
auto ParseOneDocument(const std::string& text, const std::string& origin, const std::string& key, Load&& load) {
  const auto fail = [&](const YAML::Mark& m, const std::string& what) {
    return ConfigError(origin, key.empty() && !m.is_null() ? m.line + 1 : 0, key, what);
  };
  // yaml-cpp 0.7 leaves a token that cannot begin a node (found: only a ',' outside [ ] and { })
  // unconsumed at the top of a document and reports an empty document; every further document
  // then starts at the same token, so its LoadAll never returns and grows without bound
  // (yaml-cpp issue 1040; upstream's LoadAll stops at such a document since pull request 1319,
  // after 0.8.0). The documents are therefore counted here
  // through its event parser, which returns after each one: a document starting where the
  // previous one did is that token. Two documents suffice to refuse a second one, a third to tell
  // a stuck second one from a real one.
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentMarks marks;
    YAML::Mark previous = YAML::Mark::null_mark(), second_node = YAML::Mark::null_mark();
    for (int documents = 0; documents < 3 && parser.HandleNextDocument(marks); ++documents) {
      if (documents > 0 && marks.start.pos == previous.pos) {
        const auto at = static_cast<std::size_t>(marks.start.pos);
        const std::string token = at < text.size() ? Printable(text.substr(at, 1)) : "end of text";
        throw fail(marks.start, token == ","
            ? fmt::format("a ',' at column {} where a value should begin: outside [ ] and {{ }} a value "
                          "cannot start with ','; quote it if it is part of the value", marks.start.column + 1)
            : fmt::format("'{}' at column {} cannot begin a value, and the YAML parser does not get past it",
                          token, marks.start.column + 1));
      }
      if (documents == 1) second_node = marks.first_node.is_null() ? marks.start : marks.first_node;
      previous = marks.start;
    }
    // yaml-cpp's Load keeps the first document and drops the rest without a word.
    if (!second_node.is_null())
      throw fail(second_node, "a second YAML document ('---'): one " + std::string(key.empty() ? "file" : "value") +
                                  " holds one document");
    return load();
  } catch (const YAML::DeepRecursion& e) {
    // yaml-cpp's message for this is "bad file". (Its depth counts parser levels: a few per list.)
    throw fail(e.mark, "lists or mappings nested too deep (beyond the YAML parser's depth limit)");
  } catch (const YAML::Exception& e) {
    throw fail(e.mark, fmt::format(key.empty() ? "YAML syntax error: {}" : "value is not valid YAML: {}", e.msg));
  }
}

/// The text of the file `path`, checked to be UTF-8.
std::string ReadYamlText(const std::string& path, const std::string& referenced_from, const std::string& key) {
  if (const std::string why = Utf8Problem(path); !why.empty())
    throw ConfigError(referenced_from.empty() ? Printable(path) : referenced_from, 0, key,
                      fmt::format("the file name '{}' is not valid UTF-8 (it is written into JSON outputs)", Printable(path)));
  std::string text;
  try {
    text = ReadInputFile(path);
  } catch (const ConfigError& e) {
    if (referenced_from.empty()) throw;
    throw ConfigError(referenced_from, 0, key, e.what());
  }
  // YAML is Unicode text, and names and values end up in JSON (metrics.json, sweep.json), which
  // holds only UTF-8: refuse other bytes here, where the file and the line are known.
  if (const std::size_t bad = InvalidUtf8Offset(text); bad != std::string_view::npos) {
    const auto line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(bad), '\n'));
    const std::size_t line_start = text.rfind('\n', bad == 0 ? 0 : bad - 1);
    const std::size_t column = line_start == std::string::npos || bad == 0 ? bad + 1 : bad - line_start;
    std::string at;
    try {
      at = NonUtf8Key(YAML::Load(text), "").value_or("");
    } catch (const YAML::Exception&) {  // the key is a courtesy; file and line say where
    }
    throw ConfigError(Printable(path), line, at,
                      fmt::format("invalid UTF-8 (byte 0x{:02X} at column {}): the file must be UTF-8 text",
                                  static_cast<unsigned char>(text[bad]), column));
  }
  return text;
}


}  // namespace

namespace yaml {

// ---- Node ----

Node Node::MakeNull(Mark m) {
  Node n;
  n.type_ = Type::kNull;
  n.mark_ = m;
  return n;
}

Node Node::MakeScalar(std::string text, std::string tag, Mark m) {
  Node n;
  n.type_ = Type::kScalar;
  n.text_ = std::move(text);
  n.tag_ = std::move(tag);
  n.mark_ = m;
  return n;
}

Node Node::MakeSequence(Style style, Mark m, std::string tag) {
  Node n;
  n.type_ = Type::kSequence;
  n.tag_ = std::move(tag);
  n.style_ = style;
  n.mark_ = m;
  return n;
}

Node Node::MakeMap(Style style, Mark m, std::string tag) {
  Node n;
  n.type_ = Type::kMap;
  n.tag_ = std::move(tag);
  n.style_ = style;
  n.mark_ = m;
  return n;
}

namespace {
const Node& Undefined() {
  static const Node undefined;
  return undefined;
}
}  // namespace

const std::vector<Node>& Node::items() const {
  static const std::vector<Node> none;
  return children_ ? children_->items : none;
}

const std::vector<Node::Entry>& Node::entries() const {
  static const std::vector<Entry> none;
  return children_ ? children_->entries : none;
}

Node::Node(const Node& other)
    : type_(other.type_), text_(other.text_), tag_(other.tag_), style_(other.style_), mark_(other.mark_),
      children_(other.children_) {
  if (children_) children_->shared.store(true, std::memory_order_relaxed);
}

Node& Node::operator=(const Node& other) {
  if (this != &other) *this = Node(other);
  return *this;
}

Node::Children& Node::OwnChildren() {
  if (!children_) {
    children_ = std::make_shared<Children>();
  } else if (children_->shared.load(std::memory_order_relaxed)) {
    // Copied, one level: the copy's items and entries share what is below them.
    auto own = std::make_shared<Children>();
    own->items = children_->items;
    own->entries = children_->entries;
    children_ = std::move(own);
  }
  return *children_;
}

std::size_t Node::size() const {
  if (IsSequence()) return items().size();
  if (IsMap()) return entries().size();
  return 0;
}

const Node& Node::Item(std::size_t i) const {
  return IsSequence() && i < items().size() ? items()[i] : Undefined();
}

const Node& Node::operator[](std::string_view key) const {
  if (IsMap())
    for (const Entry& e : entries())
      if (e.key.IsScalar() && e.key.Scalar() == key) return e.value;
  return Undefined();
}

Node* Node::Find(const std::string& key) {
  if (!IsMap()) return nullptr;
  const std::vector<Entry>& shared = entries();
  for (std::size_t i = 0; i < shared.size(); ++i)
    if (shared[i].key.IsScalar() && shared[i].key.Scalar() == key) return &OwnChildren().entries[i].value;
  return nullptr;
}

Node& Node::Set(const std::string& key, Node value) {
  if (!IsMap()) *this = MakeMap();
  if (Node* existing = Find(key)) return *existing = std::move(value);
  std::vector<Entry>& entries = OwnChildren().entries;
  entries.push_back(Entry{MakeScalar(key, "?"), std::move(value)});
  return entries.back().value;
}

void Node::Append(Node item) { OwnChildren().items.push_back(std::move(item)); }

void Node::Append(Node key, Node value) { OwnChildren().entries.push_back(Entry{std::move(key), std::move(value)}); }

std::string JoinKey(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

std::string Show(const Node& n) {
  if (n.IsScalar()) return fmt::format("'{}'", n.Scalar());
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

namespace {

Mark ToMark(const YAML::Mark& m) { return Mark{m.pos, m.line, m.column}; }

Style ToStyle(YAML::EmitterStyle::value s) {
  return s == YAML::EmitterStyle::Flow ? Style::kFlow : s == YAML::EmitterStyle::Block ? Style::kBlock : Style::kDefault;
}

std::size_t CountNodes(const Node& n) {
  std::size_t count = 1;
  for (const Node& item : n.items()) count += CountNodes(item);
  for (const Node::Entry& e : n.entries()) count += CountNodes(e.key) + CountNodes(e.value);
  return count;
}

/// Builds the tree from the parser's events (what yaml-cpp's own NodeBuilder does for YAML::Load),
/// refusing what no mambosim file may hold: duplicate keys, non-scalar keys, an alias inside the
/// node it names, and aliases that expand beyond kMaxAliasExpansion values.
class TreeBuilder : public YAML::EventHandler {
 public:
  TreeBuilder(const std::string& origin, const std::string& key) : origin_(origin), key_(key) {}

  Node root = Node::MakeNull();

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t anchor) override { Complete(Node::MakeNull(ToMark(m)), anchor); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t anchor) override {
    const auto it = anchors_.find(anchor);
    // The parser has checked the anchor exists: if it is not complete, it is a collection still open.
    if (it == anchors_.end()) Fail(ToMark(m), "a YAML alias (*name) inside the node it names: the value would contain itself");
    expanded_ += it->second.second;
    if (expanded_ > kMaxAliasExpansion)
      Fail(ToMark(m), fmt::format("YAML aliases (*name) expand to more than {} values", kMaxAliasExpansion));
    Node copy = it->second.first;
    Complete(std::move(copy), YAML::NullAnchor);
  }
  void OnScalar(const YAML::Mark& m, const std::string& tag, YAML::anchor_t anchor, const std::string& value) override {
    Complete(Node::MakeScalar(value, tag, ToMark(m)), anchor);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string& tag, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value style) override {
    Open(Node::MakeSequence(ToStyle(style), ToMark(m), tag), anchor);
  }
  void OnSequenceEnd() override { Close(); }
  void OnMapStart(const YAML::Mark& m, const std::string& tag, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value style) override {
    Open(Node::MakeMap(ToStyle(style), ToMark(m), tag), anchor);
  }
  void OnMapEnd() override { Close(); }

 private:
  struct Open_ {
    Node node;
    YAML::anchor_t anchor;
    std::string path;
    std::optional<Node> key;  // a mapping's key waiting for its value
  };

  [[noreturn]] void Fail(const Mark& m, const std::string& what, const std::string& path = "") const {
    const std::string at = path.empty() ? CurrentPath() : path;
    if (key_.empty()) throw ConfigError(origin_, m.is_null() ? 0 : m.line + 1, at, what);
    throw ConfigError(origin_, 0, key_, at.empty() ? what : "at " + at + ": " + what);
  }
  std::string CurrentPath() const {
    if (open_.empty()) return "";
    const Open_& top = open_.back();
    if (top.node.IsSequence()) return fmt::format("{}[{}]", top.path, top.node.size());
    return top.key ? JoinKey(top.path, top.key->Scalar()) : top.path;
  }
  void Open(Node node, YAML::anchor_t anchor) {
    const std::string path = CurrentPath();
    if (!open_.empty() && open_.back().node.IsMap() && !open_.back().key)
      Fail(node.mark(), fmt::format("expected a key name, got {}", Show(node)));
    open_.push_back(Open_{std::move(node), anchor, path, std::nullopt});
  }
  void Close() {
    Open_ done = std::move(open_.back());
    open_.pop_back();
    Complete(std::move(done.node), done.anchor);
  }
  void Complete(Node node, YAML::anchor_t anchor) {
    if (anchor != YAML::NullAnchor) anchors_[anchor] = {node, CountNodes(node)};
    if (open_.empty()) {
      root = std::move(node);
      return;
    }
    Open_& top = open_.back();
    if (top.node.IsSequence()) {
      top.node.Append(std::move(node));
    } else if (!top.key) {
      const Mark m = node.mark();
      if (!node.IsScalar()) Fail(m, fmt::format("expected a key name, got {}", Show(node)));
      if (top.node[node.Scalar()].IsDefined()) Fail(m, "key given twice", JoinKey(top.path, node.Scalar()));
      top.key = std::move(node);
    } else {
      top.node.Append(std::move(*top.key), std::move(node));
      top.key.reset();
    }
  }

  const std::string& origin_;
  const std::string& key_;
  std::vector<Open_> open_;
  std::map<YAML::anchor_t, std::pair<Node, std::size_t>> anchors_;
  std::size_t expanded_ = 0;
};

Node BuildTree(const std::string& text, const std::string& origin, const std::string& key) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  TreeBuilder builder(origin, key);
  parser.HandleNextDocument(builder);
  return std::move(builder.root);
}

YAML::Node ToYamlCpp(const Node& n) {
  switch (n.type()) {
    case Node::Type::kUndefined:
    case Node::Type::kNull: return YAML::Node(YAML::NodeType::Null);
    case Node::Type::kScalar: {
      YAML::Node s(n.Scalar());
      s.SetTag(n.Tag());
      return s;
    }
    case Node::Type::kSequence:
    case Node::Type::kMap: {
      YAML::Node c(n.IsMap() ? YAML::NodeType::Map : YAML::NodeType::Sequence);
      c.SetTag(n.Tag());
      c.SetStyle(n.style() == Style::kFlow    ? YAML::EmitterStyle::Flow
                 : n.style() == Style::kBlock ? YAML::EmitterStyle::Block
                                              : YAML::EmitterStyle::Default);
      for (const Node& item : n.items()) c.push_back(ToYamlCpp(item));
      for (const Node::Entry& e : n.entries()) c.force_insert(ToYamlCpp(e.key), ToYamlCpp(e.value));
      return c;
    }
  }
  return YAML::Node();
}

}  // namespace

namespace {
/// Whether `text` is a decimal number and nothing else: [+-]digits[.digits][(e|E)[+-]digits], no
/// blank. Such a text is one plain scalar to YAML (none of its characters can begin an indicator,
/// a '-' needs a blank after it to start a list item), so the parser's whole document is that
/// scalar at the first position: what a sweep's or a --set number parses to, 1 % of a sweep
/// run's set-up through yaml-cpp's scanner (two passes, see ParseOneDocument).
bool IsPlainDecimal(const std::string& text) {
  std::size_t i = 0;
  const std::size_t n = text.size();
  const auto digits = [&] {
    const std::size_t from = i;
    while (i < n && text[i] >= '0' && text[i] <= '9') ++i;
    return i > from;
  };
  if (i < n && (text[i] == '+' || text[i] == '-')) ++i;
  if (!digits()) return false;
  if (i < n && text[i] == '.') {
    ++i;
    if (!digits()) return false;
  }
  if (i < n && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < n && (text[i] == '+' || text[i] == '-')) ++i;
    if (!digits()) return false;
  }
  return i == n;
}
}  // namespace

Node ParseDocument(const std::string& text, const std::string& origin, const std::string& key) {
  // The node yaml-cpp makes of it: a plain scalar ("?"), at position 0 of line 0 (test_yaml
  // compares every field with the parser's for the same number followed by a line break).
  if (IsPlainDecimal(text)) return Node::MakeScalar(text, "?", Mark{0, 0, 0});
  return ParseOneDocument(text, origin, key, [&] { return BuildTree(text, origin, key); });
}

Node LoadFile(const std::string& path, const std::string& referenced_from, const std::string& key) {
  return ParseDocument(ReadYamlText(path, referenced_from, key), Printable(path));
}

std::vector<std::pair<std::string, std::string>> FlattenFile(const std::string& path) {
  std::vector<std::pair<std::string, std::string>> out;
  std::function<void(const std::string&, const Node&)> walk = [&](const std::string& key, const Node& n) {
    if (n.IsMap()) {
      for (const auto& kv : n.entries()) walk(JoinKey(key, kv.key.Scalar()), kv.value);
      return;
    }
    out.emplace_back(key, FlowText(n));
  };
  walk("", LoadFile(path));
  return out;
}

std::string FlowText(const Node& n) {
  YAML::Emitter e;
  e << YAML::Flow << ToYamlCpp(n);
  return e.c_str();
}

// ---- The scalar rules ----

namespace {

// A plain scalar (no quotes, no tag), or one tagged as YAML's own `kind` ("int", "float", "bool"):
// a quoted number is a string, and so is `!!str 1.0`; `!custom 1.0` is not a number either.
bool PlainOrTagged(const Node& n, std::initializer_list<const char*> kinds) {
  if (!n.IsScalar()) return false;
  if (n.Tag() == "?") return true;
  for (const char* kind : kinds)
    if (n.Tag() == std::string("tag:yaml.org,2002:") + kind) return true;
  return false;
}

// Decimal text only: [+-] digits [. digits] [e [+-] digits] (either side of the point may be
// empty, not both). strtod also reads hexadecimal (0x10, 0x1p3), "inf", "nan" and "infinity".
bool IsDecimalNumber(const std::string& s) {
  std::size_t i = 0;
  const auto digits = [&] {
    const std::size_t from = i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
    return i - from;
  };
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t mantissa = digits();
  if (i < s.size() && s[i] == '.') {
    ++i;
    mantissa += digits();
  }
  if (mantissa == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == s.size();
}

}  // namespace

bool ParseNumberText(const Node& n, double& v) {
  if (!PlainOrTagged(n, {"int", "float"})) return false;
  const std::string& s = n.Scalar();
  char* end = nullptr;
  if (IsDecimalNumber(s)) {
    v = std::strtod(s.c_str(), &end);
    return end == s.c_str() + s.size();
  }
  // YAML's spellings of infinity and NaN parse, for callers to refuse as non-finite.
  static const std::vector<std::string> kInfinity{".inf", "+.inf", ".Inf", "+.Inf", ".INF", "+.INF"};
  static const std::vector<std::string> kMinusInfinity{"-.inf", "-.Inf", "-.INF"};
  static const std::vector<std::string> kNan{".nan", ".NaN", ".NAN"};
  const auto in = [&s](const std::vector<std::string>& names) { return std::find(names.begin(), names.end(), s) != names.end(); };
  if (in(kInfinity)) v = HUGE_VAL;
  else if (in(kMinusInfinity)) v = -HUGE_VAL;
  else if (in(kNan)) v = std::nan("");
  else return false;
  return true;
}

bool ParseFiniteNumber(const Node& n, double& v) { return ParseNumberText(n, v) && std::isfinite(v); }

bool ParseSeed(const Node& n, std::uint64_t& v) {
  if (!PlainOrTagged(n, {"int"})) return false;
  std::string s = n.Scalar();
  if (!s.empty() && s.front() == '+') s.erase(0, 1);
  if (s.empty() || s.size() > 20 || (s.size() > 1 && s.front() == '0')) return false;
  if (!std::all_of(s.begin(), s.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); })) return false;
  // 20 digits can exceed 2^64 − 1 = 18446744073709551615: compare as text.
  if (s.size() == 20 && s > "18446744073709551615") return false;
  v = std::strtoull(s.c_str(), nullptr, 10);
  return true;
}

bool ParseBool(const Node& n, bool& v) {
  if (!PlainOrTagged(n, {"bool"})) return false;
  if (n.Scalar() == "true") v = true;
  else if (n.Scalar() == "false") v = false;
  else return false;
  return true;
}

// ---- Reader ----

void Reader::Fail(const Node& at, const std::string& key, const std::string& msg) const {
  throw ConfigError(file_, at.Line(), key, msg);
}

void Reader::RejectAnchorsAndAliases(const std::string& why) const {
  struct Handler : YAML::EventHandler {
    int line = 0;
    void Note(const YAML::Mark& m, YAML::anchor_t anchor) {
      if (anchor != YAML::NullAnchor && line == 0) line = m.line + 1;
    }
    void OnDocumentStart(const YAML::Mark&) override {}
    void OnDocumentEnd() override {}
    void OnNull(const YAML::Mark& m, YAML::anchor_t a) override { Note(m, a); }
    void OnAlias(const YAML::Mark& m, YAML::anchor_t) override {
      if (line == 0) line = m.line + 1;
    }
    void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t a, const std::string&) override { Note(m, a); }
    void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t a, YAML::EmitterStyle::value) override {
      Note(m, a);
    }
    void OnSequenceEnd() override {}
    void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t a, YAML::EmitterStyle::value) override {
      Note(m, a);
    }
    void OnMapEnd() override {}
  } handler;
  std::istringstream in(ReadInputFile(file_));
  YAML::Parser parser(in);
  parser.HandleNextDocument(handler);  // LoadFile() has parsed it already: no syntax error here
  if (handler.line > 0) throw ConfigError(file_, handler.line, "", "YAML anchors and aliases (&name, *name) are not " + why);
}

namespace {
std::string JoinList(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}
}  // namespace

std::vector<Reader::Field> Reader::Entries(const Node& map, const std::string& path,
                                           const std::vector<std::string>& known) const {
  if (!map.IsMap()) Fail(map, path, fmt::format("expected a mapping of keys, got {}", Show(map)));
  std::vector<Field> out;
  for (const Node::Entry& e : map.entries()) {
    const std::string& k = e.key.Scalar();
    if (!known.empty() && std::find(known.begin(), known.end(), k) == known.end())
      Fail(e.key, JoinKey(path, k), fmt::format("unknown key (known here: {})", JoinList(known, ", ")));
    out.push_back(Field{k, e.value});
  }
  return out;
}

std::string Reader::String(const Node& n, const std::string& key) const {
  if (!n.IsScalar() || n.Scalar().empty()) Fail(n, key, fmt::format("expected a string, got {}", Show(n)));
  return n.Scalar();
}

std::string Reader::InputFile(const Node& n, const std::string& key) const {
  const std::string file = (std::filesystem::path(file_).parent_path() / String(n, key)).lexically_normal().string();
  if (const std::string why = RegularFileProblem(file); !why.empty())
    Fail(n, key, fmt::format("cannot open '{}': {}", Printable(file), why));
  return file;
}

double Reader::Number(const Node& n, const std::string& key) const {
  double v = 0.0;
  if (!ParseFiniteNumber(n, v)) Fail(n, key, fmt::format("expected a finite number, got {}", Show(n)));
  return v;
}

long long Reader::Integer(const Node& n, const std::string& key, long long lo, long long hi) const {
  double v = 0.0;
  if (!ParseFiniteNumber(n, v) || v != std::floor(v) || v < static_cast<double>(lo) || v > static_cast<double>(hi))
    Fail(n, key, fmt::format("expected an integer in [{}, {}], got {}", lo, hi, Show(n)));
  return static_cast<long long>(v);
}

std::uint64_t Reader::Seed(const Node& n, const std::string& key) const {
  std::uint64_t v = 0;
  if (!ParseSeed(n, v))
    Fail(n, key, fmt::format("expected a non-negative integer (decimal digits, at most 2^64 - 1), got {}", Show(n)));
  return v;
}

bool Reader::Bool(const Node& n, const std::string& key) const {
  bool v = false;
  if (!ParseBool(n, v)) Fail(n, key, fmt::format("expected true or false, got {}", Show(n)));
  return v;
}

void Reader::CheckKey(const Node& at, const std::string& key, const std::string& path) const {
  bool ok = !key.empty() && key.front() != '.' && key.back() != '.' && key.find("..") == std::string::npos;
  for (char c : key) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.');
  if (!ok) Fail(at, path, "expected a dotted config key (e.g. vehicle.mass) or controller");
}

namespace {
bool IsIntegerText(const std::string& s) {
  std::size_t i = (!s.empty() && (s[0] == '-' || s[0] == '+')) ? 1 : 0;
  if (i == s.size()) return false;
  for (; i < s.size(); ++i)
    if (!std::isdigit(static_cast<unsigned char>(s[i]))) return false;
  return true;
}
}  // namespace

std::string Reader::ValueText(const Node& n, const std::string& key) const {
  if (n.IsSequence()) {
    std::vector<std::string> items;
    for (std::size_t i = 0; i < n.size(); ++i) items.push_back(ValueText(n[i], fmt::format("{}[{}]", key, i)));
    return "[" + JoinList(items, ", ") + "]";
  }
  if (n.IsMap()) {  // a mapping value: its keys set below `key` (flattened by RunLoadOptions)
    std::vector<std::string> items;
    for (const auto& [k, v] : Entries(n, key)) {
      CheckKey(v, k, key + "." + k);
      items.push_back(k + ": " + ValueText(v, key + "." + k));
    }
    if (items.empty()) Fail(n, key, "expected a non-empty mapping");
    return "{" + JoinList(items, ", ") + "}";
  }
  if (!n.IsScalar()) Fail(n, key, fmt::format("expected a value (number, string, list or mapping), got {}", Show(n)));
  const std::string& s = n.Scalar();
  if (s.find_first_of("\r\n") != std::string::npos) {
    Fail(n, key, "expected a one-line value (journal.csv and summary.csv hold one run per line)");
  }
  if (n.IsQuoted()) {  // a string, re-quoted if plain YAML would read it differently
    const bool plain = !s.empty() && s.find_first_of(":#[]{},\"'\n\\") == std::string::npos &&
                       s.front() != ' ' && s.back() != ' ';
    if (plain) return s;
    std::string q = "\"";
    for (char c : s) q += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
    return q + "\"";
  }
  if (IsIntegerText(s)) return s.front() == '+' ? s.substr(1) : s;  // exact (seeds exceed 2^53)
  double v = 0.0;
  if (ParseFiniteNumber(n, v)) return FormatShortestString(v);  // the project's one number writer
  if (s.empty()) Fail(n, key, "expected a value, got nothing");
  return s;
}

}  // namespace yaml
}  // namespace mambosim
