// Sweeps: expansion order, reproducible sampling, failures as rows, determinism across --jobs,
// shards + merge == unsharded byte for byte, crash-safe resume, strict sweep files; baselines.
// Runs are 1 s flights so the whole suite stays fast.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include <mambosim/sweep/baseline.h>
#include <mambosim/sweep/journal.h>
#include <mambosim/sweep/merge.h>
#include <mambosim/sweep/runner.h>
#include <mambosim/sweep/stats.h>
#include <mambosim/sweep/summary.h>
#include <mambosim/sweep/sweep.h>
#include "test_helpers.h"

namespace mambosim {
namespace {
namespace fs = std::filesystem;
using testing::SourcePath;

using testing::ReadFile;

class SweepTest : public testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    // A 1 s step response: short, but with non-trivial metrics.
    std::ofstream(dir_ / "base.yaml") << "name: quick_step\n"
                                      << "duration: 1.0\n"
                                      << "vehicle: " << SourcePath("configs/vehicles/mambo.yaml") << "\n"
                                      << "controller: " << SourcePath("configs/controllers/pid.yaml") << "\n"
                                      << "reference:\n  type: step\n  position: [0, 0, -1]\n"
                                      << "  step: [0.2, 0, 0]\n  step_time: 0.2\n";
  }

  std::string WriteSweep(const std::string& body, const std::string& name = "sweep.yaml") {
    const fs::path p = dir_ / name;
    std::ofstream(p) << "scenario: base.yaml\n" << body;
    return p.string();
  }
  SweepOptions Options(const std::string& out, int jobs = 2) const {
    SweepOptions o;
    o.jobs = jobs;
    o.out_dir = (dir_ / out).string();
    o.progress = false;
    o.search_dirs = {MAMBOSIM_SOURCE_DIR};
    return o;
  }
  ConfigError ErrorOf(const std::string& body) {
    const std::string path = WriteSweep(body, "bad.yaml");
    try {
      const SweepSpec spec = LoadSweep(path);
      CheckSweepParameters(spec, {MAMBOSIM_SOURCE_DIR});
    } catch (const ConfigError& e) {
      return e;
    }
    ADD_FAILURE() << "no ConfigError for:\n" << body;
    return ConfigError("", 0, "", "");
  }

  // Six runs: a 2-point grid (with the controller as a parameter) × 3 noise samples.
  static constexpr const char* kSixRuns =
      "grid:\n"
      "  controller: [pid]\n"
      "  controller.gains.xy.p: [0.2, 0.24]\n"
      "random:\n"
      "  samples: 3\n"
      "  seed: 7\n"
      "  parameters:\n"
      "    sensor.position_noise: {uniform: [0.0, 0.002]}\n"
      "    sensor.seed: {integer: [1, 1000]}\n";
};

TEST_F(SweepTest, GridIsCartesianProductFirstKeySlowest) {
  // GIVEN two grid blocks and 2 random samples
  const SweepSpec spec = LoadSweep(WriteSweep(
      "grid:\n"
      "  - vehicle.mass: [0.06, 0.07]\n"
      "    disturbance.wind: [[0, 0, 0], [1, 0, 0], [0, 1e0, 0]]\n"
      "  - controller.gains.xy.p: [0.3]\n"
      "random:\n  samples: 2\n  seed: 1\n  parameters:\n    sensor.rate_noise: {uniform: [0, 1]}\n"));
  // WHEN expanded
  const auto cols = ParameterColumns(spec);
  const auto runs = ExpandSweep(spec);
  // THEN columns follow first appearance, runs = (2·3 + 1) grid points × 2 samples, last key fastest
  ASSERT_EQ(cols, (std::vector<std::string>{"vehicle.mass", "disturbance.wind", "controller.gains.xy.p",
                                            "sensor.rate_noise"}));
  ASSERT_EQ(runs.size(), 14u);
  const std::vector<std::pair<std::string, std::string>> expected_points = {
      {"0.06", "[0, 0, 0]"}, {"0.06", "[1, 0, 0]"}, {"0.06", "[0, 1, 0]"},
      {"0.07", "[0, 0, 0]"}, {"0.07", "[1, 0, 0]"}, {"0.07", "[0, 1, 0]"}};
  for (std::size_t p = 0; p < expected_points.size(); ++p) {
    for (std::size_t s = 0; s < 2; ++s) {
      const SweepRun& r = runs[2 * p + s];
      EXPECT_EQ(r.id, static_cast<int>(2 * p + s));
      EXPECT_EQ(*r.values[0], expected_points[p].first);
      EXPECT_EQ(*r.values[1], expected_points[p].second);
      EXPECT_FALSE(r.values[2].has_value());
      // Sample s has the same draw at every grid point (common random numbers).
      EXPECT_EQ(*r.values[3], *runs[s].values[3]);
    }
  }
  EXPECT_FALSE(runs[12].values[0].has_value());
  EXPECT_EQ(*runs[12].values[2], "0.3");
  EXPECT_NE(*runs[12].values[3], *runs[13].values[3]);
  // The controller column selects the controller; other values become --set overrides in order.
  const LoadOptions lo = RunLoadOptions(spec, cols, runs[3], {});
  EXPECT_EQ(lo.overrides, (std::vector<std::string>{"vehicle.mass=0.06", "disturbance.wind=[1, 0, 0]",
                                                    "sensor.rate_noise=" + *runs[3].values[3]}));
}

