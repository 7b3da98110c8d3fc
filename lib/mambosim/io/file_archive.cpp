#include <mambosim/io/file_archive.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include <mambosim/io/bounds_text.h>
#include <mambosim/io/config_error.h>
#include <mambosim/io/number_format.h>

namespace mambosim {
namespace {

std::string Names(const std::vector<const char*>& names) {
  std::string all;
  for (const char* n : names) all += (all.empty() ? "" : ", ") + std::string(n);
  return all;
}

}  // namespace

// ---- FileReader ----

FileReader::FileReader(const yaml::Reader& reader, const yaml::Node& node, std::string path)
    : reader_(reader), node_(node), path_(std::move(path)) {
  if (!node_.IsMap()) reader_.Fail(node_, path_, fmt::format("expected a mapping of keys, got {}", yaml::Show(node_)));
}

const yaml::Node* FileReader::Take(const char* key, bool required, const Doc& doc) {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.emplace_back(key);
  const yaml::Node& n = node_[key];
  if (n.IsDefined()) return &n;
  if (required && missing_.empty()) {
    missing_ = Join(key);
    missing_why_ = *doc.text ? fmt::format("missing required key ({})", doc.text) : "missing required key";
  }
  return nullptr;
}

void FileReader::Number(const char* key, double& v, const Bounds& b, bool required, const Doc& doc) {
  const yaml::Node* n = Take(key, required, doc);
  if (!n) return;
  const double x = reader_.Number(*n, Join(key));
  if (!b.Contains(x)) reader_.Fail(*n, Join(key), fmt::format("expected {}, got {}", DescribeBounds(b), n->Scalar()));
  v = x;
}

void FileReader::Integer(const char* key, int& v, int lo, int hi, bool required, const Doc& doc) {
  long long x = v;
  Long(key, x, lo, hi, required, doc);
  v = static_cast<int>(x);
}

void FileReader::Long(const char* key, long long& v, long long lo, long long hi, bool required, const Doc& doc) {
  const yaml::Node* n = Take(key, required, doc);
  if (n) v = reader_.Integer(*n, Join(key), lo, hi);
}

void FileReader::Bool(const char* key, bool& v, bool required, const Doc& doc) {
  const yaml::Node* n = Take(key, required, doc);
  if (n) v = reader_.Bool(*n, Join(key));
}

void FileReader::Numbers(const char* key, std::vector<double>& v, const std::vector<Bounds>& items, bool required,
                         const Doc& doc) {
  const yaml::Node* n = Take(key, required, doc);
  if (!n) return;
  if (!n->IsSequence() || n->size() != items.size())
    reader_.Fail(*n, Join(key),
                 fmt::format("expected a list of {} numbers, got {}", items.size(),
                             n->IsSequence() ? std::to_string(n->size()) + " items" : "no list"));
  v.clear();
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string path = fmt::format("{}[{}]", Join(key), i);
    const double x = reader_.Number((*n)[i], path);
    if (!items[i].Contains(x))
      reader_.Fail((*n)[i], path, fmt::format("expected {}, got {}", DescribeBounds(items[i]), (*n)[i].Scalar()));
    v.push_back(x);
  }
}

void FileReader::Integers(const char* key, std::vector<long long>& v, std::size_t count, long long lo, long long hi,
                          bool required, const Doc& doc) {
  const yaml::Node* n = Take(key, required, doc);
  if (!n) return;
  if (!n->IsSequence() || n->size() != count)
    reader_.Fail(*n, Join(key),
                 fmt::format("expected a list of {} numbers, got {}", count,
                             n->IsSequence() ? std::to_string(n->size()) + " items" : "no list"));
  v.clear();
  for (std::size_t i = 0; i < count; ++i) v.push_back(reader_.Integer((*n)[i], fmt::format("{}[{}]", Join(key), i), lo, hi));
}

