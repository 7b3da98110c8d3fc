// The one YAML archive (lib/mambosim/io/yaml.h): its tree is yaml-cpp's document, value for value
// and position for position, for every shipped file (an independent parse with YAML::Load); what
// no mambosim file may hold is refused at parse time, for every kind of file, with file, key and
// line; the scalar rules (numbers, seeds, booleans) are one definition for scenario, sweep,
// baseline and tune files.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <mambosim/scenario/config.h>
#include <mambosim/io/yaml.h>
#include <mambosim/sweep/baseline.h>
#include <mambosim/sweep/sweep.h>
#include "test_helpers.h"

namespace mambosim {
namespace {
namespace fs = std::filesystem;
using testing::LoadShipped;
using testing::SourcePath;

/// The ConfigError `f` throws (fails the test if none).
template <class F>
ConfigError ErrorOf(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError";
  return ConfigError("", 0, "", "");
}

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// ---- The tree is yaml-cpp's document ----

/// `mine` and yaml-cpp's `ref` hold the same values, tags, styles and positions, in the same order.
void ExpectSameTree(const yaml::Node& mine, const YAML::Node& ref, const std::string& where) {
  SCOPED_TRACE(where);
  ASSERT_EQ(mine.IsNull(), ref.IsNull());
  ASSERT_EQ(mine.IsScalar(), ref.IsScalar());
  ASSERT_EQ(mine.IsSequence(), ref.IsSequence());
  ASSERT_EQ(mine.IsMap(), ref.IsMap());
  EXPECT_EQ(mine.Scalar(), ref.Scalar());
  if (!ref.IsNull()) {
    EXPECT_EQ(mine.Tag(), ref.Tag());
  }
  EXPECT_EQ(mine.mark().pos, ref.Mark().pos);
  EXPECT_EQ(mine.mark().line, ref.Mark().line);
  EXPECT_EQ(mine.mark().column, ref.Mark().column);
  if (ref.IsSequence() || ref.IsMap()) {
    EXPECT_EQ(mine.style() == yaml::Style::kFlow, ref.Style() == YAML::EmitterStyle::Flow);
  }
  ASSERT_EQ(mine.size(), ref.size());
  if (ref.IsSequence())
    for (std::size_t i = 0; i < ref.size(); ++i) ExpectSameTree(mine[i], ref[i], where + "[" + std::to_string(i) + "]");
  if (ref.IsMap()) {
    std::size_t i = 0;
    for (const auto& kv : ref) {
      const yaml::Node::Entry& e = mine.entries()[i++];
      ExpectSameTree(e.key, kv.first, where + " key");
      ExpectSameTree(e.value, kv.second, where + "." + kv.first.Scalar());
    }
  }
}

TEST(YamlArchive, EveryShippedFileParsesToYamlCppsDocument) {
  int files = 0;
  for (const char* dir : {"configs", "scenarios", "tests/baselines", "tests/sweeps", "fuzz/inputs"}) {
    for (const auto& e : fs::recursive_directory_iterator(SourcePath(dir))) {
      if (!e.is_regular_file() || e.path().extension() != ".yaml") continue;
      const std::string path = e.path().string();
      ExpectSameTree(yaml::LoadFile(path), YAML::LoadFile(path), path);
      ++files;
    }
  }
  EXPECT_GE(files, 30);  // configs, scenarios, sweeps, tunes, baselines and fuzz seeds
}

TEST(YamlArchive, FlowTextIsYamlCppsFlowEmitter) {
  for (const std::string text : {"[1, 2.5, -3e-7]", "~", "\"a: b\"", "'quoted'", "{a: 1, b: [x, \"y z\"], c: ~}",
                                 "[]", "{}", "plain text", "!!str 5", "[[1, 2], {k: v}]"}) {
    YAML::Emitter e;
    e << YAML::Flow << YAML::Load(text);
    EXPECT_EQ(yaml::FlowText(yaml::ParseDocument(text, "text")), e.c_str()) << text;
  }
}

TEST(YamlArchive, ACopyIsIndependentAndSharesWhatNeitherChanges) {
  // A sweep copies the parsed scenario for each run and overrides a few keys in the copy: the
  // copy must be a value of its own (the original and every other copy unchanged), and the
  // subtrees neither changes are shared, not copied (the copy's cost is the path it changes).
  const yaml::Node original =
      yaml::ParseDocument("vehicle:\n  mass: 0.063\n  inertia: [1, 2, 3]\ncontroller:\n  lqr: {a: 1}\nalias: &x [4, 5]\nagain: *x\n",
                          "f.yaml");
  yaml::Node run = original;
  yaml::Node other = original;
  EXPECT_EQ(&run["controller"].entries(), &original["controller"].entries());  // shared until changed
  run.Find("vehicle")->Set("mass", yaml::ParseDocument("0.07", "--set vehicle.mass=0.07", "vehicle.mass"));
  run.Find("alias")->Append(yaml::Node::MakeScalar("6", "?"));
  other.Set("duration", yaml::Node::MakeScalar("2", "?"));
  // The copy changed, with its new value's position (none: a --set value) ...
  EXPECT_EQ(run["vehicle"]["mass"].Scalar(), "0.07");
  EXPECT_EQ(run["alias"].size(), 3u);
  // ... and nothing else did: the original, the other copy, and the alias of the changed list.
  EXPECT_EQ(original["vehicle"]["mass"].Scalar(), "0.063");
  EXPECT_EQ(original["vehicle"]["mass"].Line(), 2);
  EXPECT_EQ(original["alias"].size(), 2u);
  EXPECT_EQ(run["again"].size(), 2u);
  EXPECT_EQ(other["vehicle"]["mass"].Scalar(), "0.063");
  EXPECT_FALSE(original["duration"].IsDefined());
  EXPECT_FALSE(run["duration"].IsDefined());
  EXPECT_EQ(other["duration"].Scalar(), "2");
  // What the change did not touch is still shared; what it touched is the copy's own.
  EXPECT_EQ(&run["controller"].entries(), &original["controller"].entries());
  EXPECT_EQ(&run["vehicle"]["inertia"].items(), &original["vehicle"]["inertia"].items());
  EXPECT_NE(&run["vehicle"].entries(), &original["vehicle"].entries());
  EXPECT_NE(&run.entries(), &original.entries());
  EXPECT_EQ(yaml::FlowText(original),  // (block mappings keep their style)
            "vehicle:\n  mass: 0.063\n  inertia: [1, 2, 3]\ncontroller:\n  lqr: {a: 1}\nalias: [4, 5]\nagain: [4, 5]");
}

// GIVEN a parsed mapping whose level a copy shared, the copy read and dropped on another thread
// (as a sweep run's copy is when its load ends)
// WHEN the original is changed afterwards
// THEN it changes a copy of its own of that level, never the entries the other thread read: with
// nothing but use_count() == 1 (a relaxed load) between that thread's last reads and the change,
// changing them in place was a data race (ThreadSanitizer reported it; scripts/test-tsan runs this
// test under it). The single-threaded half proves the same without the sanitizer: a level shared
// once is not changed in place, even when its sharer is gone.
TEST(YamlArchive, ALevelOnceSharedIsNeverChangedInPlace) {
  yaml::Node original = yaml::ParseDocument("a: 1\nb: [1, 2]\n", "f.yaml");
  { const yaml::Node dropped = original; }
  const std::vector<yaml::Node::Entry>* read_by_the_copy = &original.entries();
  original.Set("c", yaml::Node::MakeScalar("3", "?"));
  EXPECT_NE(&original.entries(), read_by_the_copy);
  EXPECT_EQ(original["c"].Scalar(), "3");
  EXPECT_EQ(original["a"].Line(), 1);

  yaml::Node mine = yaml::ParseDocument("a: 1\nb: [1, 2]\n", "f.yaml");
  std::size_t read = 0;
  std::thread reader([&read, theirs = mine]() mutable {
    for (const auto& e : theirs.entries()) read += e.key.Scalar().size();
    theirs = yaml::Node();  // dropped before the change below, with no synchronisation between
  });
  // A sleep orders nothing (ThreadSanitizer knows): it only makes the reader likely to be done.
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  mine.Set("c", yaml::Node::MakeScalar("3", "?"));
  reader.join();
  EXPECT_EQ(read, 2u);
  EXPECT_EQ(mine.size(), 3u);
}

TEST(YamlArchive, ADecimalNumberIsTheParsersScalar) {
  // A document that is one decimal number (what a sweep value or --set vehicle.mass=0.06 is) is
  // made without yaml-cpp; it must be the node the parser makes. The same number followed by a
  // line break is the same document to YAML and goes through the parser (IsPlainDecimal refuses
  // any blank), so every field is compared with that.
  const auto same = [](const yaml::Node& a, const yaml::Node& b) {
    return a.type() == b.type() && a.Scalar() == b.Scalar() && a.Tag() == b.Tag() && a.style() == b.style() &&
           a.mark().pos == b.mark().pos && a.mark().line == b.mark().line && a.mark().column == b.mark().column &&
           a.size() == b.size();
  };
  for (const std::string text : {"0", "7", "-3", "+4", "010", "0.0612", "-0.5", "+2.25", "1e5", "6.5e-05", "1E+300",
                                 "1e5000", "123456789012345678901234567890", "3.", "0.000000000000000000001"}) {
    const yaml::Node fast = yaml::ParseDocument(text, "--set k=" + text, "k");
    const yaml::Node parsed = yaml::ParseDocument(text + "\n", "--set k=" + text, "k");
    EXPECT_TRUE(fast.IsScalar()) << text;
    EXPECT_TRUE(same(fast, parsed)) << text << ": '" << fast.Scalar() << "' tag " << fast.Tag() << " at "
                                    << fast.mark().pos << " vs '" << parsed.Scalar() << "' tag " << parsed.Tag()
                                    << " at " << parsed.mark().pos;
    // and the number rules read it as they read the parsed one
    double a = 0.0, b = 0.0;
    EXPECT_EQ(yaml::ParseNumberText(fast, a), yaml::ParseNumberText(parsed, b)) << text;
    EXPECT_EQ(a, b) << text;
  }
  // Texts that are not a bare decimal keep the parser's reading (a list, null, a mapping, a
  // quoted string, a second document, an error).
  EXPECT_TRUE(yaml::ParseDocument("-", "--set k=-", "k").IsSequence());
  EXPECT_TRUE(yaml::ParseDocument("- 1", "--set k=- 1", "k").IsSequence());
  EXPECT_TRUE(yaml::ParseDocument("~", "--set k=~", "k").IsNull());
  EXPECT_TRUE(yaml::ParseDocument("1: 2", "--set k=1: 2", "k").IsMap());
  EXPECT_TRUE(yaml::ParseDocument("'1'", "--set k='1'", "k").IsQuoted());
  EXPECT_EQ(yaml::ParseDocument(" 1", "--set k= 1", "k").mark().column, 1);
  EXPECT_EQ(ErrorOf([] { yaml::ParseDocument("1\n---\n2", "--set k=1", "k"); }).key(), "k");
}

TEST(YamlArchive, CopiesAndAliasesKeepValuesAndLines) {
  const yaml::Node root = yaml::ParseDocument("a: &x\n  b: 1\nc: *x\n", "f.yaml");
  EXPECT_EQ(root["c"]["b"].Scalar(), "1");
  EXPECT_EQ(root["c"]["b"].Line(), 2);  // the anchored node's own line
  const yaml::Node copy = root;         // what a sweep's cached scenario tree is copied as
  EXPECT_EQ(copy["a"]["b"].Line(), 2);
  EXPECT_FALSE(root["missing"]["deeper"].IsDefined());
  EXPECT_EQ(root["missing"].Line(), 0);
}

// ---- Refused at parse time, for every file ----

TEST(YamlArchive, AKeyGivenTwiceIsRefusedAtItsSecondOccurrence) {
  const ConfigError e = ErrorOf([] { yaml::ParseDocument("a: 1\nb:\n  c: 2\n  c: 3\n", "f.yaml"); });
  EXPECT_EQ(e.file(), "f.yaml");
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.key(), "b.c");
  EXPECT_TRUE(Contains(e.what(), "key given twice")) << e.what();
  // In a --set value: the override is named, with the path inside the value.
  const ConfigError set = ErrorOf([] { yaml::ParseDocument("{p: 1, p: 2}", "--set k={p: 1, p: 2}", "k"); });
  EXPECT_EQ(set.line(), 0);
  EXPECT_EQ(set.key(), "k");
  EXPECT_TRUE(Contains(set.what(), "at p: key given twice")) << set.what();
}

class ArchiveFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mambosim_yaml_" + std::to_string(getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  fs::path dir_;
};