TEST_F(SweepTest, RandomSamplesReproducibleAndWithinBounds) {
  RandomParameter u{"a.b", 0, Distribution::kUniform, -2.0, 3.0, {}, false, {}, false};
  RandomParameter n{"a.c", 0, Distribution::kNormal, 1.0, 0.5, {}, false, {}, false};
  RandomParameter k{"a.d", 0, Distribution::kInteger, 5.0, 9.0, {}, false, {}, false};
  RandomParameter c{"a.e", 0, Distribution::kChoice, 0.0, 0.0, {"x", "y", "z"}, false, {}, false};
  constexpr int kSamples = 4000;
  double sum = 0.0, sum_sq = 0.0;
  std::set<std::string> ints, choices;
  for (int s = 0; s < kSamples; ++s) {
    const double vu = std::stod(SampleValue(u, 42, s));
    EXPECT_GE(vu, -2.0);
    EXPECT_LE(vu, 3.0);
    const double vn = std::stod(SampleValue(n, 42, s));
    sum += vn;
    sum_sq += vn * vn;
    const int vk = std::stoi(SampleValue(k, 42, s));
    EXPECT_GE(vk, 5);
    EXPECT_LE(vk, 9);
    ints.insert(SampleValue(k, 42, s));
    choices.insert(SampleValue(c, 42, s));
    // A pure function of (seed, sample, key).
    EXPECT_EQ(SampleValue(u, 42, s), SampleValue(u, 42, s));
  }
  EXPECT_EQ(ints.size(), 5u);     // every integer in [5, 9] drawn
  EXPECT_EQ(choices.size(), 3u);  // every choice drawn
  // Normal moments: with 4000 samples the standard errors are 0.008 (mean) and ~0.006 (std).
  const double mean = sum / kSamples, sd = std::sqrt(sum_sq / kSamples - mean * mean);
  EXPECT_NEAR(mean, 1.0, 0.05);
  EXPECT_NEAR(sd, 0.5, 0.05);
  EXPECT_NE(SampleValue(u, 42, 0), SampleValue(u, 43, 0));
  // Whole sweeps: same file → same runs; adding a parameter leaves the others' draws alone.
  const std::string one = "random:\n  samples: 5\n  seed: 3\n  parameters:\n    sensor.rate_noise: {uniform: [0, 1]}\n";
  const std::string two = one + "    sensor.position_noise: {normal: [0, 1]}\n";
  const auto r1 = ExpandSweep(LoadSweep(WriteSweep(one, "one.yaml")));
  const auto r1b = ExpandSweep(LoadSweep(WriteSweep(one, "one_again.yaml")));
  const auto r2 = ExpandSweep(LoadSweep(WriteSweep(two, "two.yaml")));
  ASSERT_EQ(r1.size(), 5u);
  for (std::size_t i = 0; i < r1.size(); ++i) {
    EXPECT_EQ(r1[i].values, r1b[i].values);
    EXPECT_EQ(r1[i].values[0], r2[i].values[0]);
  }
}

TEST_F(SweepTest, FailingRunsAreRowsAndTheOthersComplete) {
  // GIVEN a run diving at 8 m/s from 1 m (more than the thrust can stop: a ground strike) and a
  // run with a negative mass (rejected by the config); only the first values are checked up front
  const std::string path = WriteSweep(
      "overrides:\n  duration: 1.5\n"
      "grid:\n"
      "  - initial_state.velocity_offset: [[0, 0, 0], [0, 0, 8]]\n"
      "  - vehicle.mass: [0.07, -1.0]\n");
  // WHEN swept
  const SweepOutcome o = RunSweep(LoadSweep(path), Options("out"));
  // THEN every run has a row: one crashed, one is a config error, the other two completed
  EXPECT_EQ(o.rows, 4);
  EXPECT_EQ(o.completed, 2);
  EXPECT_FALSE(o.AllCompleted());
  EXPECT_EQ(o.statuses.count("crashed"), 1u);
  EXPECT_EQ(o.statuses.count("config_error"), 1u);
  std::ifstream in(o.summary_path);
  std::string line;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> f;
  while (std::getline(in, line)) {
    ASSERT_TRUE(SplitCsvLine(line, f));
    rows.push_back(f);
  }
  ASSERT_EQ(rows.size(), 5u);
  const std::size_t status = StatusColumn({"initial_state.velocity_offset", "vehicle.mass"});
  EXPECT_EQ(rows[0][status], "status");
  EXPECT_EQ(rows[1][status], "completed");
  EXPECT_EQ(rows[2][status], "crashed");
  EXPECT_EQ(rows[2][1], "[0, 0, 8]");
  EXPECT_FALSE(rows[2].back().empty());  // why it ended
  EXPECT_EQ(rows[3][status], "completed");
  EXPECT_EQ(rows[3][1], "");  // not a parameter of this block
  EXPECT_EQ(rows[4][status], "config_error");
  EXPECT_NE(rows[4].back().find("vehicle.mass"), std::string::npos) << rows[4].back();
  EXPECT_EQ(rows[4][status + 1], "");  // no metrics for a run that never started
}

