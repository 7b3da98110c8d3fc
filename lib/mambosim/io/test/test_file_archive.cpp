// FileReader and FileDocumenter (io/file_archive.h) over one visit function: what is read, where
// errors point (file, line, key path) and in which order, and what the documenter lists; then the
// Archive's angle and list kinds.
#include <mambosim/io/file_archive.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <mambosim/io/config_error.h>
#include <mambosim/io/yaml.h>

namespace mambosim {
namespace {
namespace fs = std::filesystem;

struct Part {
  std::string name;
  int line = 0;
  std::string value;
};

/// A small file format using each kind a study file uses.
struct Format {
  double gain = 1.0;
  int count = 3;
  std::optional<double> tolerance = 0.5;
  std::vector<double> range;
  std::vector<Part> parts;  // keys the file names
  std::vector<std::vector<std::string>> blocks;
  std::vector<std::string> names;
  std::vector<int> name_lines;
  std::vector<double> weights;
};

template <class A>
void VisitFormat(A& a, Format& f) {
  a.Number("gain", f.gain, kPositive, true, {"1/s", "the gain"});
  a.Integer("count", f.count, 1, 10, false, {"", "how many"});
  a.OptionalNumber("tolerance", f.tolerance, kNonNegative, {"m", "a tolerance; ~ for none"});
  a.Numbers("range", f.range, {kAnyNumber, kPositive}, false, {"", "[start, width]"});
  a.Section(
      "parts", f,
      [](auto& s, Format& x) {
        s.Keys({"NAME"}, [&](const std::string& name) {
          Part p{name, s.Line(name), ""};
          s.Value(name.c_str(), p.value, true, {"", "any value"});
          x.parts.push_back(p);
        });
      },
      false, {"", "named parts"});
  a.Sections(
      "blocks", f.blocks, [](auto& s, std::vector<std::string>& b) { s.Values("v", b, true, {"", "values"}); }, false,
      {"", "a block or a list of them"});
  a.Strings("names", f.names, 2, false, {"", "two names"});
  f.name_lines = {a.Line("names", 0), a.Line("names", 1)};
  a.NumberOrNumbers("weights", f.weights, 3, kNonNegative, false, {"", "one weight for all, or three"});
  a.Check(f.gain < 100.0 * static_cast<double>(f.count), "gain", "must be below 100 count");
}

class FileArchiveTest : public ::testing::Test {
 protected:
  void TearDown() override { fs::remove(path_); }
  /// Reads `text` as a file through VisitFormat.
  Format Read(const std::string& text) {
    std::ofstream(path_) << text;
    const yaml::Reader r(path_);
    const yaml::Node root = r.LoadFile();
    Format f;
    FileReader a(r, root, "");
    VisitFormat(a, f);
    a.Finish();
    return f;
  }
  /// The error reading `text` gives (fails the test if none).
  ConfigError ErrorOf(const std::string& text) {
    try {
      Read(text);
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), path_);
      return e;
    }
    ADD_FAILURE() << "accepted:\n" << text;
    return ConfigError("", 0, "", "");
  }
  const std::string path_ = (fs::temp_directory_path() / ("mambosim_file_archive_" + std::to_string(::getpid()) + ".yaml")).string();
};

TEST_F(FileArchiveTest, ReadsEachKindAndKeepsTheDefaultsOfAbsentKeys) {
  const Format f = Read("gain: 2.5\ntolerance: ~\nrange: [-1, 2]\nparts:\n  b: 1.50\n  a: {x: 1, y: [1, 2]}\n"
                        "blocks:\n  - {v: [1, 2]}\n  - {v: [\"s\"]}\n");
  EXPECT_EQ(f.gain, 2.5);
  EXPECT_EQ(f.count, 3);  // absent: its default
  EXPECT_FALSE(f.tolerance.has_value());  // ~: none
  EXPECT_EQ(f.range, (std::vector<double>{-1.0, 2.0}));
  // The file's own keys in file order, values as --set text (numbers in shortest form).
  ASSERT_EQ(f.parts.size(), 2u);
  EXPECT_EQ(f.parts[0].name, "b");
  EXPECT_EQ(f.parts[0].value, "1.5");
  EXPECT_EQ(f.parts[0].line, 5);
  EXPECT_EQ(f.parts[1].value, "{x: 1, y: [1, 2]}");
  ASSERT_EQ(f.blocks.size(), 2u);
  EXPECT_EQ(f.blocks[1], (std::vector<std::string>{"s"}));
  // One block may be given without the list.
  EXPECT_EQ(Read("gain: 1\nblocks: {v: [3]}\n").blocks.size(), 1u);
}

