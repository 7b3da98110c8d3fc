#include <mambosim/sweep/baseline.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string_view>

#include <fmt/format.h>

#include <mambosim/io/atomic_file.h>
#include <mambosim/io/text_file.h>
#include <mambosim/io/yaml.h>
#include <mambosim/io/file_archive.h>

namespace mambosim {
namespace fs = std::filesystem;

double BaselineMetric::Allowed() const {
  const double rel = rel_tol && value ? *rel_tol * std::abs(*value) : 0.0;
  return std::max(abs_tol.value_or(0.0), rel);
}

BaselineCase LoadBaseline(const std::string& path) {
  yaml::Reader r(path);
  const yaml::Node root = r.LoadFile();
  if (!root.IsMap()) r.Fail(root, "", "expected a mapping of keys (scenario, controller, overrides, metrics)");
  r.RejectAnchorsAndAliases("supported in baseline files: regress --update rewrites each value in place");
  BaselineCase c;
  c.file = path;
  c.name = fs::path(path).stem().string();
  FileReader a(r, root, "");
  VisitBaseline(a, c);
  a.Finish();
  return c;
}

std::vector<std::string> FindBaselineFiles(const std::vector<std::string>& paths) {
  std::vector<std::string> files;
  for (const auto& p : paths) {
    std::error_code ec;
    const fs::file_status st = fs::status(p, ec);
    if (st.type() == fs::file_type::directory) {
      // Every entry named *.yaml is a case, whatever it is: one that is not a readable regular
      // file (a dangling link, a FIFO, a directory, a link loop) is refused when LoadBaseline
      // reads it, as any other input file is (ReadInputFile), never skipped.
      std::vector<std::string> in_dir;
      fs::directory_iterator it(p, ec);
      for (; !ec && it != fs::directory_iterator(); it.increment(ec))
        if (it->path().extension() == ".yaml") in_dir.push_back(it->path().string());
      if (ec) throw ConfigError(Printable(p), 0, "", fmt::format("cannot read directory: {}", ec.message()));
      std::sort(in_dir.begin(), in_dir.end());
      if (in_dir.empty()) throw ConfigError(Printable(p), 0, "", "no baseline files (*.yaml) in this directory");
      files.insert(files.end(), in_dir.begin(), in_dir.end());
    } else {
      files.push_back(p);  // a file, or what cannot be one: ReadInputFile says why (ENOENT, ELOOP, a FIFO)
    }
  }
  return files;
}

CaseCheck CheckBaseline(const BaselineCase& c, const RunOutcome& outcome) {
  CaseCheck check;
  check.outcome = outcome;
  check.pass = RanToEnd(outcome.status);
  for (const auto& m : c.metrics) {
    MetricCheck mc;
    mc.metric = m.name;
    mc.baseline = m.value;
    mc.allowed = m.Allowed();
    mc.now = outcome.has_report ? FindMetric(m.name)->get(Numbers(outcome.report)) : std::numeric_limits<double>::quiet_NaN();
    const double delta = m.value ? mc.now - *m.value : std::numeric_limits<double>::quiet_NaN();
    mc.pass = RanToEnd(outcome.status) && m.value && std::isfinite(mc.now) &&
              (m.lower_is_better ? delta <= mc.allowed : std::abs(delta) <= mc.allowed);
    mc.improved = mc.pass && m.lower_is_better && delta < -mc.allowed;
    check.pass = check.pass && mc.pass;
    check.metrics.push_back(mc);
  }
  return check;
}

void CheckBaselineCase(const BaselineCase& c, const std::vector<std::string>& search_dirs) {
  const LoadOptions lo = BaseLoadOptions(c, search_dirs);
  try {
    (void)LoadScenario(c.scenario, lo);
  } catch (const ConfigError& e) {
    std::vector<SetEntry> entries;
    for (std::size_t i = 0; i < c.overrides.size(); ++i)
      entries.push_back({c.overrides[i].first, c.override_lines[i], "overrides." + c.overrides[i].first});
    throw BlameEntry(c.file, c, lo, entries, e, "rejected by the scenario");
  }
}

RunOutcome RunBaselineCase(const BaselineCase& c, const std::vector<std::string>& search_dirs,
                           const CancellationToken* cancel) {
  return ExecuteRun(c.scenario, BaseLoadOptions(c, search_dirs), "", nullptr, cancel);
}

namespace {

/// [begin, end) of the scalar after `value:` whose key starts at key_pos, and the position just
/// after the colon.
struct Span {
  std::size_t colon_end, token_end;
};
Span ValueSpan(const std::string& text, std::size_t key_pos) {
  std::size_t i = text.find(':', key_pos);
  if (i == std::string::npos) throw std::logic_error("baseline update: no ':' after 'value'");
  const std::size_t colon_end = ++i;
  while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
  std::size_t end = i;
  if (i < text.size() && (text[i] == '"' || text[i] == '\'')) {
    const char q = text[i];
    end = text.find(q, i + 1);
    end = end == std::string::npos ? text.size() : end + 1;
  } else {
    while (end < text.size() && std::string_view(",}]\n#").find(text[end]) == std::string_view::npos) ++end;
    while (end > i && (text[end - 1] == ' ' || text[end - 1] == '\t' || text[end - 1] == '\r')) --end;
  }
  return {colon_end, std::max(end, colon_end)};
}

}  // namespace

std::string UpdatedBaselineText(const std::string& text, const BaselineCase& c, const RunReport& report) {
  const yaml::Node root = yaml::ParseDocument(text, c.file);
  struct Edit {
    std::size_t begin, end;
    std::string insert;
  };
  std::vector<Edit> edits;
  for (const auto& m : c.metrics) {
    const std::string v = FormatNumber(FindMetric(m.name)->get(Numbers(report)), FindMetric(m.name)->integer);
    if (v.empty()) throw std::runtime_error(fmt::format("{}: {} is not finite; not updated", c.file, m.name));
    const yaml::Node& node = root["metrics"][m.name];
    bool found = false;
    for (const auto& kv : node.entries()) {
      if (kv.key.Scalar() != "value") continue;
      found = true;
      // A number (the loader accepts only a plain one-token scalar) sits in the text exactly
      // where its node starts, wherever that is (the next line, after a comment). A null
      // (null, ~, nothing) is replaced after the colon.
      const int mark = kv.value.mark().pos;
      if (kv.value.IsScalar() && mark >= 0) {
        const auto pos = static_cast<std::size_t>(mark);
        const std::string& token = kv.value.Scalar();
        if (!token.empty() && text.compare(pos, token.size(), token) == 0) {
          edits.push_back({pos, pos + token.size(), v});
          continue;
        }
      }
      const Span s = ValueSpan(text, static_cast<std::size_t>(kv.key.mark().pos));
      const bool comment_follows = s.token_end < text.size() && text[s.token_end] == '#';
      edits.push_back({s.colon_end, s.token_end, " " + v + (comment_follows ? " " : "")});
    }
    if (!found) {
      const auto pos = static_cast<std::size_t>(node.mark().pos);
      if (node.style() == yaml::Style::kFlow) edits.push_back({pos + 1, pos + 1, "value: " + v + ", "});
      else edits.push_back({pos, pos, "value: " + v + "\n" + std::string(static_cast<std::size_t>(node.mark().column), ' ')});
    }
  }
  std::sort(edits.begin(), edits.end(), [](const Edit& a, const Edit& b) { return a.begin > b.begin; });
  std::string out = text;
  for (const auto& e : edits) out.replace(e.begin, e.end - e.begin, e.insert);
  // The edit must read back as exactly the new values, with the rest unchanged.
  const yaml::Node check = yaml::ParseDocument(out, c.file);
  for (const auto& m : c.metrics) {
    const double want = FindMetric(m.name)->get(Numbers(report));
    const yaml::Node& n = check["metrics"][m.name]["value"];
    if (!n.IsScalar() || std::strtod(n.Scalar().c_str(), nullptr) != want)
      throw std::logic_error(fmt::format("{}: updating {} did not round-trip", c.file, m.name));
  }
  return out;
}

void UpdateBaseline(const BaselineCase& c, const RunReport& report) {
  const std::string text = ReadInputFile(c.file);
  const std::string updated = UpdatedBaselineText(text, c, report);
  if (updated != text) ReplaceFileAtomic(c.file, updated, Durability::kSyncFileAndDirectory);
}

}  // namespace mambosim