TEST_F(SweepTest, ResultsDoNotDependOnJobs) {
  const SweepSpec spec = LoadSweep(WriteSweep(kSixRuns));
  const SweepOutcome a = RunSweep(spec, Options("jobs1", 1));
  const SweepOutcome b = RunSweep(spec, Options("jobs2", 2));
  EXPECT_EQ(a.rows, 6);
  EXPECT_TRUE(a.AllCompleted());
  EXPECT_EQ(ReadFile(a.summary_path), ReadFile(b.summary_path));
}

TEST_F(SweepTest, MergedShardsEqualUnshardedByteForByte) {
  const SweepSpec spec = LoadSweep(WriteSweep(kSixRuns));
  const SweepOutcome whole = RunSweep(spec, Options("whole"));
  std::vector<std::string> shard_dirs;
  for (int k = 1; k <= 3; ++k) {
    SweepOptions o = Options("shard" + std::to_string(k));
    o.shard = ParseShard(std::to_string(k) + "/3");
    const SweepOutcome s = RunSweep(spec, o);
    EXPECT_EQ(s.rows, 2);  // ids k-1 and k+2
    shard_dirs.push_back(o.out_dir);
  }
  const SweepOutcome merged = MergeSweeps(shard_dirs, (dir_ / "merged").string());
  EXPECT_TRUE(merged.missing.empty());
  EXPECT_TRUE(merged.AllCompleted());
  EXPECT_EQ(ReadFile(whole.summary_path), ReadFile(merged.summary_path));
  // Wall times are kept per run, beside the summary.
  const std::string timing = ReadFile(dir_ / "merged" / "timing.csv");
  EXPECT_EQ(std::count(timing.begin(), timing.end(), '\n'), 7);
}

TEST_F(SweepTest, ResumeAfterCrashRerunsOnlyMissingRuns) {
  const SweepSpec spec = LoadSweep(WriteSweep(kSixRuns));
  const SweepOutcome whole = RunSweep(spec, Options("whole"));
  // GIVEN a crashed sweep: its journal has the header, rows 4 and 1, and half of row 2
  const fs::path crashed = dir_ / "crashed";
  fs::create_directories(crashed);
  fs::copy_file(dir_ / "whole" / "sweep.json", crashed / "sweep.json");
  std::map<int, std::string> lines;
  {
    std::ifstream in(dir_ / "whole" / "journal.csv");
    std::string line, header;
    std::getline(in, header);
    lines[-1] = header;
    while (std::getline(in, line)) lines[std::stoi(line)] = line;
  }
  std::ofstream(crashed / "journal.csv") << lines[-1] << "\n" << lines[4] << "\n" << lines[1] << "\n"
                                         << lines[2].substr(0, lines[2].size() / 2);
  // WHEN resumed
  SweepOptions o = Options("crashed");
  o.resume = true;
  const SweepOutcome r = RunSweep(spec, o);
  // THEN only the 4 missing runs ran and the summary is the uninterrupted one
  EXPECT_EQ(r.skipped, 2);
  EXPECT_EQ(r.ran, 4);
  EXPECT_EQ(ReadFile(whole.summary_path), ReadFile(r.summary_path));
  // A second resume has nothing to do.
  EXPECT_EQ(RunSweep(spec, o).ran, 0);
  // Without --resume, or with another sweep, the directory is refused.
  EXPECT_THROW(RunSweep(spec, Options("crashed")), std::runtime_error);
  const SweepSpec other = LoadSweep(WriteSweep("grid:\n  controller.gains.xy.p: [0.2]\n", "other.yaml"));
  EXPECT_THROW(RunSweep(other, o), std::runtime_error);
}

