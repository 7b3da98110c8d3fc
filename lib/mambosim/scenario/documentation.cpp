// The documentation writer: docs/configuration.md's "Every key", generated from the schema.
#include <mambosim/scenario/config.h>

#include <cstddef>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <mambosim/control/registry.h>
#include <mambosim/scenario/internal/schema.h>

namespace mambosim {
namespace {
using namespace detail;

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
      "<!-- Generated from the schema (ConfigurationReference, lib/mambosim/scenario/documentation.cpp): every key's\n"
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
      // Each registered reference type's own keys (trajectory/reference_types.h).
      for (std::size_t i = 0; i < ReferenceTypeNames().size(); ++i) {
        std::vector<Row> typed;
        ReferenceParams rc = DefaultReferenceParams(i);
        Documenter d(typed, "reference");
        VisitReferenceParams(d, rc);
        typed.erase(typed.begin());  // `type` itself
        out += fmt::format("#### `type: {}`\n\n{}\n\n", ReferenceTypeNames()[i], Sentence(ReferenceTypeDoc(i))) +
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

}  // namespace mambosim
