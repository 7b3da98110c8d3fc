// Robustness of runs and sweeps at the library level: names that would become paths outside their
// folder, unbounded sizes, the output-directory lock, stale temporaries, interruption, I/O
// failures. The same properties with real processes and signals: tests/cli_robustness.sh.

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include <mambosim/io/dir_lock.h>
#include <mambosim/io/io_error.h>
#include <mambosim/scenario/output.h>
#include <mambosim/sweep/merge.h>
#include <mambosim/sweep/runner.h>
#include <mambosim/sweep/summary.h>
#include <mambosim/sweep/sweep.h>
#include "test_helpers.h"

namespace mambosim {
namespace {
namespace fs = std::filesystem;
using testing::LoadShipped;

std::string ErrorKey(const std::vector<std::string>& overrides) {
  try {
    LoadShipped("hover", "pid", overrides);
  } catch (const ConfigError& e) {
    return e.key();
  }
  return "(accepted)";
}

TEST(PathNames, OnlyOnePathComponentWithoutControlCharacters) {
  for (const char* ok : {"hover", "a.b", "x-y_z 1", "héllo", ".hidden"}) EXPECT_EQ(PathNameProblem(ok), "") << ok;
  for (const char* bad : {"", "..", "../x", "a/b", "/abs", "a..b", "a\nb", "tab\there", "del\x7f"})
    EXPECT_NE(PathNameProblem(bad), "") << bad;
}

TEST(PathNames, ScenarioAndControllerNamesAreCheckedAtLoad) {
  EXPECT_EQ(ErrorKey({"name=../../x"}), "name");
  EXPECT_EQ(ErrorKey({"name=/abs"}), "name");
  EXPECT_EQ(ErrorKey({"name=\"two\\nlines\""}), "name");
  EXPECT_EQ(ErrorKey({"controller.name=../pid"}), "controller.name");
  EXPECT_EQ(ErrorKey({"name=fine"}), "(accepted)");
}

TEST(Sizes, DurationAndControlPeriodsAreBounded) {
  EXPECT_EQ(ErrorKey({"duration=1e17"}), "duration");
  EXPECT_EQ(ErrorKey({"duration=3600.005"}), "duration");
  // 101 s at 10 µs is 1.01·10⁷ control periods: one more than a run may have...
  EXPECT_EQ(ErrorKey({"control_period=1e-5", "duration=101"}), "duration");
  // ... and exactly the limit is accepted (10⁷ periods; the hour at 200 Hz too).
  EXPECT_EQ(ErrorKey({"control_period=1e-5", "duration=100"}), "(accepted)");
  EXPECT_EQ(ErrorKey({"duration=3600"}), "(accepted)");
}

class SweepSizeTest : public testing::TempDirTest {
 protected:
  std::string KeyOf(const std::string& body) {
    const fs::path p = dir_ / "big.yaml";
    std::ofstream(p) << "scenario: " << testing::SourcePath("scenarios/hover.yaml") << "\n" << body;
    try {
      LoadSweep(p.string());
    } catch (const ConfigError& e) {
      return e.key();
    }
    return "(accepted)";
  }
};

TEST_F(SweepSizeTest, AtMostOneHundredThousandRuns) {
  auto grid = [](int a, int b) {
    std::string s = "grid:\n  sensor.seed: [";
    for (int i = 0; i < a; ++i) s += (i ? ", " : "") + std::to_string(i + 1);
    s += "]\n  sensor.position_noise: [";
    for (int i = 0; i < b; ++i) s += (i ? ", " : "") + std::to_string(i * 1e-4);
    return s + "]\n";
  };
  const std::string random = "random: {samples: 100000, seed: 1, parameters: {sensor.rate_noise: {uniform: [0, 0.01]}}}\n";
  EXPECT_EQ(KeyOf(random), "(accepted)");
  EXPECT_EQ(KeyOf("random: {samples: 100001, seed: 1, parameters: {sensor.rate_noise: {uniform: [0, 0.01]}}}\n"),
            "random.samples");
  EXPECT_EQ(KeyOf(grid(400, 250)), "(accepted)");  // exactly 10⁵
  EXPECT_EQ(KeyOf(grid(401, 250)), "sensor.position_noise");
  EXPECT_EQ(KeyOf(grid(2, 1) + "random: {samples: 50001, seed: 1, parameters: {sensor.rate_noise: {uniform: [0, 1]}}}\n"),
            "random.samples");
}

TEST_F(SweepSizeTest, TheParameterTextOfAllRunsIsBounded) {
  // Issue 25 item 14: a 100 KB grid value × 1000 samples wrote 288 MB (summary.csv, journal.csv and
  // sweep.json each hold every run's values). At most 64 MiB of parameter text, refused at load
  // naming the parameter that contributes most.
  const std::string big(100 * 1024, 'x');
  auto with_samples = [&](int n) {
    return "grid: {controller.name: [" + big + "]}\nrandom: {samples: " + std::to_string(n) +
           ", seed: 1, parameters: {sensor.rate_noise: {uniform: [0, 0.01]}}}\n";
  };
  EXPECT_EQ(KeyOf(with_samples(1000)), "controller.name");
  EXPECT_EQ(KeyOf(with_samples(600)), "(accepted)");  // 58.6 MiB + 600 numbers
  // The largest sweep (10⁵ runs) with 27 random numbers (at most 24 bytes each) fits; 28 do not.
  auto numbers = [](int n) {
    std::string s = "random: {samples: 100000, seed: 1, parameters: {";
    for (int i = 0; i < n; ++i) s += (i ? ", controller.gains.k" : "controller.gains.k") + std::to_string(i) + ": {uniform: [0, 1]}";
    return s + "}}\n";
  };
  EXPECT_EQ(KeyOf(numbers(27)), "(accepted)");
  EXPECT_EQ(KeyOf(numbers(28)), "controller.gains.k0");
}

TEST_F(SweepSizeTest, MalformedSweepJsonIsAConfigErrorNamingTheKey) {
  // A 2-run sweep, then its sweep.json edited field by field.
  const fs::path sweep = dir_ / "two.yaml";
  std::ofstream(sweep) << "scenario: " << testing::SourcePath("scenarios/hover.yaml")
                       << "\ncontroller: pid\noverrides: {duration: 0.1}\ngrid: {sensor.seed: [1, 2]}\n";
  SweepOptions o;
  o.out_dir = (dir_ / "out").string();
  o.progress = false;
  o.search_dirs = {MAMBOSIM_SOURCE_DIR};
  RunSweep(LoadSweep(sweep.string()), o);
  const std::string good = testing::ReadFile(dir_ / "out" / "sweep.json");
  auto edit = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    std::ofstream(dir_ / "out" / "sweep.json") << text.replace(at, from.size(), to);
    try {
      MergeSweeps({o.out_dir}, (dir_ / "merged").string());
    } catch (const ConfigError& e) {
      return e.key();
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(edit("\"total_runs\": 2", "\"total_runs\": \"2\""), "total_runs");
  EXPECT_EQ(edit("\"index\": 1", "\"index\": 3"), "shard");
  EXPECT_EQ(edit("\"columns\": [", "\"columns\": [\"x\", "), "columns");
  EXPECT_EQ(edit("\"fingerprint\": \"", "\"fingerprint\": 1, \"f\": \""), "fingerprint");
  EXPECT_EQ(edit("\"total_runs\": 2", "\"total_runs\": 2"), "(accepted)");
  // The stored parameter list must be the one the columns hold.
  EXPECT_EQ(edit("\"parameters\": [\n    \"sensor.seed\"", "\"parameters\": [\n    \"sensor.sed\""), "columns");
  EXPECT_EQ(edit("\"parameters\": [\n    \"sensor.seed\"\n  ]", "\"parameters\": \"sensor.seed\""), "parameters");
  // A sweep directory written before this version's metric renames: refused, naming the new name.
  std::string old = good;
  const std::string renamed = "\"rmse_position_3d_m\"";
  ASSERT_NE(old.find(renamed), std::string::npos);
  std::ofstream(dir_ / "out" / "sweep.json") << old.replace(old.find(renamed), renamed.size(), "\"rmse_3d_m\"");
  try {
    MergeSweeps({o.out_dir}, (dir_ / "merged").string());
    ADD_FAILURE() << "merged a sweep.json with the old metric names";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "columns");
    EXPECT_NE(std::string(e.what()).find("rmse_3d_m is now rmse_position_3d_m"), std::string::npos) << e.what();
  }
  // A sweep.json written before the list was stored (no "parameters") still merges: its
  // parameters come from its columns, and the merged sweep.json stores them.
  EXPECT_EQ(edit("  \"parameters\": [\n    \"sensor.seed\"\n  ],\n", ""), "(accepted)");
  const std::string merged = testing::ReadFile(dir_ / "merged" / "sweep.json");
  EXPECT_NE(merged.find("\"parameters\": [\n    \"sensor.seed\"\n  ],\n  \"columns\""), std::string::npos) << merged;
  EXPECT_EQ(testing::ReadFile(dir_ / "merged" / "summary.csv"), testing::ReadFile(dir_ / "out" / "summary.csv"));
}

class LockTest : public testing::TempDirTest {};

TEST_F(LockTest, SecondWriterIsRefusedUntilTheFirstReleases) {
  const std::string dir = (dir_ / "out").string();
  {
    const DirectoryLock first(dir);
    EXPECT_TRUE(fs::exists(fs::path(dir) / kLockFileName));
    // flock(2) locks belong to the open file: a second open in this very process conflicts as a
    // second process would (tests/cli_robustness.sh does it with two).
    try {
      const DirectoryLock second(dir);
      ADD_FAILURE() << "two holders of one directory lock";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("being written by another mambosim process (pid " +
                                           std::to_string(::getpid()) + ")"),
                std::string::npos)
          << e.what();
    }
    // A run into the locked directory is refused before it writes anything.
    EXPECT_THROW(RunToDirectory(dir, LoadShipped("hover", "pid", {"duration=0.1"})), IoError);
    EXPECT_FALSE(fs::exists(fs::path(dir) / "metrics.json"));
  }
  EXPECT_FALSE(fs::exists(fs::path(dir) / kLockFileName));
  const DirectoryLock again(dir);
  RemoveStaleTemporaries(dir);
}

TEST_F(LockTest, StaleTemporariesOfDeadProcessesAreRemoved) {
  // pid 999999999 exceeds any pid_max (at most 2²² on Linux): that process cannot exist.
  const std::string tmp = kTemporaryMarker;
  const fs::path dead = dir_ / ("timeseries.csv" + tmp + "999999999");
  const fs::path live = dir_ / ("metrics.json" + tmp + std::to_string(::getppid()));
  const fs::path own = dir_ / ("resolved.yaml" + tmp + std::to_string(::getpid()));
  const fs::path other = dir_ / "notes.tmp.txt";
  // A user's file that merely looks like "NAME.tmp.PID" of a dead process: not this program's.
  const fs::path users = dir_ / "thesis.tmp.2024";
  const fs::path users_dead = dir_ / "thesis.tmp.999999999";
  for (const auto& p : {dead, live, own, other, users, users_dead}) std::ofstream(p) << "partial";
  EXPECT_EQ(RemoveStaleTemporaries(dir_.string()), 1);
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(own));
  EXPECT_TRUE(fs::exists(other));
  EXPECT_TRUE(fs::exists(users));
  EXPECT_TRUE(fs::exists(users_dead));
}