TEST_F(SweepTest, MergeRejectsOtherSweepsAndReportsMissingIds) {
  const SweepSpec spec = LoadSweep(WriteSweep(kSixRuns));
  std::vector<std::string> dirs;
  for (int k : {1, 3}) {
    SweepOptions o = Options("shard" + std::to_string(k));
    o.shard = ParseShard(std::to_string(k) + "/3");
    RunSweep(spec, o);
    dirs.push_back(o.out_dir);
  }
  // Shard 2/3 is missing: ids 1 and 4.
  const SweepOutcome m = MergeSweeps(dirs, (dir_ / "merged").string());
  EXPECT_EQ(m.missing, (std::vector<int>{1, 4}));
  EXPECT_FALSE(m.AllCompleted());
  // The same shard twice: duplicate ids.
  EXPECT_THROW(MergeSweeps({dirs[0], dirs[0]}, (dir_ / "dup").string()), ConfigError);
  // A shard of another sweep.
  SweepOptions o = Options("other");
  RunSweep(LoadSweep(WriteSweep("grid:\n  controller.gains.xy.p: [0.2, 0.3]\n", "other.yaml")), o);
  try {
    MergeSweeps({dirs[0], o.out_dir}, (dir_ / "mixed").string());
    ADD_FAILURE() << "merged shards of different sweeps";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "fingerprint");
    EXPECT_NE(std::string(e.what()).find("different sweep"), std::string::npos);
  }
  EXPECT_THROW(ParseShard("0/3"), ConfigError);
  EXPECT_THROW(ParseShard("4/3"), ConfigError);
  EXPECT_THROW(ParseShard("1-3"), ConfigError);
}

TEST_F(SweepTest, SweepFileErrorsNameFileKeyAndLine) {
  struct Case {
    std::string body, key;
    int line;  // 1 = the scenario: line WriteSweep puts first
    std::string what;
  };
  const std::vector<Case> cases = {
      {"grid:\n  vehicle.mass: [0.06]\nsamples: 3\n", "samples", 4, "unknown key"},
      {"grid:\n  vehicle.mass: 0.06\n", "grid.vehicle.mass", 3, "non-empty list"},
      {"grid:\n  vehicle.mass: [0.06, {}]\n", "grid.vehicle.mass[1]", 3, "non-empty mapping"},
      // A mapping value sets the keys below its parameter: below a number there are none.
      {"grid:\n  vehicle.mass: [{a: 1}]\n", "vehicle.mass", 3, "not a section"},
      {"random:\n  samples: 2\n  parameters:\n    sensor.rate_noise: {uniform: [0, 1]}\n", "random.seed", 3, "missing"},
      {"random:\n  samples: 2\n  seed: 1\n  parameters:\n    sensor.rate_noise: {uniform: [1, 0]}\n",
       "random.parameters.sensor.rate_noise.uniform", 6, "lo ≤ hi"},
      {"random:\n  samples: 2\n  seed: 1\n  parameters:\n    sensor.rate_noise: {gauss: [1, 0]}\n",
       "random.parameters.sensor.rate_noise.gauss", 6, "unknown key"},
      {"random:\n  samples: 0\n  seed: 1\n  parameters:\n    sensor.rate_noise: {uniform: [0, 1]}\n",
       "random.samples", 3, "integer"},
      // Typo'd config key: caught before anything runs, at the parameter's line.
      {"grid:\n  vehicle.mass: [0.06]\n  sensor.positon_noise: [0.0, 0.1]\n", "sensor.positon_noise", 4, "unknown key"},
      {"grid:\n  controller: [no_such_controller]\n", "controller", 3, "no_such_controller"},
      {"overrides:\n  duration: -1\ngrid:\n  vehicle.mass: [0.06]\n", "duration", 3, "(0, 3600]"},
      {"overrides:\n  vehicle.mass: 1\ngrid:\n  vehicle.mass: [0.06]\n", "vehicle.mass", 5, "one place"},
      // A value with a line break would split its journal row (resume would re-fly it forever).
      {"grid:\n  name: [\"a\\nb\"]\n", "grid.name[0]", 3, "one-line"},
  };
  for (const auto& c : cases) {
    const ConfigError e = ErrorOf(c.body);
    EXPECT_EQ(e.file(), (dir_ / "bad.yaml").string()) << c.body;
    EXPECT_EQ(e.key(), c.key) << c.body << e.what();
    EXPECT_EQ(e.line(), c.line) << c.body << e.what();
    EXPECT_NE(std::string(e.what()).find(c.what), std::string::npos) << e.what();
  }
  // No scenario.
  std::ofstream(dir_ / "noscen.yaml") << "grid:\n  vehicle.mass: [0.06]\n";
  EXPECT_THROW(LoadSweep((dir_ / "noscen.yaml").string()), ConfigError);
}

TEST(SummaryCsv, FieldsRoundTrip) {
  const std::vector<std::string> f = {"1", "[1, 0, 0]", "say \"hi\"", "", "plain"};
  std::vector<std::string> back;
  ASSERT_TRUE(SplitCsvLine(CsvLine(f), back));
  EXPECT_EQ(back, f);
  EXPECT_FALSE(SplitCsvLine("1,\"open", back));
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(22675.0, true), "22675");
  EXPECT_EQ(FormatNumber(std::nan("")), "");
}