TEST_F(ArchiveFileTest, AKeyGivenTwiceIsRefusedInScenarioSweepAndBaselineFiles) {
  const std::string hover = SourcePath("scenarios/hover.yaml");
  // A scenario: yaml-cpp would keep the first silently.
  const std::string scenario =
      Write("s.yaml", "duration: 1.0\nvehicle: " + SourcePath("configs/vehicles/mambo.yaml") + "\ncontroller: " +
                          SourcePath("configs/controllers/pid.yaml") +
                          "\nreference: {type: hover, position: [0, 0, -1]}\nduration: 2.0\n");
  const ConfigError s = ErrorOf([&] { LoadScenarioConfig(scenario); });
  EXPECT_EQ(s.line(), 5);
  EXPECT_EQ(s.key(), "duration");
  const std::string sweep = Write("w.yaml", "scenario: " + hover + "\ngrid:\n  duration: [1, 2]\n  duration: [3]\n");
  const ConfigError w = ErrorOf([&] { LoadSweep(sweep); });
  EXPECT_EQ(w.line(), 4);
  EXPECT_EQ(w.key(), "grid.duration");
  const std::string baseline =
      Write("b.yaml", "scenario: " + hover + "\nmetrics:\n  rmse_position_x_m: {abs_tol: 1, abs_tol: 2}\n");
  const ConfigError b = ErrorOf([&] { LoadBaseline(baseline); });
  EXPECT_EQ(b.line(), 3);
  EXPECT_EQ(b.key(), "metrics.rmse_position_x_m.abs_tol");
}