void FileReader::Strings(const char* key, std::vector<std::string>& v, std::size_t count, bool required,
                         const Doc& doc) {
  const yaml::Node* n = Take(key, required, doc);
  if (!n) return;
  if (!n->IsSequence() || n->size() != count)
    reader_.Fail(*n, Join(key),
                 fmt::format("expected a list of {} names, got {}", count,
                             n->IsSequence() ? std::to_string(n->size()) + " items" : yaml::Show(*n)));
  v.clear();
  for (std::size_t i = 0; i < count; ++i) v.push_back(reader_.String((*n)[i], fmt::format("{}[{}]", Join(key), i)));
}

void FileReader::NumberOrNumbers(const char* key, std::vector<double>& v, std::size_t count, const Bounds& b,
                                 bool required, const Doc& doc) {
  const yaml::Node* n = Take(key, required, doc);
  if (!n) return;
  if (!n->IsSequence()) {
    double x = 0.0;
    Number(key, x, b, true, doc);
    v.assign(count, x);
    return;
  }
  if (n->size() != count)
    reader_.Fail(*n, Join(key), fmt::format("expected a number or a list of {} numbers, got {} items", count, n->size()));
  Numbers(key, v, std::vector<Bounds>(count, b), true, doc);
}

void FileReader::Vec3(const char* key, Vector3d& v, const Bounds& b, bool required, const Doc& doc) {
  std::vector<double> x;
  Numbers(key, x, {b, b, b}, required, doc);
  if (!x.empty()) v = Vector3d(x[0], x[1], x[2]);
}

void FileReader::String(const char* key, std::string& v, bool required, const Doc& doc) {
  const yaml::Node* n = Take(key, required, doc);
  if (n) v = reader_.String(*n, Join(key));
}

void FileReader::Choice(const char* key, std::size_t& index, const std::vector<const char*>& names, bool required,
                        const Doc& doc) {
  const yaml::Node* n = Take(key, required, doc);
  if (!n) return;
  const std::string s = reader_.String(*n, Join(key));
  for (std::size_t i = 0; i < names.size(); ++i)
    if (s == names[i]) {
      index = i;
      return;
    }
  reader_.Fail(*n, Join(key), fmt::format("unknown value '{}' (known: {})", s, Names(names)));
}

void FileReader::Path(const char* key, std::string& v, bool required, const Doc& doc) {
  const yaml::Node* n = Take(key, required, doc);
  if (n) v = reader_.InputFile(*n, Join(key));
}

void FileReader::NumberMap(const char* key, std::map<std::string, double>& v, const Bounds& b, bool required,
                           const Doc& doc) {
  const yaml::Node* n = Take(key, required, doc);
  if (!n) return;
  FileReader sub(reader_, *n, Join(key));
  v.clear();
  sub.Keys({}, [&](const std::string& k) { sub.Number(k.c_str(), v[k], b); });
}

void FileReader::OptionalNumber(const char* key, std::optional<double>& v, const Bounds& b, const Doc& doc) {
  const yaml::Node* n = Take(key, false, doc);
  if (!n) return;
  if (n->IsNull()) {
    v.reset();
    return;
  }
  double x = 0.0;
  Number(key, x, b, true, doc);
  v = x;
}

void FileReader::OptionalVec3(const char* key, std::optional<Vector3d>& v, const Bounds& b, const Doc& doc) {
  const yaml::Node* n = Take(key, false, doc);
  if (!n) return;
  if (n->IsNull()) {
    v.reset();
    return;
  }
  Vector3d x;
  Vec3(key, x, b, true, doc);
  v = x;
}

void FileReader::UInt64(const char* key, std::uint64_t& v, bool required, const Doc& doc) {
  const yaml::Node* n = Take(key, required, doc);
  if (n) v = reader_.Seed(*n, Join(key));
}

void FileReader::Angle(const char* key, double& radians, const Bounds& b, bool required, const Doc& doc) {
  double degrees = std::numeric_limits<double>::quiet_NaN();  // stays NaN without the key
  Number(key, degrees, b, required, doc);
  if (!std::isnan(degrees)) radians = degrees * kRadiansPerDegree;
}