class BaselineTest : public SweepTest {};

TEST_F(BaselineTest, UpdateFillsMissingValuesThenTheCasePasses) {
  // GIVEN a new baseline file: one value null, one missing, one in block style, with comments
  const fs::path file = dir_ / "case.yaml";
  std::ofstream(file) << "# justification stays\n"
                      << "scenario: base.yaml\ncontroller: pid\n"
                      << "overrides:\n  duration: 0.5\n"
                      << "metrics:\n"
                      << "  rmse_position_3d_m: {value: null, rel_tol: 1.0e-3, abs_tol: 1.0e-6}  # comment stays\n"
                      << "  max_position_error_m: {rel_tol: 1.0e-3}\n"
                      << "  cvode_steps:\n    value:\n    rel_tol: 0.01\n";
  BaselineCase c = LoadBaseline(file.string());
  const RunOutcome run = RunBaselineCase(c, {MAMBOSIM_SOURCE_DIR});
  ASSERT_EQ(run.status, "completed") << run.message;
  // WHEN checked before --update THEN missing values fail
  EXPECT_FALSE(CheckBaseline(c, run).pass);
  // WHEN updated
  UpdateBaseline(c, run.report);
  const std::string text = ReadFile(file);
  EXPECT_NE(text.find("# justification stays"), std::string::npos);
  EXPECT_NE(text.find("# comment stays"), std::string::npos);
  c = LoadBaseline(file.string());
  // THEN the stored values are this run's, exactly, and the case passes
  ASSERT_EQ(c.metrics.size(), 3u);
  EXPECT_EQ(*c.metrics[0].value, run.report.metrics.rmse_position_3d);
  EXPECT_EQ(*c.metrics[1].value, run.report.metrics.max_position_error);
  EXPECT_EQ(*c.metrics[2].value, static_cast<double>(run.report.cvode.steps));
  EXPECT_EQ(*c.metrics[0].rel_tol, 1e-3);
  EXPECT_TRUE(CheckBaseline(c, RunBaselineCase(c, {MAMBOSIM_SOURCE_DIR})).pass);
  // A value moved beyond max(abs, rel·|value|) fails; inside it passes.
  BaselineCase moved = c;
  moved.metrics[0].value = *c.metrics[0].value * (1.0 + 2e-3);
  EXPECT_FALSE(CheckBaseline(moved, run).pass);
  moved.metrics[0].value = *c.metrics[0].value * (1.0 + 5e-4);
  EXPECT_TRUE(CheckBaseline(moved, run).pass);
}

TEST_F(BaselineTest, ShippedBaselinesParse) {
  const auto files = FindBaselineFiles({SourcePath("tests/baselines")});
  EXPECT_GE(files.size(), 4u);
  for (const auto& f : files) {
    const BaselineCase c = LoadBaseline(f);
    EXPECT_FALSE(c.metrics.empty()) << f;
  }
}

TEST_F(BaselineTest, BadBaselineFilesNameKeyAndLine) {
  std::ofstream(dir_ / "bad.yaml") << "scenario: base.yaml\nmetrics:\n  rmse_position_3d_m: {value: 1}\n";
  try {
    LoadBaseline((dir_ / "bad.yaml").string());
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "metrics.rmse_position_3d_m");
    EXPECT_EQ(e.line(), 3);
  }
  std::ofstream(dir_ / "bad2.yaml") << "scenario: base.yaml\nmetrics:\n  rmse_4d_m: {value: 1, abs_tol: 1}\n";
  EXPECT_THROW(LoadBaseline((dir_ / "bad2.yaml").string()), ConfigError);
}

TEST_F(BaselineTest, LowerIsBetterPassesImprovementsAndReportsThem) {
  std::ofstream(dir_ / "one.yaml") << "scenario: base.yaml\ncontroller: pid\noverrides: {duration: 0.5}\n"
                                   << "metrics:\n  rmse_position_3d_m: {value: null, rel_tol: 1.0e-3, lower_is_better: true}\n";
  BaselineCase c = LoadBaseline((dir_ / "one.yaml").string());
  ASSERT_TRUE(c.metrics[0].lower_is_better);
  const RunOutcome run = RunBaselineCase(c, {MAMBOSIM_SOURCE_DIR});
  ASSERT_EQ(run.status, "completed") << run.message;
  const double now = run.report.metrics.rmse_position_3d;
  // A stored value 10 % worse than now: the run improved on it, which passes and says so.
  c.metrics[0].value = 1.1 * now;
  CaseCheck k = CheckBaseline(c, run);
  EXPECT_TRUE(k.pass);
  EXPECT_TRUE(k.metrics[0].improved);
  // Within the tolerance: a plain pass. 10 % better than now stored: a regression.
  c.metrics[0].value = now * (1.0 - 5e-4);
  k = CheckBaseline(c, run);
  EXPECT_TRUE(k.pass);
  EXPECT_FALSE(k.metrics[0].improved);
  c.metrics[0].value = 0.9 * now;
  EXPECT_FALSE(CheckBaseline(c, run).pass);
  // Two-sided (the default) fails the same improvement.
  c.metrics[0].lower_is_better = false;
  c.metrics[0].value = 1.1 * now;
  EXPECT_FALSE(CheckBaseline(c, run).pass);
  std::ofstream(dir_ / "bad.yaml") << "scenario: base.yaml\nmetrics:\n  rmse_position_3d_m: {abs_tol: 1, lower_is_better: yes please}\n";
  EXPECT_THROW(LoadBaseline((dir_ / "bad.yaml").string()), ConfigError);
}

