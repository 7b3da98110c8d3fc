// docs/sweeps.md's "Every key of sweep, tune and baseline files", generated from the visit
// functions that read them (VisitSweep, VisitTune, VisitBaseline) through FileDocumenter.
#include <string>
#include <vector>

#include <mambosim/sweep/baseline.h>
#include <mambosim/io/file_archive.h>
#include <mambosim/tune/tune.h>

namespace mambosim {
namespace {

/// The key table of a default T visited by `visit`.
template <class T, class V>
std::string Table(const V& visit) {
  std::vector<FileDocumenter::Row> rows;
  T value;
  FileDocumenter d(rows, "");
  visit(d, value);
  return FileKeyTable(rows);
}

}  // namespace

std::string StudyFileReference() {
  std::string out =
      "<!-- Generated from the visit functions (StudyFileReference, lib/mambosim/tune/reference.cpp): every\n"
      "     key's kind, default, bounds, unit and meaning as the readers declare them. MAMBOSIM_WRITE_DOCS=1\n"
      "     build/release/tests/test_study_file_docs rewrites this part, and that test fails when it and the\n"
      "     declarations differ. Do not edit it by hand. -->\n\n"
      "## Every key of sweep, tune and baseline files\n\n"
      "Each table lists a file's keys in the order they are read: the kind of value, the default\n"
      "(*required*: none, the key must be given; empty: the meaning says), the values allowed, the unit\n"
      "and the meaning. Keys of nested sections are dotted; `KEY` stands for a dotted config key (or\n"
      "`controller`) the file names, `METRIC` for a metric's name (outputs.md, \"Metrics\"). An error\n"
      "names the file, the line and the key: a bad value as it is read, then an unknown key, a missing\n"
      "one, and a relation between keys (`lo ≤ hi`, `min < max`).\n\n";
  out += "### Sweep files\n\n" +
         Table<SweepSpec>([](FileDocumenter& d, SweepSpec& s) { VisitSweep(d, s); }) + "\n";
  out += "### Tune files\n\n" + Table<TuneSpec>([](FileDocumenter& d, TuneSpec& t) { VisitTune(d, t); }) + "\n";
  out += "### Baseline files\n\n" +
         Table<BaselineCase>([](FileDocumenter& d, BaselineCase& c) { VisitBaseline(d, c); });
  return out;
}

}  // namespace mambosim