using InterruptTest = testing::TempDirTest;

TEST_F(InterruptTest, InterruptedRunLeavesNoFilesAndNoResult) {
  const ScenarioConfig c = LoadShipped("hover", "pid", {"duration=1"});
  const std::string dir = (dir_ / "run").string();
  CancellationToken token;
  token.cancel(SIGTERM);
  try {
    RunToDirectory(dir, c, true, &token);
    ADD_FAILURE() << "an interrupted run completed";
  } catch (const Interrupted& e) {
    EXPECT_EQ(e.signal(), SIGTERM);
  }
  EXPECT_TRUE(fs::is_empty(dir)) << "files left: " << fs::directory_iterator(dir)->path();
  // A sweep's run is not turned into a row: the interruption goes through.
  EXPECT_THROW(ExecuteRun(testing::SourcePath("scenarios/hover.yaml"), {}, "", nullptr, &token), Interrupted);
  // Only the work given the token stops: without it, or after Reset, the run flies.
  EXPECT_EQ(RunToDirectory(dir, c).report.status, RunStatus::kCompleted);
  token.Reset();
  EXPECT_EQ(RunToDirectory(dir, c, true, &token).report.status, RunStatus::kCompleted);
}

TEST_F(InterruptTest, TwoSweepsInOneProcessAreCancelledIndependently) {
  // Each sweep has its own token: cancelling one stops it (its journal stays resumable) and
  // leaves the other flying to its end. With one process-wide interrupt flag (before the token)
  // the first cancel stopped both.
  const fs::path file = dir_ / "s.yaml";
  std::ofstream(file) << "scenario: " << testing::SourcePath("scenarios/hover.yaml")
                      << "\ncontroller: pid\noverrides: {duration: 0.5, output.decimation: 50}\n"
                      << "random: {samples: 400, seed: 1, parameters: {vehicle.mass: {scale: {normal: [1, 0.01]}}}}\n";
  const SweepSpec spec = LoadSweep(file.string());
  auto options = [&](const char* out, const CancellationToken* token) {
    SweepOptions o;
    o.jobs = 1;
    o.out_dir = (dir_ / out).string();
    o.progress = false;
    o.search_dirs = {MAMBOSIM_SOURCE_DIR};
    o.cancel = token;
    return o;
  };
  CancellationToken a_token, b_token;
  bool a_interrupted = false;
  int a_signal = 0;
  std::thread a([&] {
    try {
      RunSweep(spec, options("a", &a_token));
    } catch (const Interrupted& e) {
      a_interrupted = true;
      a_signal = e.signal();
    }
  });
  // B runs while A is cancelled, on its own token (never cancelled); A is cancelled once it has
  // started flying (its journal has its header), long before its 400 runs could end.
  SweepOutcome b;
  std::thread bt([&] { b = RunSweep(spec, options("b", &b_token)); });
  while (!fs::exists(dir_ / "a" / "journal.csv")) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  a_token.cancel(SIGTERM);
  a.join();
  bt.join();
  EXPECT_TRUE(a_interrupted);
  EXPECT_EQ(a_signal, SIGTERM);
  EXPECT_FALSE(b_token.cancelled());
  EXPECT_EQ(b.ran, 400);
  EXPECT_TRUE(b.AllCompleted());
  // A resumes from its journal to the same summary as B's.
  SweepOptions resume = options("a", nullptr);
  resume.resume = true;
  const SweepOutcome a_done = RunSweep(spec, resume);
  EXPECT_GT(a_done.skipped + a_done.ran, 0);
  EXPECT_EQ(a_done.skipped + a_done.ran, 400);
  EXPECT_LT(a_done.skipped, 400);
  EXPECT_EQ(testing::ReadFile(dir_ / "a" / "summary.csv"), testing::ReadFile(dir_ / "b" / "summary.csv"));
}

TEST_F(InterruptTest, UnwritableRunOutputsAreIoErrorRows) {
  // A file where the run's directory should be: the outputs cannot be written.
  const fs::path blocked = dir_ / "runs";
  std::ofstream(blocked) << "in the way";
  LoadOptions o;
  o.controller = "pid";
  o.overrides = {"duration=0.1"};
  o.search_dirs = {MAMBOSIM_SOURCE_DIR};
  const RunOutcome r = ExecuteRun(testing::SourcePath("scenarios/hover.yaml"), o, (blocked / "0001").string());
  EXPECT_EQ(r.status, kStatusIoError);
  EXPECT_NE(r.message.find("runs/0001"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace mambosim