// ---- Richer parameters: zip, mapping values, relative per-component draws, growing samples. ----

TEST_F(SweepTest, ZipStepsListsInLockstep) {
  const SweepSpec spec = LoadSweep(WriteSweep(
      "grid:\n  zip:\n    controller.gains.xy.p: [0.1, 0.2, 0.3]\n    controller.gains.xy.d: [0.05, 0.1, 0.15]\n"
      "  controller.gains.altitude.p: [0.7, 0.8]\n"));
  const auto runs = ExpandSweep(spec);
  ASSERT_EQ(runs.size(), 6u);  // 3 zipped × 2, not 3 × 3 × 2
  // The zip is the slower axis (written first); its two keys move together.
  EXPECT_EQ(*runs[0].values[0], "0.1");
  EXPECT_EQ(*runs[0].values[1], "0.05");
  EXPECT_EQ(*runs[1].values[2], "0.8");
  EXPECT_EQ(*runs[4].values[0], "0.3");
  EXPECT_EQ(*runs[4].values[1], "0.15");
  const ConfigError e = ErrorOf("grid:\n  zip:\n    duration: [0.5, 1]\n    controller.gains.xy.p: [0.1]\n");
  EXPECT_EQ(e.key(), "grid.zip.controller.gains.xy.p");
  EXPECT_EQ(e.line(), 5);
}

TEST_F(SweepTest, MappingValuesSetTheKeysBelow) {
  const SweepSpec spec = LoadSweep(WriteSweep("grid:\n  controller.gains.xy: [{p: 0.2, d: 0.05}, {p: 0.3}]\n"));
  const auto cols = ParameterColumns(spec);
  const auto runs = ExpandSweep(spec);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(*runs[0].values[0], "{p: 0.2, d: 0.05}");
  const LoadOptions lo = RunLoadOptions(spec, cols, runs[0], {});
  EXPECT_EQ(lo.overrides, (std::vector<std::string>{"controller.gains.xy.p=0.2", "controller.gains.xy.d=0.05"}));
  const ScenarioConfig c = LoadScenarioConfig(spec.scenario, RunLoadOptions(spec, cols, runs[1], {}));
  EXPECT_EQ(c.controller.Params<PidParams>().xy_p, 0.3);
  EXPECT_EQ(c.controller.Params<PidParams>().xy_d, 0.1);  // the file's value, untouched
}

TEST_F(SweepTest, ScaleDrawsEachComponentAroundTheBaseValue) {
  // GIVEN the Mambo's inertia (5.82857e-5, 7.16914e-5, 1e-4) scaled by N(1, 0.05) per axis and
  // its mass by U(0.9, 1.1), 400 samples.
  const SweepSpec spec = LoadSweep(WriteSweep("random:\n  samples: 400\n  seed: 7\n  parameters:\n"
                                              "    vehicle.inertia: {scale: {normal: [1, 0.05]}}\n"
                                              "    vehicle.mass: {scale: {uniform: [0.9, 1.1]}}\n"));
  const Vector3d base(5.82857e-5, 7.16914e-5, 1.0e-4);
  std::vector<Vector3d> factors;
  std::vector<double> mass;
  for (const auto& run : ExpandSweep(spec)) {
    const ScenarioConfig c = LoadScenarioConfig(spec.scenario, RunLoadOptions(spec, ParameterColumns(spec), run, {}));
    factors.push_back(c.vehicle.inertia_diag.cwiseQuotient(base));
    mass.push_back(c.vehicle.mass / 0.063);
  }
  // THEN each axis' factor has mean 1 and σ 0.05 (the mean within 4 standard errors,
  // 4·0.05/√400 = 0.01; the sample σ within 15 %), the axes are uncorrelated (|r| < 4/√400 = 0.2),
  // and the mass factors stay in [0.9, 1.1].
  const double n = static_cast<double>(factors.size());
  Vector3d mean = Vector3d::Zero();
  for (const auto& f : factors) mean += f / n;
  Vector3d var = Vector3d::Zero();
  for (const auto& f : factors) var += (f - mean).cwiseAbs2() / (n - 1);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(mean[i], 1.0, 0.01) << i;
    EXPECT_NEAR(std::sqrt(var[i]), 0.05, 0.0075) << i;
  }
  double cov01 = 0.0;
  for (const auto& f : factors) cov01 += (f[0] - mean[0]) * (f[1] - mean[1]) / (n - 1);
  EXPECT_LT(std::abs(cov01 / std::sqrt(var[0] * var[1])), 0.2);
  for (double m : mass) {
    EXPECT_GE(m, 0.9 - 1e-15);
    EXPECT_LE(m, 1.1 + 1e-15);
  }
  // A scale needs a numeric base value.
  const ConfigError e = ErrorOf("random:\n  samples: 2\n  seed: 1\n  parameters:\n"
                                "    reference.type: {scale: {normal: [1, 0.1]}}\n");
  EXPECT_EQ(e.key(), "reference.type");
  EXPECT_EQ(e.line(), 6);
}