TEST(YamlArchive, AKeyMustBeAScalar) {
  const ConfigError list = ErrorOf([] { yaml::ParseDocument("a: 1\n[1, 2]: x\n", "f.yaml"); });
  EXPECT_EQ(list.line(), 2);
  EXPECT_TRUE(Contains(list.what(), "expected a key name, got a list")) << list.what();
  const ConfigError null = ErrorOf([] { yaml::ParseDocument("a: 1\n~: x\n", "f.yaml"); });
  EXPECT_EQ(null.line(), 2);
  EXPECT_TRUE(Contains(null.what(), "expected a key name, got nothing")) << null.what();
}

TEST(YamlArchive, AnAliasInsideTheNodeItNamesIsRefused) {
  const ConfigError e = ErrorOf([] { yaml::ParseDocument("a:\n  b: &x [1, *x]\n", "f.yaml"); });
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(e.key(), "a.b[1]");
  EXPECT_TRUE(Contains(e.what(), "inside the node it names")) << e.what();
}

TEST(YamlArchive, AliasesThatWouldExpandBeyondTheLimitAreRefusedBeforeTheyDo) {
  // "Billion laughs": nine levels of ten aliases each are 10⁹ values from a dozen lines.
  std::string text = "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 9; ++i) {
    text += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) text += (k ? ", *l" : "*l") + std::to_string(i - 1);
    text += "]\n";
  }
  const ConfigError e = ErrorOf([&] { yaml::ParseDocument(text, "bomb.yaml"); });
  EXPECT_TRUE(Contains(e.what(), "expand to more than 100000 values")) << e.what();
  EXPECT_GT(e.line(), 1);
  // Below the limit, aliases are copies of their anchors (three levels: 12,330 values).
  const yaml::Node ok = yaml::ParseDocument(text.substr(0, text.find("l4:")), "ok.yaml");
  EXPECT_EQ(ok["l3"][9][9][9][9].Scalar(), "x");
  EXPECT_EQ(ok["l3"][9][9][9][9].Line(), 1);  // a copy of l0's item, with its position
}