void FileReader::NumberList(const char* key, std::vector<double>& v, const Bounds& b, bool required, const Doc& doc) {
  const yaml::Node* n = Take(key, required, doc);
  if (!n) return;
  if (!n->IsSequence()) reader_.Fail(*n, Join(key), fmt::format("expected a list of numbers, got {}", yaml::Show(*n)));
  Numbers(key, v, std::vector<Bounds>(n->size(), b), required, doc);
}

void FileReader::AngleList(const char* key, std::vector<double>& radians, const Bounds& b, bool required,
                           const Doc& doc) {
  std::vector<double> degrees;
  const bool given = node_[key].IsDefined();
  NumberList(key, degrees, b, required, doc);
  if (!given) return;
  radians.clear();
  for (const double d : degrees) radians.push_back(d * kRadiansPerDegree);
}

void FileReader::Vec3List(const char* key, std::vector<Vector3d>& v, bool required, const Doc& doc) {
  const yaml::Node* n = Take(key, required, doc);
  if (!n) return;
  if (!n->IsSequence())
    reader_.Fail(*n, Join(key), fmt::format("expected a list of [x, y, z] points, got {}", yaml::Show(*n)));
  v.clear();
  for (std::size_t i = 0; i < n->size(); ++i) {
    const yaml::Node& p = (*n)[i];
    const std::string path = fmt::format("{}[{}]", Join(key), i);
    if (!p.IsSequence() || p.size() != 3) reader_.Fail(p, path, fmt::format("expected [x, y, z], got {}", yaml::Show(p)));
    v.emplace_back(reader_.Number(p[0], path + "[0]"), reader_.Number(p[1], path + "[1]"), reader_.Number(p[2], path + "[2]"));
  }
}

void FileReader::Section(const char* key, const std::function<void(Archive&)>& visit, bool required, const Doc& doc) {
  const yaml::Node* n = Take(key, required, doc);
  if (!n) return;
  FileReader sub(reader_, *n, Join(key));
  visit(sub);
  sub.Finish();
}

bool FileReader::Visits(const char* key, bool) {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.emplace_back(key);
  return node_[key].IsDefined();
}

void FileReader::Check(bool ok, const char* key, const std::string& message) {
  if (ok || broken_) return;
  const yaml::Node& n = *key ? node_[key] : node_;
  broken_.emplace(Broken{n.IsDefined() ? n.Line() : node_.Line(), *key ? Join(key) : path_, message});
}

void FileReader::Value(const char* key, std::string& text, bool required, const Doc& doc) {
  const yaml::Node* n = Take(key, required, doc);
  if (n) text = reader_.ValueText(*n, Join(key));
}

void FileReader::Values(const char* key, std::vector<std::string>& texts, bool required, const Doc& doc) {
  const yaml::Node* n = Take(key, required, doc);
  if (!n) return;
  if (!n->IsSequence() || n->size() == 0)
    reader_.Fail(*n, Join(key), fmt::format("expected a non-empty list of values, got {}",
                                            n->IsSequence() ? "an empty list" : yaml::Show(*n)));
  texts.clear();
  for (std::size_t i = 0; i < n->size(); ++i) texts.push_back(reader_.ValueText((*n)[i], fmt::format("{}[{}]", Join(key), i)));
}

void FileReader::Keys(const std::vector<const char*>&, const std::function<void(const std::string&)>& each) {
  for (const yaml::Node::Entry& e : node_.entries()) each(e.key.Scalar());
}

void FileReader::ConfigKey(const std::string& key) const { reader_.CheckKey(node_[key], key, Join(key)); }

int FileReader::Line(const std::string& key) const { return key.empty() ? node_.Line() : node_[key].Line(); }

int FileReader::Line(const std::string& key, std::size_t i) const {
  const yaml::Node& n = node_[key];
  return n.IsSequence() && i < n.size() ? n[i].Line() : n.Line();
}