TEST_F(SweepTest, MoreSamplesResumeAFinishedMonteCarlo) {
  // GIVEN a finished Monte Carlo of 2 grid points × 3 samples.
  const std::string body = "grid:\n  controller.gains.xy.p: [0.2, 0.3]\nrandom:\n  samples: {}\n  seed: 5\n"
                           "  parameters:\n    sensor.position_noise: {uniform: [0, 0.01]}\n    sensor.seed: {integer: [1, 1000]}\n";
  auto with = [&](int n) {
    std::string b = body;
    b.replace(b.find("{}"), 2, std::to_string(n));
    return b;
  };
  const SweepOptions o = Options("mc");
  RunSweep(LoadSweep(WriteSweep(with(3), "mc3.yaml")), o);
  const std::string small = ReadFile(dir_ / "mc" / "summary.csv");
  // WHEN the samples are raised to 5 and the sweep resumed
  SweepOptions resume = o;
  resume.resume = true;
  const SweepOutcome r = RunSweep(LoadSweep(WriteSweep(with(5), "mc3.yaml")), resume);
  // THEN only the 4 new runs fly, and the summary equals a fresh 5-sample sweep's byte for byte.
  EXPECT_EQ(r.ran, 4);
  EXPECT_EQ(r.skipped, 6);
  RunSweep(LoadSweep(WriteSweep(with(5), "mc5.yaml")), Options("fresh"));
  EXPECT_EQ(ReadFile(dir_ / "mc" / "summary.csv"), ReadFile(dir_ / "fresh" / "summary.csv"));
  EXPECT_NE(small, ReadFile(dir_ / "mc" / "summary.csv"));
  // A changed parameter is still another sweep.
  std::string other = with(6);
  other.replace(other.find("0.01"), 4, "0.02");
  EXPECT_THROW(RunSweep(LoadSweep(WriteSweep(other, "mc3.yaml")), resume), std::runtime_error);
}