// ---- One set of scalar rules ----

TEST(YamlArchive, SeedsAreDecimalDigitsUpTo2To64Minus1) {
  const auto seed = [](const std::string& text, std::uint64_t& v) {
    return yaml::ParseSeed(yaml::ParseDocument(text, "seed"), v);
  };
  std::uint64_t v = 0;
  EXPECT_TRUE(seed("18446744073709551615", v));
  EXPECT_EQ(v, UINT64_MAX);
  EXPECT_TRUE(seed("+7", v));
  EXPECT_EQ(v, 7u);
  EXPECT_TRUE(seed("0", v));
  EXPECT_EQ(v, 0u);
  // yaml-cpp's reader took 0x10 as 16 and 010 as 8 (octal) where every other integer key reads 10:
  // both are refused rather than read two ways.
  for (const char* bad : {"18446744073709551616", "99999999999999999999", "-1", "0x10", "010", "1e3", "1.0",
                          "\"5\"", "five", "[1]", "~"})
    EXPECT_FALSE(seed(bad, v)) << bad;
  const ConfigError e = ErrorOf([] { LoadShipped("hover", "", {"sensor.seed=010"}); });
  EXPECT_EQ(e.file(), "--set sensor.seed=010");
  EXPECT_TRUE(Contains(e.what(), "expected a non-negative integer")) << e.what();
  // The largest seed round-trips through resolved.yaml.
  EXPECT_TRUE(Contains(ResolvedYaml(LoadShipped("hover", "", {"sensor.seed=18446744073709551615"})),
                       "seed: 18446744073709551615"));
}