TEST_F(FileArchiveTest, NamesKeepTheirItemsLinesAndOneNumberStandsForEveryItem) {
  const Format f = Read("gain: 1\nnames:\n  - a\n  - b\nweights: 2\n");
  EXPECT_EQ(f.names, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(f.name_lines, (std::vector<int>{3, 4}));  // a block list: each item its own line
  EXPECT_EQ(f.weights, (std::vector<double>{2, 2, 2}));
  const Format g = Read("gain: 1\nnames: [a, b]\nweights: [1, 0, 3]\n");
  EXPECT_EQ(g.name_lines, (std::vector<int>{2, 2}));
  EXPECT_EQ(g.weights, (std::vector<double>{1, 0, 3}));
  EXPECT_EQ(Read("gain: 1\n").name_lines, (std::vector<int>{0, 0}));  // absent
}

TEST_F(FileArchiveTest, AnErrorNamesTheLineAndTheKeyPath) {
  struct Case {
    std::string text, key;
    int line;
    std::string what;
  };
  const std::vector<Case> cases = {
      {"gain: -1\n", "gain", 1, "expected a number > 0, got -1"},
      {"gain: fast\n", "gain", 1, "expected a finite number, got 'fast'"},
      {"gain: 1\ncount: 2.5\n", "count", 2, "expected an integer in [1, 10]"},
      {"gain: 1\nrange: [0, -2]\n", "range[1]", 2, "expected a number > 0, got -2"},
      {"gain: 1\nrange: [0]\n", "range", 2, "expected a list of 2 numbers, got 1 items"},
      {"gain: 1\nblocks:\n  - {v: [1]}\n  - {w: [1]}\n", "blocks[1].w", 4, "unknown key (known here: v)"},
      {"gain: 1\nblocks: []\n", "blocks", 2, "a non-empty list of mappings"},
      {"gain: 1\nparts: 3\n", "parts", 2, "expected a mapping of keys"},
      {"count: 1\n", "gain", 1, "missing required key (the gain)"},
      {"gain: 1\nnames: [a]\n", "names", 2, "expected a list of 2 names, got 1 items"},
      {"gain: 1\nnames: a\n", "names", 2, "expected a list of 2 names, got 'a'"},
      {"gain: 1\nnames:\n  - a\n  - [b]\n", "names[1]", 4, "expected a string, got a list"},
      {"gain: 1\nweights: -1\n", "weights", 2, "expected a number ≥ 0, got -1"},
      {"gain: 1\nweights: [1, -1, 2]\n", "weights[1]", 2, "expected a number ≥ 0, got -1"},
      {"gain: 1\nweights: [1, 2]\n", "weights", 2, "expected a number or a list of 3 numbers, got 2 items"},
      {"gain: 150\ncount: 1\n", "gain", 1, "must be below 100 count"},
  };
  for (const Case& c : cases) {
    const ConfigError e = ErrorOf(c.text);
    EXPECT_EQ(e.key(), c.key) << c.text;
    EXPECT_EQ(e.line(), c.line) << c.text << e.what();
    EXPECT_NE(std::string(e.what()).find(c.what), std::string::npos) << e.what();
  }
}

TEST_F(FileArchiveTest, ABadValueComesFirstThenAnUnknownKeyThenAMissingOneThenAnInvariant) {
  // A misspelt required key is named as unknown, not as the key it was meant to be.
  EXPECT_EQ(ErrorOf("gian: 1\n").key(), "gian");
  // A bad value is refused as it is read, before the unknown key after it.
  EXPECT_EQ(ErrorOf("gain: 1\ncount: 0\nextra: 1\n").key(), "count");
  // A broken invariant is judged last, once every key was read.
  EXPECT_EQ(ErrorOf("gain: 500\ncount: 1\nextra: 1\n").key(), "extra");
  EXPECT_EQ(ErrorOf("gain: 500\nparts: {a: ~}\n").key(), "parts.a");
}

TEST(FileDocumenter, ListsEveryKeyWithItsKindDefaultBoundsAndUnit) {
  std::vector<FileDocumenter::Row> rows;
  Format f;
  FileDocumenter d(rows, "");
  VisitFormat(d, f);
  const std::string table = FileKeyTable(rows);
  EXPECT_NE(table.find("| `gain` | number | required | &gt; 0 | 1/s | the gain |"), std::string::npos) << table;
  EXPECT_NE(table.find("| `count` | integer | `3` | [1, 10] |  | how many |"), std::string::npos) << table;
  EXPECT_NE(table.find("| `tolerance` | number or ~ | `0.5` | ≥ 0 | m |"), std::string::npos) << table;
  EXPECT_NE(table.find("| `range` | 2 numbers |  | any; &gt; 0 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| `parts.NAME` | value | required |"), std::string::npos) << table;
  EXPECT_NE(table.find("| `blocks.v` | list of values | required |"), std::string::npos) << table;
  EXPECT_NE(table.find("| `names` | 2 strings |  | non-empty |  | two names |"), std::string::npos) << table;
  EXPECT_NE(table.find("| `weights` | number or 3 numbers |  | ≥ 0 |  | one weight for all, or three |"), std::string::npos)
      << table;
}

// ---- The Archive's angle and list kinds ----

struct Kinds {
  double heading = 0.0;  // rad
  std::vector<double> times;
  std::vector<double> yaws;  // rad
  std::vector<Vector3d> points;
};

void VisitKinds(Archive& a, Kinds& k) {
  a.Angle("heading_deg", k.heading, Range(-180.0, 180.0), false, {"deg", "a heading"});
  a.NumberList("times", k.times, kNonNegative, false, {"s", "times"});
  a.AngleList("yaw_deg", k.yaws, kAnyNumber, false, {"deg", "headings"});
  a.Vec3List("points", k.points, true, {"m", "points"});
}

Kinds Read(const std::string& text) {
  const yaml::Node root = yaml::ParseDocument(text, "study.yaml");
  const yaml::Reader reader("study.yaml");
  FileReader a(reader, root, "");
  Kinds k;
  VisitKinds(a, k);
  a.Finish();
  return k;
}

ConfigError ReadError(const std::string& text) {
  try {
    Read(text);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return ConfigError("", 0, "", "");
}

TEST(FileArchive, ReadsAnglesInDegreesListsAndPoints) {
  const Kinds k = Read("heading_deg: 90\ntimes: [0, 1.5]\nyaw_deg: [45, -30]\npoints:\n  - [1, 2, 3]\n  - [4, 5, -6]\n");
  EXPECT_EQ(k.heading, 90.0 * kRadiansPerDegree);
  EXPECT_EQ(DegreesOf(k.heading), 90.0);
  EXPECT_EQ(k.times, (std::vector<double>{0.0, 1.5}));
  EXPECT_EQ(k.yaws, (std::vector<double>{45.0 * kRadiansPerDegree, -30.0 * kRadiansPerDegree}));
  ASSERT_EQ(k.points.size(), 2u);
  EXPECT_EQ(k.points[1], Vector3d(4.0, 5.0, -6.0));
  // Absent optional keys keep their defaults; an empty list is a list.
  const Kinds bare = Read("points: []\n");
  EXPECT_EQ(bare.heading, 0.0);
  EXPECT_TRUE(bare.yaws.empty() && bare.points.empty());
}

TEST(FileArchive, ErrorsNameTheKeyPathAndLine) {
  ConfigError e = ReadError("heading_deg: 200\npoints: []\n");
  EXPECT_EQ(e.key(), "heading_deg");
  EXPECT_EQ(e.line(), 1);
  e = ReadError("times: [0, -1]\npoints: []\n");
  EXPECT_EQ(e.key(), "times[1]");
  e = ReadError("points:\n  - [1, 2, 3]\n  - [1, 2]\n");
  EXPECT_EQ(e.key(), "points[1]");
  EXPECT_EQ(e.line(), 3);
  e = ReadError("points: [[1, 2, x]]\n");
  EXPECT_EQ(e.key(), "points[0][2]");
  e = ReadError("times: 3\npoints: []\n");
  EXPECT_EQ(e.key(), "times");
  e = ReadError("heading_deg: 10\n");
  EXPECT_EQ(e.key(), "points");  // required
}

TEST(FileArchive, DocumentsAnglesInDegrees) {
  Kinds k;
  k.heading = 30.0 * kRadiansPerDegree;
  k.yaws = {90.0 * kRadiansPerDegree};
  k.points = {Vector3d(1.0, 2.0, 3.0)};
  std::vector<FileDocumenter::Row> rows;
  FileDocumenter d(rows, "");
  VisitKinds(d, k);
  ASSERT_EQ(rows.size(), 4u);
  // The degrees shown read back as exactly the radians (DegreesOf: 30° may show as 29.999999999999996).
  EXPECT_EQ(std::stod(rows[0].default_value) * kRadiansPerDegree, k.heading) << rows[0].default_value;
  EXPECT_NEAR(std::stod(rows[0].default_value), 30.0, 1e-12);
  EXPECT_EQ(rows[0].allowed, "[-180, 180]");
  EXPECT_EQ(rows[2].default_value, "[90]");
  EXPECT_EQ(rows[3].default_value, "required");
}

}  // namespace
}  // namespace mambosim