TEST_F(SweepTest, EstimatorSweepsCarryTheEstimationMetrics) {
  // GIVEN a sweep whose second grid value switches the Simulink estimator on (the probe flies the
  // first, truth: the other value is probed too), × 2 controller gains
  const SweepSpec spec = LoadSweep(WriteSweep("grid:\n  estimator.type: [truth, simulink]\n"
                                              "  controller.gains.xy.p: [0.2, 0.24]\n"));
  bool estimation = false;
  CheckSweepParameters(spec, {MAMBOSIM_SOURCE_DIR}, &estimation);
  EXPECT_TRUE(estimation);
  // WHEN it is flown
  const SweepOutcome whole = RunSweep(spec, Options("est"));
  ASSERT_TRUE(whole.AllCompleted());
  // THEN every row has the estimation columns: empty for the truth runs, the estimate's error
  // (metrics.json's numbers) for the estimator's
  std::istringstream in(ReadFile(whole.summary_path));
  std::string line;
  std::vector<std::string> header, f;
  std::getline(in, line);
  SplitCsvLine(line, header);
  EXPECT_EQ(header, SummaryHeader({"estimator.type", "controller.gains.xy.p"}, true));
  const std::size_t col = static_cast<std::size_t>(
      std::find(header.begin(), header.end(), "estimation_rmse_position_3d_m") - header.begin());
  ASSERT_LT(col, header.size());
  int estimated = 0;
  while (std::getline(in, line)) {
    ASSERT_TRUE(SplitCsvLine(line, f));
    ASSERT_EQ(f.size(), header.size());
    if (f[1] == "truth") {
      EXPECT_EQ(f[col], "") << line;
    } else {
      const double v = std::stod(f[col]);
      EXPECT_GT(v, 1e-5) << line;  // the estimate is not the truth …
      EXPECT_LT(v, 0.5) << line;   // … but near it
      ++estimated;
    }
  }
  EXPECT_EQ(estimated, 2);
  // The same numbers as a single run's metrics.json (the metric table's, one vocabulary).
  LoadOptions lo;
  lo.search_dirs = {MAMBOSIM_SOURCE_DIR};
  lo.overrides = {"estimator.type=simulink", "controller.gains.xy.p=0.2"};
  const RunOutcome one = ExecuteRun((dir_ / "base.yaml").string(), lo);
  EXPECT_NE(ReadFile(whole.summary_path).find(SummaryRow(2, {std::string("simulink"), std::string("0.2")}, one, true)),
            std::string::npos);

  // Shards merge into the same summary byte for byte; a crashed sweep resumes to it.
  std::vector<std::string> shards;
  for (int k = 1; k <= 2; ++k) {
    SweepOptions o = Options("est" + std::to_string(k));
    o.shard = ParseShard(std::to_string(k) + "/2");
    RunSweep(spec, o);
    shards.push_back(o.out_dir);
  }
  EXPECT_EQ(ReadFile(whole.summary_path), ReadFile(MergeSweeps(shards, (dir_ / "est_merged").string()).summary_path));
  const fs::path crashed = dir_ / "est_crashed";
  fs::create_directories(crashed);
  fs::copy_file(dir_ / "est" / "sweep.json", crashed / "sweep.json");
  {
    std::istringstream j(ReadFile(dir_ / "est" / "journal.csv"));
    std::string h, r1;
    std::getline(j, h);
    std::getline(j, r1);
    std::ofstream(crashed / "journal.csv") << h << "\n" << r1 << "\n";
  }
  SweepOptions o = Options("est_crashed");
  o.resume = true;
  const SweepOutcome r = RunSweep(spec, o);
  EXPECT_EQ(r.skipped, 1);
  EXPECT_EQ(r.ran, 3);
  EXPECT_EQ(ReadFile(whole.summary_path), ReadFile(r.summary_path));

  // stats aggregates the estimation metric: only the estimator's runs have a value.
  const SweepStats st = ComputeSweepStats((dir_ / "est").string(), {"estimator.type"}, "estimation_rmse_position_3d_m");
  ASSERT_EQ(st.groups.size(), 2u);
  for (const auto& g : st.groups)
    EXPECT_EQ(g.metrics.at("estimation_rmse_position_3d_m").n, g.values[0] == "truth" ? 0 : 2);

  // A sweep directory written without those columns (a version before them) is refused by
  // --resume, and by merge with this sweep's shards, naming why.
  fs::create_directories(dir_ / "old");
  std::string json = ReadFile(dir_ / "est1" / "sweep.json");
  for (const MetricDef* m : SummaryMetrics(true))
    if (m->group == MetricGroup::kEstimation) {
      const std::string cell = std::string("    \"") + m->name + "\",\n";
      ASSERT_NE(json.find(cell), std::string::npos);
      json.erase(json.find(cell), cell.size());
    }
  std::ofstream(dir_ / "old" / "sweep.json") << json;
  std::ofstream(dir_ / "old" / "journal.csv") << JournalHeader({"estimator.type", "controller.gains.xy.p"}) << "\n";
  try {
    MergeSweeps({shards[1], (dir_ / "old").string()}, (dir_ / "mixed").string());
    ADD_FAILURE() << "merged shards with different columns";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "columns");
    EXPECT_NE(std::string(e.what()).find("estimation metrics"), std::string::npos) << e.what();
  }
  SweepOptions old = Options("old");
  old.resume = true;
  old.shard = ParseShard("1/2");
  try {
    RunSweep(spec, old);
    ADD_FAILURE() << "resumed a sweep directory with other columns";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("estimation metrics"), std::string::npos) << e.what();
  }
}

TEST_F(SweepTest, NominalSweepsHaveNoEstimationColumns) {
  // A sweep of the truth state (no `estimator:` section; estimator keys other than the type are
  // refused with it): the columns of a sweep before the estimation metrics existed.
  const SweepSpec spec = LoadSweep(WriteSweep("grid:\n  controller.gains.xy.p: [0.2, 0.24]\n"));
  bool estimation = true;
  CheckSweepParameters(spec, {MAMBOSIM_SOURCE_DIR}, &estimation);
  EXPECT_FALSE(estimation);
  const SweepOutcome o = RunSweep(spec, Options("nominal"));
  std::istringstream in(ReadFile(o.summary_path));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, CsvLine(SummaryHeader({"controller.gains.xy.p"})));
  EXPECT_EQ(line.find("estimation"), std::string::npos);
  // stats names why the metric is not there.
  try {
    ComputeSweepStats(o.summary_path.substr(0, o.summary_path.rfind('/')), {}, "estimation_rmse_position_3d_m");
    ADD_FAILURE() << "ranked by a column the sweep does not have";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("fly an estimator"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mambosim