TEST(YamlArchive, AQuotedNumberIsAString) {
  double v = 0.0;
  EXPECT_TRUE(yaml::ParseNumberText(yaml::ParseDocument("0.07", "n"), v));
  EXPECT_EQ(v, 0.07);
  EXPECT_FALSE(yaml::ParseNumberText(yaml::ParseDocument("\"0.07\"", "n"), v));
  const ConfigError e = ErrorOf([] { LoadShipped("hover", "", {"vehicle.mass=\"0.07\""}); });
  EXPECT_EQ(e.key(), "vehicle.mass");
  EXPECT_TRUE(Contains(e.what(), "got '0.07'")) << e.what();
  // YAML's infinities read as numbers, which every bound then refuses as not finite.
  EXPECT_TRUE(yaml::ParseNumberText(yaml::ParseDocument("-.inf", "n"), v));
  EXPECT_EQ(v, -HUGE_VAL);
  EXPECT_FALSE(yaml::ParseFiniteNumber(yaml::ParseDocument("-.inf", "n"), v));
}

TEST(YamlArchive, NestingTooDeepIsSaidSo) {
  // yaml-cpp refuses ~1000 levels with the message "bad file"; the error says what is wrong.
  for (const auto& [open, close] : {std::pair<std::string, std::string>{"[", "]"}, {"{a: ", "}"}}) {
    std::string text = "name: x\nduration: ";
    for (int i = 0; i < 1200; ++i) text += open;
    for (int i = 0; i < 1200; ++i) text += close;
    const ConfigError e = ErrorOf([&] { yaml::ParseDocument(text, "deep.yaml"); });
    EXPECT_EQ(e.file(), "deep.yaml");
    EXPECT_EQ(e.line(), 2);
    EXPECT_TRUE(Contains(e.what(), "nested too deep")) << e.what();
    EXPECT_FALSE(Contains(e.what(), "bad file")) << e.what();
  }
}