void FileReader::Finish() const {
  for (const yaml::Node::Entry& e : node_.entries()) {
    const std::string& k = e.key.Scalar();
    if (std::find(known_.begin(), known_.end(), k) != known_.end()) continue;
    std::string all;
    for (const auto& s : known_) all += (all.empty() ? "" : ", ") + s;
    reader_.Fail(e.key, Join(k), fmt::format("unknown key (known here: {})", all));
  }
  if (!missing_.empty()) reader_.Fail(node_, missing_, missing_why_);
  if (broken_) throw ConfigError(reader_.file(), broken_->line, broken_->key, broken_->message);
}

// ---- FileDocumenter ----

void FileDocumenter::Add(const char* key, std::string kind, std::string default_value, std::string allowed,
                         const Doc& doc) {
  rows_.push_back({yaml::JoinKey(path_, key), std::move(kind), std::move(default_value), std::move(allowed), doc.unit,
                   doc.text});
}

void FileDocumenter::AddSection(const char* key, bool required, const Doc& doc) {
  rows_.push_back({yaml::JoinKey(path_, key), "section", required ? "required" : "", "", doc.unit, doc.text, true});
}

void FileDocumenter::Number(const char* key, double& v, const Bounds& b, bool required, const Doc& doc) {
  Add(key, "number", required ? "required" : FormatShortestString(v), AllowedBounds(b), doc);
}
void FileDocumenter::Integer(const char* key, int& v, int lo, int hi, bool required, const Doc& doc) {
  long long x = v;
  Long(key, x, lo, hi, required, doc);
}
void FileDocumenter::Long(const char* key, long long& v, long long lo, long long hi, bool required, const Doc& doc) {
  // A default outside [lo, hi] stands for one derived elsewhere, which the doc line names.
  Add(key, "integer", required ? "required" : (v >= lo && v <= hi ? std::to_string(v) : ""), fmt::format("[{}, {}]", lo, hi),
      doc);
}
void FileDocumenter::Bool(const char* key, bool& v, bool required, const Doc& doc) {
  Add(key, "bool", required ? "required" : (v ? "true" : "false"), "true, false", doc);
}
void FileDocumenter::Numbers(const char* key, std::vector<double>&, const std::vector<Bounds>& items, bool required,
                             const Doc& doc) {
  std::string allowed;
  for (const Bounds& b : items) allowed += (allowed.empty() ? "" : "; ") + AllowedBounds(b);
  Add(key, fmt::format("{} numbers", items.size()), required ? "required" : "", allowed, doc);
}
void FileDocumenter::Integers(const char* key, std::vector<long long>&, std::size_t count, long long lo, long long hi,
                              bool required, const Doc& doc) {
  Add(key, count ? fmt::format("{} integers", count) : "list of integers", required ? "required" : "",
      fmt::format("[{}, {}]", lo, hi), doc);
}
void FileDocumenter::Strings(const char* key, std::vector<std::string>&, std::size_t count, bool required,
                             const Doc& doc) {
  Add(key, count ? fmt::format("{} strings", count) : "list of strings", required ? "required" : "", "non-empty", doc);
}
void FileDocumenter::NumberOrNumbers(const char* key, std::vector<double>&, std::size_t count, const Bounds& b,
                                     bool required, const Doc& doc) {
  Add(key, count ? fmt::format("number or {} numbers", count) : "number or list of numbers", required ? "required" : "",
      AllowedBounds(b), doc);
}
void FileDocumenter::Vec3(const char* key, Vector3d& v, const Bounds& b, bool required, const Doc& doc) {
  Add(key, "[x, y, z]", required ? "required" : FlowList({v.x(), v.y(), v.z()}), AllowedBounds(b), doc);
}
void FileDocumenter::String(const char* key, std::string& v, bool required, const Doc& doc) {
  Add(key, "string", required ? "required" : (v.empty() ? "" : "\"" + v + "\""), "non-empty", doc);
}
void FileDocumenter::Choice(const char* key, std::size_t& index, const std::vector<const char*>& names, bool required,
                            const Doc& doc) {
  Add(key, "choice", required || index >= names.size() ? "required" : names[index], Names(names), doc);
}
void FileDocumenter::Path(const char* key, std::string&, bool required, const Doc& doc) {
  Add(key, "file", required ? "required" : "", "an existing file, relative to this one", doc);
}
void FileDocumenter::NumberMap(const char* key, std::map<std::string, double>&, const Bounds& b, bool required,
                               const Doc& doc) {
  Add(key, "name: number, …", required ? "required" : "{}", AllowedBounds(b), doc);
}
void FileDocumenter::OptionalNumber(const char* key, std::optional<double>& v, const Bounds& b, const Doc& doc) {
  Add(key, "number or ~", v ? FormatShortestString(*v) : "~", AllowedBounds(b), doc);
}
void FileDocumenter::OptionalVec3(const char* key, std::optional<Vector3d>& v, const Bounds& b, const Doc& doc) {
  Add(key, "[x, y, z] or ~", v ? FlowList({v->x(), v->y(), v->z()}) : "~", AllowedBounds(b), doc);
}
void FileDocumenter::UInt64(const char* key, std::uint64_t& v, bool required, const Doc& doc) {
  Add(key, "integer", required ? "required" : std::to_string(v), "[0, 2⁶⁴ − 1]", doc);
}
void FileDocumenter::Angle(const char* key, double& radians, const Bounds& b, bool required, const Doc& doc) {
  Add(key, "number", required ? "required" : FormatShortestString(DegreesOf(radians)), AllowedBounds(b), doc);
}
void FileDocumenter::NumberList(const char* key, std::vector<double>& v, const Bounds& b, bool required,
                                const Doc& doc) {
  Add(key, "list of numbers", required ? "required" : FlowList(v), AllowedBounds(b), doc);
}
void FileDocumenter::AngleList(const char* key, std::vector<double>& radians, const Bounds& b, bool required,
                               const Doc& doc) {
  std::vector<double> degrees;
  for (const double r : radians) degrees.push_back(DegreesOf(r));
  Add(key, "list of numbers", required ? "required" : FlowList(degrees), AllowedBounds(b), doc);
}
void FileDocumenter::Vec3List(const char* key, std::vector<Vector3d>& v, bool required, const Doc& doc) {
  std::string points;
  for (const Vector3d& p : v) points += (points.empty() ? "" : ", ") + FlowList({p.x(), p.y(), p.z()});
  Add(key, "list of [x, y, z]", required ? "required" : "[" + points + "]", "any numbers", doc);
}
void FileDocumenter::Section(const char* key, const std::function<void(Archive&)>& visit, bool required,
                             const Doc& doc) {
  AddSection(key, required, doc);
  FileDocumenter sub(rows_, yaml::JoinKey(path_, key));
  visit(sub);
}
void FileDocumenter::Value(const char* key, std::string&, bool required, const Doc& doc) {
  Add(key, "value", required ? "required" : "", "a number, string, list or mapping", doc);
}
void FileDocumenter::Values(const char* key, std::vector<std::string>&, bool required, const Doc& doc) {
  Add(key, "list of values", required ? "required" : "", "non-empty", doc);
}

std::string FileKeyTable(const std::vector<FileDocumenter::Row>& rows, const std::string& prefix) {
  auto cell = [](const std::string& s) {
    std::string out;
    for (const char ch : s) {
      if (ch == '|') out += "\\|";
      else if (ch == '<') out += "&lt;";
      else if (ch == '>') out += "&gt;";
      else out += ch;
    }
    return out;
  };
  std::string out = "| key | kind | default | allowed | unit | meaning |\n|---|---|---|---|---|---|\n";
  for (const FileDocumenter::Row& r : rows) {
    const std::string key = r.key.substr(std::min(prefix.size(), r.key.size()));
    if (r.section) {
      out += fmt::format("| `{}` | section | {} | | | {} |\n", key, r.default_value.empty() ? "optional" : "required",
                         cell(r.doc));
      continue;
    }
    const std::string shown =
        r.default_value == "required" ? "required" : (r.default_value.empty() ? "" : "`" + r.default_value + "`");
    out += fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", key, cell(r.kind), cell(shown), cell(r.allowed),
                       cell(r.unit), cell(r.doc));
  }
  return out;
}

}  // namespace mambosim
