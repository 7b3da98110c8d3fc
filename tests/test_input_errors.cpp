// Bad input is reported where it was written, and nothing half-works (docs/design.md §7, README
// "Exit codes"): every --set error names the override as given with its whole dotted key; bytes
// that are not UTF-8 are refused at load with file, line and key; files that are not regular
// files are refused before a byte is read; multi-document YAML is refused; a controller that
// cannot be designed is a configuration error at load; a non-finite controller output ends the
// run as controller_failed at that step; a bad baseline is a ConfigError naming its own line.
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <mambosim/scenario/output.h>
#include <mambosim/io/text_file.h>
#include <mambosim/sweep/baseline.h>
#include <mambosim/sweep/summary.h>
#include "test_helpers.h"

namespace mambosim {
namespace {
namespace fs = std::filesystem;
using testing::LoadShipped;
using testing::SourcePath;
using testing::ScenarioLoadError;

/// The ConfigError that loading `scenario` with these overrides throws (fails the test if none).
ConfigError LoadError(const std::string& scenario, const std::vector<std::string>& overrides,
                      const std::string& controller = "") {
  try {
    LoadShipped(scenario, controller, overrides);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError for " << scenario << " with " << ::testing::PrintToString(overrides);
  return ConfigError("", 0, "", "");
}

// ---- --set attribution ----

struct OverrideCase {
  std::string spec;
  std::string key;      // the key the error must name: the whole dotted key (with [i] for an item)
  std::string message;  // part of what it says
};

TEST(OverrideErrors, NameTheOverrideAsGivenWithTheWholeDottedKey) {
  const std::vector<OverrideCase> cases = {
      {"vehicle.spin=[2,-1,1,-1]", "vehicle.spin[0]", "expected a number in [-1, 1], got 2"},
      {"reference.position=[a,b,c]", "reference.position[0]", "got 'a'"},
      {"vehicle.nosuch.deep=1", "vehicle.nosuch.deep", "at vehicle.nosuch: unknown key (known here: air_density"},
      {"no.such.key=1", "no.such.key", "at no: unknown key (known here: "},
      {"a.b=", "a.b", "expected a value after '='"},
      {".duration=1", ".duration", "expected a dotted key"},
      {"duration..x=1", "duration..x", "expected a dotted key"},
      {"duration.x=1", "duration.x", "duration is not a section"},
      {"reference=5", "reference", "expected a mapping of keys"},
  };
  for (const auto& c : cases) {
    // GIVEN a shipped scenario and one bad override WHEN it is loaded
    const ConfigError e = LoadError("hover", {c.spec});
    // THEN the error is the override's, as given on the command line, never a file and line
    EXPECT_EQ(e.file(), "--set " + c.spec) << e.what();
    EXPECT_EQ(e.line(), 0) << e.what();
    EXPECT_EQ(e.key(), c.key) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
  }
  // A spec without '=' is named whole too.
  const ConfigError no_eq = LoadError("hover", {"duration"});
  EXPECT_EQ(no_eq.file(), "--set duration");
  EXPECT_NE(std::string(no_eq.what()).find("expected KEY=VALUE"), std::string::npos);
}

TEST(OverrideErrors, AFileErrorIsStillTheFilesWithItsLine) {
  // GIVEN a scenario whose line 3 has a bad value, loaded with an unrelated valid override
  const fs::path dir = fs::temp_directory_path() / ("mambosim_attr_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path f = dir / "s.yaml";
  std::ofstream(f) << "duration: 1.0\nvehicle: " << SourcePath("configs/vehicles/mambo.yaml")
                   << "\ncontrol_period: -1\ncontroller: " << SourcePath("configs/controllers/pid.yaml")
                   << "\nreference: {type: hover, position: [0, 0, -1]}\n";
  LoadOptions o;
  o.overrides = {"reference.position=[0, 0, -2]"};
  const ConfigError e = ScenarioLoadError(f.string(), o);
  // THEN the file and its line are named, not the override
  EXPECT_EQ(e.file(), f.string());
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.key(), "control_period");
  fs::remove_all(dir);
}

TEST(ControllerOption, AnUnknownNameListsTheAvailableControllers) {
  const ConfigError e = LoadError("hover", {}, "nosuch");
  EXPECT_EQ(e.file(), "--controller nosuch");
  EXPECT_NE(std::string(e.what()).find("available: indi, mellinger, pid, se3, tgelqr, tgelqr_integral"), std::string::npos) << e.what();
}

// ---- Files that are not regular, multi-document, not UTF-8 ----

class InputFileTest : public testing::TempDirTest {
 protected:
  std::string Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  std::string Scenario(const std::string& extra_first_lines = "") const {
    return extra_first_lines + "duration: 1.0\nvehicle: " + SourcePath("configs/vehicles/mambo.yaml") +
           "\ncontroller: " + SourcePath("configs/controllers/pid.yaml") +
           "\nreference: {type: hover, position: [0, 0, -1]}\n";
  }
};

TEST_F(InputFileTest, AFifoIsRefusedWithoutBlocking) {
  // GIVEN a FIFO nobody writes to (opening it for reading would wait forever)
  const std::string fifo = (dir_ / "pipe.yaml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  // WHEN it is loaded as a scenario THEN it is refused at once, naming what it is
  const ConfigError e = ScenarioLoadError(fifo);
  EXPECT_EQ(e.file(), fifo);
  EXPECT_NE(std::string(e.what()).find("a FIFO"), std::string::npos) << e.what();
}

TEST_F(InputFileTest, ADirectoryIsNamedAsOne) {
  const ConfigError e = ScenarioLoadError(dir_.string());
  EXPECT_NE(std::string(e.what()).find("expected a regular file, this is a directory"), std::string::npos) << e.what();
}

TEST_F(InputFileTest, ASymlinkLoopSaysWhy) {
  fs::create_symlink(dir_ / "b.yaml", dir_ / "a.yaml");
  fs::create_symlink(dir_ / "a.yaml", dir_ / "b.yaml");
  const ConfigError e = ScenarioLoadError((dir_ / "a.yaml").string());
  EXPECT_NE(std::string(e.what()).find(std::strerror(ELOOP)), std::string::npos) << e.what();
  const ConfigError missing = ScenarioLoadError((dir_ / "none.yaml").string());
  EXPECT_NE(std::string(missing.what()).find(std::strerror(ENOENT)), std::string::npos) << missing.what();
}

TEST_F(InputFileTest, AMissingReferencedFileNamesTheReferenceAndTheReason) {
  const std::string p = Write("s.yaml", "duration: 1.0\nvehicle: nothere.yaml\n");
  const ConfigError e = ScenarioLoadError(p);
  EXPECT_EQ(e.file(), p);
  EXPECT_EQ(e.key(), "vehicle");
  EXPECT_NE(std::string(e.what()).find(std::strerror(ENOENT)), std::string::npos) << e.what();
}

TEST_F(InputFileTest, ASecondYamlDocumentIsRefusedAtItsLine) {
  // yaml-cpp's Load would keep the first document and drop the second without a word.
  const std::string p = Write("s.yaml", Scenario() + "---\nduration: 2.0\n");
  const ConfigError e = ScenarioLoadError(p);
  EXPECT_EQ(e.line(), 6) << e.what();  // where the second document's content starts
  EXPECT_NE(std::string(e.what()).find("a second YAML document"), std::string::npos) << e.what();
}

TEST_F(InputFileTest, ACommaWhereAValueShouldBeginIsRefusedAtItsLine) {
  // yaml-cpp 0.7 reports an empty document at such a ',' without consuming it, so its LoadAll
  // returns never and grows without bound; outside [ ] and { } no YAML value can start with ','.
  struct Case {
    std::string text;
    int line;
  };
  const std::vector<Case> cases = {
      {",\n", 1},                             // the whole file
      {"[a]\n,\n", 2},                       // after a flow collection: the next document starts at it
      {"- a\n,\n", 2},                       // at column 0 it ends the block sequence first
      {"---\n,\n", 2},                       // after a document start
      {"&anchor ,\n", 1},                     // after node properties
      {"# comment\n,] more\n", 2},          // the fuzz finding's shape: comments, then a ','
      {"a: 1\n...\n,\n", 3},                 // after a document end
  };
  for (const auto& c : cases) {
    const std::string p = Write("comma.yaml", c.text);
    const ConfigError e = ScenarioLoadError(p);
    EXPECT_EQ(e.file(), p);
    EXPECT_EQ(e.line(), c.line) << ::testing::PrintToString(c.text) << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find("cannot start with ','"), std::string::npos) << e.what();
  }
  // Inside a block mapping yaml-cpp refuses it itself, at its line.
  const ConfigError in_map = ScenarioLoadError(Write("in_map.yaml", Scenario() + ",] more\n"));
  EXPECT_EQ(in_map.line(), 5) << in_map.what();
  EXPECT_NE(std::string(in_map.what()).find("YAML syntax error"), std::string::npos) << in_map.what();
  // A ',' inside a value, or where a flow collection expects one, is YAML as before.
  EXPECT_NO_THROW(LoadScenarioConfig(Write("ok.yaml", Scenario() + "name: \"a, b\"\n")));
  EXPECT_EQ(LoadScenarioConfig(Write("ok2.yaml", Scenario() + "name: a, b\n")).name, "a, b");
}

TEST(FuzzFinding, TheScenarioOnWhichYamlCppNeverReturnedIsAConfigErrorAtItsLine) {
  // fuzz/regressions/scenario: 265 bytes found by the scenario fuzz target; line 3 starts with ','.
  const std::string p = SourcePath("fuzz/regressions/scenario/comma_at_line_start_yaml_cpp_loadall_never_returns.yaml");
  const ConfigError e = ScenarioLoadError(p);
  EXPECT_EQ(e.line(), 3) << e.what();
  EXPECT_NE(std::string(e.what()).find("cannot start with ','"), std::string::npos) << e.what();
}

TEST(SetValue, ACommaValueOrASecondDocumentIsRefusedNamingTheOverride) {
  const ConfigError comma = LoadError("hover", {"duration=,"});
  EXPECT_EQ(comma.file(), "--set duration=,");
  EXPECT_EQ(comma.key(), "duration");
  EXPECT_EQ(comma.line(), 0);
  EXPECT_NE(std::string(comma.what()).find("cannot start with ','"), std::string::npos) << comma.what();
  // yaml-cpp's Load would keep 1 and drop the second document without a word.
  const ConfigError two = LoadError("hover", {"duration=1\n---\n2"});
  EXPECT_EQ(two.key(), "duration");
  EXPECT_NE(std::string(two.what()).find("a second YAML document"), std::string::npos) << two.what();
}

TEST_F(InputFileTest, InvalidUtf8IsRefusedWithFileLineAndKey) {
  // GIVEN a scenario whose line 1 is a name with a byte that is not UTF-8 (0xFF never is)
  const std::string p = Write("s.yaml", Scenario("name: caf\xff\n"));
  const ConfigError e = ScenarioLoadError(p);
  EXPECT_EQ(e.file(), p);
  EXPECT_EQ(e.line(), 1);
  EXPECT_EQ(e.key(), "name");
  EXPECT_NE(std::string(e.what()).find("invalid UTF-8 (byte 0xFF at column 10)"), std::string::npos) << e.what();
  // The same for a nested value, and for an override's value.
  const std::string nested = Write("n.yaml", Scenario() + "disturbance: {force: [0, 0, 0]}\nsensor:\n  seed: \xc3\x28\n");
  const ConfigError n = ScenarioLoadError(nested);
  EXPECT_EQ(n.line(), 7);
  EXPECT_EQ(n.key(), "sensor.seed");
  const ConfigError o = LoadError("hover", {"name=caf\xc3"});
  EXPECT_EQ(o.file(), "--set name=caf\\xC3");
  EXPECT_NE(std::string(o.what()).find("invalid UTF-8"), std::string::npos) << o.what();
}

TEST(Utf8, ValidatorFollowsRfc3629) {
  EXPECT_EQ(InvalidUtf8Offset("plain ascii"), std::string_view::npos);
  EXPECT_EQ(InvalidUtf8Offset("\xc3\xa9t\xc3\xa9 \xe2\x82\xac \xf0\x9f\x9a\x81"), std::string_view::npos);  // été € 🚁
  EXPECT_EQ(InvalidUtf8Offset("ab\xff"), 2u);               // never a UTF-8 byte
  EXPECT_EQ(InvalidUtf8Offset("\xc0\xaf"), 0u);             // overlong '/'
  EXPECT_EQ(InvalidUtf8Offset("\xe0\x80\xaf"), 0u);         // overlong, 3 bytes
  EXPECT_EQ(InvalidUtf8Offset("\xed\xa0\x80"), 0u);         // UTF-16 surrogate U+D800
  EXPECT_EQ(InvalidUtf8Offset("\xf4\x90\x80\x80"), 0u);     // above U+10FFFF
  EXPECT_EQ(InvalidUtf8Offset("x\xe2\x82"), 1u);            // cut short
  EXPECT_EQ(Printable("a\xff\nb"), "a\\xFF\\x0Ab");
}

// ---- Controller design at load ----

TEST(ControllerDesign, BrysonMaximaOutsideTheirBoundsAreRefusedAtTheKey) {
  for (const std::string spec : {"controller.lqr.max_error.x=1e-300", "controller.lqr.max_error.x=1e300",
                                 "controller.lqr.max_input.thrust=1e-300", "controller.lqr.max_error.angle=[2,2,1e9]"}) {
    const ConfigError e = LoadError("hover", {spec}, "tgelqr");
    EXPECT_EQ(e.file(), "--set " + spec) << e.what();
    EXPECT_NE(std::string(e.what()).find("expected a number in [1e-06, 1000000]"), std::string::npos) << e.what();
  }
}

TEST(ControllerDesign, EveryBrysonMaximumAtEitherBoundStillDesigns) {
  // The bounds are where the hover CARE is still solved (config.cpp kBrysonMax): each key alone
  // at 1e-6 and at 1e6, the others at the paper's values, gives a stabilising design.
  const std::vector<std::string> keys = {
      "controller.lqr.max_error.x", "controller.lqr.max_error.y", "controller.lqr.max_error.z",
      "controller.lqr.max_error.u", "controller.lqr.max_error.v", "controller.lqr.max_error.w",
      "controller.lqr.max_input.thrust"};
  for (const auto& key : keys)
    for (const char* v : {"1e-6", "1e6"}) EXPECT_NO_THROW(LoadShipped("hover", "tgelqr", {key + "=" + v})) << key << "=" << v;
  for (const auto& key : {"controller.lqr.max_error.angle", "controller.lqr.max_input.rate"})
    for (const char* v : {"[1e-6, 1e-6, 1e-6]", "[1e6, 1e6, 1e6]"})
      EXPECT_NO_THROW(LoadShipped("hover", "tgelqr", {std::string(key) + "=" + v})) << key << "=" << v;
}

TEST(ControllerDesign, AModelTheLqrCannotBeDesignedForIsAConfigErrorNamingTheOverride) {
  // GIVEN a controller model of 1e300 kg: B's thrust column is 1e-300, uncontrollable in floating
  // point, and the hover CARE has no stabilising solution.
  const ConfigError e = LoadError("hover", {"controller.model.mass=1e300"}, "tgelqr");
  EXPECT_EQ(e.file(), "--set controller.model.mass=1e300");
  EXPECT_EQ(e.key(), "controller.model.mass");
  EXPECT_NE(std::string(e.what()).find("cannot be designed"), std::string::npos) << e.what();
  // In a sweep or a regression case the same run is a config_error row, not an error.
  LoadOptions o;
  o.controller = "tgelqr";
  o.overrides = {"controller.model.mass=1e300", "duration=0.1"};
  o.search_dirs = {MAMBOSIM_SOURCE_DIR};
  const RunOutcome r = ExecuteRun(SourcePath("scenarios/hover.yaml"), o);
  EXPECT_EQ(r.status, kStatusConfigError) << r.message;
}

// ---- Non-finite controller output ----

TEST(NonFiniteCommands, EndTheRunAsControllerFailedAtThatStep) {
  // GIVEN attitude noise of 1e308 rad: the measured attitude, and so the PID's commands, are NaN
  const ScenarioConfig c = LoadShipped("hover", "pid", {"sensor.attitude_noise=1e308", "duration=1"});
  SampleOutput keep;
  keep.keep_log = true;
  const RunResult r = RunScenario(c, keep);
  // THEN the run ends at the first step, as the controller's failure, not CVODE's
  EXPECT_EQ(r.report.status, RunStatus::kControllerFailed) << r.report.message;
  EXPECT_NE(r.report.message.find("t = 0.0000 s: non-finite controller output"), std::string::npos) << r.report.message;
  // AND nothing non-finite was logged or held
  for (const auto& s : r.sim.log) EXPECT_TRUE(s.motor_cmd.allFinite());
  EXPECT_EQ(r.report.cvode.steps, 0);
}

// ---- Baselines ----

class BaselineInputTest : public testing::TempDirTest {
 protected:
  std::string Write(const std::string& text) {
    const fs::path p = dir_ / "case.yaml";
    std::ofstream(p) << text;
    return p.string();
  }
  std::string Head() const { return "scenario: " + SourcePath("scenarios/hover.yaml") + "\n"; }
};

TEST_F(BaselineInputTest, AnchorsAndAliasesAreRefusedAtLoad) {
  const std::string p = Write(Head() + "controller: pid\nmetrics:\n  rmse_position_x_m: &t {value: 0.1, abs_tol: 1.0e-6}\n"
                                       "  rmse_position_y_m: *t\n");
  try {
    LoadBaseline(p);
    FAIL() << "anchors accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.line(), 4) << e.what();
    EXPECT_NE(std::string(e.what()).find("anchors and aliases"), std::string::npos) << e.what();
  }
}

TEST_F(BaselineInputTest, AnUnknownOverrideOrControllerIsABadBaselineAtItsLine) {
  const std::vector<std::string> search{MAMBOSIM_SOURCE_DIR};
  const BaselineCase key = LoadBaseline(
      Write(Head() + "controller: pid\noverrides:\n  duration: 1.0\n  no.such: 1\nmetrics:\n  rmse_position_x_m: {abs_tol: 1}\n"));
  try {
    CheckBaselineCase(key, search);
    FAIL() << "unknown key accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), key.file);
    EXPECT_EQ(e.line(), 5) << e.what();
    EXPECT_EQ(e.key(), "overrides.no.such") << e.what();
  }
  const BaselineCase ctl = LoadBaseline(Write(Head() + "controller: nosuch\nmetrics:\n  rmse_position_x_m: {abs_tol: 1}\n"));
  try {
    CheckBaselineCase(ctl, search);
    FAIL() << "unknown controller accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.line(), 2) << e.what();
    EXPECT_EQ(e.key(), "controller") << e.what();
    EXPECT_NE(std::string(e.what()).find("available: indi, mellinger, pid"), std::string::npos) << e.what();
  }
}

TEST_F(BaselineInputTest, UpdateWritesEverySpellingOfAValue) {
  // GIVEN values written as a number, null, ~, nothing, nothing before a comment, and no value key
  const std::string text = Head() + "metrics:\n"
                                    "  rmse_position_x_m: {value: 1.5, abs_tol: 1}\n"
                                    "  rmse_position_y_m: {value: null, abs_tol: 1}\n"
                                    "  rmse_position_z_m:\n    value: ~\n    abs_tol: 1\n"
                                    "  rmse_position_3d_m:\n    value:\n    abs_tol: 1\n"
                                    "  max_position_error_m:\n    value: # filled in by --update\n    abs_tol: 1\n"
                                    "  final_position_error_m: {abs_tol: 1}\n";
  const BaselineCase c = LoadBaseline(Write(text));
  RunReport report;
  report.metrics.rmse_position = Vector3d(0.125, 0.25, 0.375);
  report.metrics.rmse_position_3d = 0.5;
  report.metrics.max_position_error = 0.625;
  report.metrics.final_position_error = 0.75;
  // WHEN the values are rewritten THEN the file loads again with exactly the run's values
  const std::string updated = UpdatedBaselineText(text, c, report);
  const BaselineCase again = LoadBaseline(Write(updated));
  ASSERT_EQ(again.metrics.size(), 6u);
  const std::vector<double> want = {0.125, 0.25, 0.375, 0.5, 0.625, 0.75};
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(again.metrics[i].value, want[i]) << again.metrics[i].name;
  EXPECT_NE(updated.find("# filled in by --update"), std::string::npos) << updated;
}

}  // namespace
}  // namespace mambosim