TEST(YamlArchive, ANumberIsDecimalAndUntagged) {
  // strtod reads hexadecimal (0x10 = 16, 0x1p3 = 8) and C's inf/nan spellings: none of them is a
  // YAML decimal, so none is a number (duration: 0x10 flew 16 s). A tag is respected as a quoted
  // number is: !!str 1.0 is a string, an application tag (!custom 1.0) no number either; YAML's own
  // !!float and !!int tags keep a number a number.
  double v = 0.0;
  for (const char* bad : {"0x10", "0X10", "0x1p3", "-0x1", "inf", "nan", "infinity", "1e", "e5", ".", "+", "1.2.3",
                          "1e5x", "!!str 1.0", "!custom 1.0", "!!bool 1", "! 1.0"})
    EXPECT_FALSE(yaml::ParseNumberText(yaml::ParseDocument(bad, "n"), v)) << bad;
  for (const auto& [text, want] : std::vector<std::pair<const char*, double>>{
           {"16", 16.0}, {"-.5", -0.5}, {"+2.", 2.0}, {"1e3", 1000.0}, {"6.5E-05", 6.5e-05}, {"!!float 1.5", 1.5}, {"!!int 3", 3.0}}) {
    EXPECT_TRUE(yaml::ParseNumberText(yaml::ParseDocument(text, "n"), v)) << text;
    EXPECT_EQ(v, want) << text;
  }
  std::uint64_t seed = 0;
  EXPECT_FALSE(yaml::ParseSeed(yaml::ParseDocument("!!str 7", "n"), seed));
  EXPECT_TRUE(yaml::ParseSeed(yaml::ParseDocument("!!int 7", "n"), seed));
  bool b = false;
  EXPECT_FALSE(yaml::ParseBool(yaml::ParseDocument("!!str true", "n"), b));
  for (const char* value : {"0x10", "0x1p3", "!!str 1.0", "!custom 1.0"}) {
    const ConfigError e = ErrorOf([&] { LoadShipped("hover", "", {std::string("duration=") + value}); });
    EXPECT_EQ(e.key(), "duration") << value;
    EXPECT_TRUE(Contains(e.what(), "expected a number")) << e.what();
  }
}

TEST(YamlArchive, ABooleanIsTrueOrFalse) {
  bool v = false;
  EXPECT_TRUE(yaml::ParseBool(yaml::ParseDocument("true", "b"), v));
  EXPECT_TRUE(v);
  EXPECT_TRUE(yaml::ParseBool(yaml::ParseDocument("false", "b"), v));
  EXPECT_FALSE(v);
  // yaml-cpp's reader also took y, yes, on, True and quoted "true" in scenario files (not in
  // baseline and tune files): one rule now.
  for (const char* bad : {"yes", "on", "y", "True", "\"true\"", "1", "~"})
    EXPECT_FALSE(yaml::ParseBool(yaml::ParseDocument(bad, "b"), v)) << bad;
  const ConfigError e = ErrorOf([] { LoadShipped("hover", "", {"integrator.fast_vector_ops=yes"}); });
  EXPECT_EQ(e.key(), "integrator.fast_vector_ops");
  EXPECT_TRUE(Contains(e.what(), "expected true or false, got 'yes'")) << e.what();
}

}  // namespace
}  // namespace mambosim
