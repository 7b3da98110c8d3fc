// Tuning (lib/mambosim/tune): the parameter scaling and the objective against closed forms, the optimiser
// finding a known optimum of a real closed-loop problem, resume replaying an interrupted tune to
// the same bytes whatever the thread count, and tune-file errors naming file, key and line.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <cstdio>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <mambosim/scenario/config.h>
#include <mambosim/tune/tune.h>
#include "test_helpers.h"

namespace mambosim {
namespace {
namespace fs = std::filesystem;
using testing::ReadFile;
using testing::SourcePath;

// Round-off of exp/log and a few products of order-1 numbers.
constexpr double kRoundOff = 1e-12;

TEST(TuneParameter, LogAndLinearScalesMapTheUnitIntervalOntoTheBounds) {
  TuneParameter lin{"k", 1, 2.0, 6.0, false, 3.0, 0, {}, 0};
  TuneParameter log{"k", 1, 0.1, 10.0, true, 1.0, 3, {}, 0};
  // The ends are the bounds exactly; the middle of a log range is the geometric mean.
  EXPECT_EQ(ParameterValue(lin, 0.0), 2.0);
  EXPECT_EQ(ParameterValue(lin, 1.0), 6.0);
  EXPECT_NEAR(ParameterValue(lin, 0.25), 3.0, kRoundOff);
  EXPECT_EQ(ParameterValue(log, 0.0), 0.1);
  EXPECT_EQ(ParameterValue(log, 1.0), 10.0);
  EXPECT_NEAR(ParameterValue(log, 0.5), 1.0, kRoundOff);
  for (double u : {0.0, 0.1, 0.37, 0.5, 0.99, 1.0}) {
    EXPECT_NEAR(NormalisedCoordinate(lin, ParameterValue(lin, u)), u, kRoundOff);
    EXPECT_NEAR(NormalisedCoordinate(log, ParameterValue(log, u)), u, kRoundOff);
  }
  // A list parameter sets every component to the one value.
  EXPECT_EQ(ParameterText(log, 0.5), "[0.5, 0.5, 0.5]");
  EXPECT_EQ(ParameterText(lin, 0.1), "0.1");
}

TEST(TuneObjective, AFailedRunCountsAsTheFailureValue) {
  // GIVEN three runs: two completed (0.1 m and 0.3 m), one crashed with a tiny RMSE over the part
  // it flew; saturation fractions 0, 0.2 and 0.4
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<RunScore> runs{{true, 0.1, 0.0}, {true, 0.3, 0.2}, {false, 0.001, 0.4}};
  TuneObjective o;
  o.failure_value = 10.0;
  o.saturation_weight = 0.5;
  // THEN the mean counts the crash as 10 m, plus 0.5 × the mean saturation 0.2
  ObjectiveValue v = EvaluateObjective(o, runs);
  EXPECT_EQ(v.runs, 3);
  EXPECT_EQ(v.completed, 2);
  EXPECT_NEAR(v.statistic, (0.1 + 0.3 + 10.0) / 3.0, kRoundOff);
  EXPECT_NEAR(v.mean_saturation, 0.2, kRoundOff);
  EXPECT_NEAR(v.objective, v.statistic + 0.1, kRoundOff);
  // AND CVaR95 of three values is the worst one, the median the middle one
  o.statistic = TuneStatistic::kCvar95;
  EXPECT_NEAR(EvaluateObjective(o, runs).statistic, 10.0, kRoundOff);
  o.statistic = TuneStatistic::kP50;
  EXPECT_NEAR(EvaluateObjective(o, runs).statistic, 0.3, kRoundOff);
  // AND a completed run without the metric counts as failed too
  o.statistic = TuneStatistic::kMax;
  EXPECT_NEAR(EvaluateObjective(o, {{true, nan, 0.0}, {true, 0.2, 0.0}}).statistic, 10.0, kRoundOff);
}

class TuneTest : public testing::TempDirTest {
 protected:
  /// The known-optimum problem: TG-ELQR believes the nominal mass (controller.model: nominal);
  /// the plant's mass is tuned. Without integral action a heavier or lighter plant sags or
  /// climbs off the reference in proportion to the mass error (its thrust feed-forward is
  /// m_model ‖g e3 − a‖), so the RMSE is smallest where the plant's mass is the model's, 0.063 kg.
  /// Two samples of a ±5 % inertia perturbation, 8 s of the paper lemniscate.
  void WriteMassProblem(const std::string& tune_extra = "", int max_evaluations = 30) {
    std::ofstream(dir_ / "runs.yaml") << "name: mass_known\n"
                                      << "scenario: " << SourcePath("scenarios/paper_lemniscate.yaml") << "\n"
                                      << "controller: tgelqr\n"
                                         "overrides:\n"
                                         "  controller.model: nominal\n"
                                         "  duration: 8\n"
                                         "random:\n"
                                         "  samples: 2\n"
                                         "  seed: 3\n"
                                         "  parameters:\n"
                                         "    vehicle.inertia: {scale: {normal: [1, 0.05]}}\n";
    std::ofstream(dir_ / "mass.yaml") << "sweep: runs.yaml\n"
                                         "parameters:\n"
                                         "  vehicle.mass: {min: 0.04, max: 0.09, initial: 0.08}\n"
                                         "objective: {metric: rmse_position_3d_m, failure_value: 10}\n"
                                      << "optimizer: {algorithm: sbplx, max_evaluations: " << max_evaluations
                                      << ", initial_step: 0.2, xtol_rel: 1e-3}\n"
                                         "held_out: {seed: 4, samples: 2}\n"
                                      << tune_extra;
  }
  TuneOptions Options(int jobs, bool resume = false) const {
    TuneOptions o;
    o.jobs = jobs;
    o.out_dir = (dir_ / "out").string();
    o.resume = resume;
    o.progress = false;
    o.search_dirs = {MAMBOSIM_SOURCE_DIR};
    return o;
  }
};

TEST_F(TuneTest, FindsTheMassTheControllerBelieves) {
  // GIVEN the plant's mass to tune in [0.04, 0.09] kg from a bad start (0.08 kg, 27 % heavy)
  WriteMassProblem();
  const TuneSpec spec = LoadTune((dir_ / "mass.yaml").string(), {MAMBOSIM_SOURCE_DIR});
  // WHEN Subplex searches 30 evaluations
  const TuneOutcome o = RunTune(spec, Options(2));
  // THEN the best mass is the controller's model mass: SBPLX stops at xtol_rel 1e-3 of the
  // normalised range (5e-5 kg); the RMSE's V-shaped minimum sits at the model mass up to the
  // nominal tracking error; 1 % of the mass bounds both.
  constexpr double kModelMass = 0.063;        // kg, configs/vehicles/mambo.yaml
  constexpr double kMassTol = 0.01 * kModelMass;
  const TuneEvaluation& best = o.history[o.best];
  EXPECT_NEAR(best.values[0], kModelMass, kMassTol);
  EXPECT_EQ(o.history.front().values[0], 0.08);
  // AND it strictly improves on the start, on the tuning and on the held-out samples, all
  // runs completed; best.yaml holds the value as an override
  EXPECT_LT(best.value.objective, 0.1 * o.history.front().value.objective);
  EXPECT_LT(o.held_out_best.objective, 0.1 * o.held_out_initial.objective);
  EXPECT_EQ(o.held_out_best.completed, 2);
  EXPECT_NE(ReadFile(dir_ / "out" / "best.yaml").find("vehicle.mass: " + ParameterText(spec.parameters[0], best.values[0])),
            std::string::npos);
  // AND every evaluation is a row of history.csv, every distinct point a sweep directory, and a
  // point Subplex revisits has the result of its first evaluation
  std::ifstream history(dir_ / "out" / "history.csv");
  int lines = 0;
  for (std::string l; std::getline(history, l);) ++lines;
  EXPECT_EQ(lines, 1 + static_cast<int>(o.history.size()));
  std::map<double, double> objective_at;
  for (const TuneEvaluation& e : o.history) {
    const bool first = objective_at.emplace(e.values[0], e.value.objective).second;
    EXPECT_EQ(objective_at[e.values[0]], e.value.objective);
    char name[8];
    std::snprintf(name, sizeof name, "%04d", e.index);
    EXPECT_EQ(fs::exists(dir_ / "out" / "evals" / name / "summary.csv"), first) << e.index;
  }
  EXPECT_LT(objective_at.size(), o.history.size());  // Subplex revisited points here
  EXPECT_TRUE(fs::exists(dir_ / "out" / "held_out_best" / "stats.csv"));
}

TEST_F(TuneTest, AResumedTuneReplaysItsHistoryToTheSameBytes) {
  // GIVEN a 12-evaluation tune run on 2 threads, and the same tune interrupted after 5
  // evaluations (history.csv cut to its first 5 rows and a partial 6th line)
  WriteMassProblem("", 12);
  const TuneSpec spec = LoadTune((dir_ / "mass.yaml").string(), {MAMBOSIM_SOURCE_DIR});
  RunTune(spec, Options(2));
  const std::string full = ReadFile(dir_ / "out" / "history.csv");
  std::size_t cut = 0;
  for (int i = 0; i < 6; ++i) cut = full.find('\n', cut) + 1;
  std::ofstream(dir_ / "out" / "history.csv", std::ios::trunc) << full.substr(0, cut) << "5,0.07";
  // WHEN it is resumed on 1 thread
  const TuneOutcome o = RunTune(spec, Options(1, true));
  // THEN the 5 evaluations are replayed, the others flown, and history.csv is byte-identical
  ASSERT_EQ(o.history.size(), 12u);
  for (std::size_t i = 0; i < o.history.size(); ++i) EXPECT_EQ(o.history[i].replayed, i < 5) << i;
  EXPECT_EQ(ReadFile(dir_ / "out" / "history.csv"), full);
  // AND without --resume the directory is refused, and so is another tune with --resume
  EXPECT_THROW(RunTune(spec, Options(1)), std::runtime_error);
  WriteMassProblem("", 13);
  EXPECT_THROW(RunTune(LoadTune((dir_ / "mass.yaml").string(), {MAMBOSIM_SOURCE_DIR}), Options(1, true)),
               std::runtime_error);
}

TEST_F(TuneTest, BadTuneFilesNameFileKeyAndLine) {
  WriteMassProblem();
  struct Case {
    std::string text;
    int line;
    std::string key, says;
  };
  const std::string ok_tail =
      "objective: {metric: rmse_position_3d_m, failure_value: 10}\n"
      "optimizer: {algorithm: sbplx, max_evaluations: 5}\n"
      "held_out: {seed: 4}\n";
  const std::vector<Case> cases{
      {"sweep: runs.yaml\nparameters:\n  vehicle.mas: {min: 0.04, max: 0.09}\n" + ok_tail, 3, "parameters.vehicle.mas",
       "not a number"},
      {"sweep: runs.yaml\nparameters:\n  vehicle.mass: {min: 0.09, max: 0.04}\n" + ok_tail, 3, "parameters.vehicle.mass",
       "min < max"},
      {"sweep: runs.yaml\nparameters:\n  vehicle.mass: {min: 0.04, max: 0.06}\n" + ok_tail, 3, "parameters.vehicle.mass",
       "outside"},
      {"sweep: runs.yaml\nparameters:\n  vehicle.mass: {min: -1, max: 0.09, log: true}\n" + ok_tail, 3,
       "parameters.vehicle.mass", "min > 0"},
      {"sweep: runs.yaml\nparameters:\n  duration: {min: 1, max: 10}\n" + ok_tail, 3, "parameters.duration",
       "also set by the sweep"},
      {"sweep: runs.yaml\nparameters:\n  vehicle.inertia: {min: 1e-5, max: 1e-3, initial: 1e-4}\n" + ok_tail, 3,
       "parameters.vehicle.inertia", "also set by the sweep"},
      {"sweep: runs.yaml\nparameters:\n  vehicle.mass: {min: 0.04, max: 0.09}\n"
       "objective: {metric: rmse_position_3d_m, failure_value: 10}\n"
       "optimizer: {algorithm: bobyqa, max_evaluations: 5}\nheld_out: {seed: 4}\n",
       5, "optimizer.algorithm", "at least 2 parameters"},
      {"sweep: runs.yaml\nparameters:\n  vehicle.mass: {min: 0.04, max: 0.09}\n"
       "objective: {metric: rmse_position_3d_m, failure_value: 10}\n"
       "optimizer: {algorithm: sbplx, max_evaluations: 5}\nheld_out: {seed: 3}\n",
       6, "held_out.seed", "equals the sweep's random seed"},
      {"sweep: runs.yaml\nparameters:\n  vehicle.mass: {min: 0.04, max: 0.09}\n"
       "objective: {metric: rmse, failure_value: 10}\n"
       "optimizer: {algorithm: sbplx, max_evaluations: 5}\nheld_out: {seed: 4}\n",
       4, "objective.metric", "unknown metric rmse (known: rmse_position_x_m,"},
      // An old name (CHANGELOG.md "Renamed") is refused, naming today's.
      {"sweep: runs.yaml\nparameters:\n  vehicle.mass: {min: 0.04, max: 0.09}\n"
       "objective: {metric: rmse_3d_m, failure_value: 10}\n"
       "optimizer: {algorithm: sbplx, max_evaluations: 5}\nheld_out: {seed: 4}\n",
       4, "objective.metric", "metric rmse_3d_m was renamed rmse_position_3d_m in this version"},
      // `samples` is a property of the window, not something to minimise over runs.
      {"sweep: runs.yaml\nparameters:\n  vehicle.mass: {min: 0.04, max: 0.09}\n"
       "objective: {metric: samples, failure_value: 10}\n"
       "optimizer: {algorithm: sbplx, max_evaluations: 5}\nheld_out: {seed: 4}\n",
       4, "objective.metric", "unknown metric samples"},
      {"sweep: runs.yaml\nparameters:\n  vehicle.mass: {min: 0.04, max: 0.09}\n"
       "objective: {metric: rmse_position_3d_m}\n"
       "optimizer: {algorithm: sbplx, max_evaluations: 5}\nheld_out: {seed: 4}\n",
       4, "objective.failure_value", "missing required key"},
      {"sweep: runs.yaml\nparameters:\n  vehicle.mass: {min: 0.04, max: 0.09}\n" + ok_tail + "optimiser: {}\n", 7,
       "optimiser", "unknown key"},
      {"sweep: missing.yaml\nparameters:\n  vehicle.mass: {min: 0.04, max: 0.09}\n" + ok_tail, 1, "sweep",
       "cannot open"},
  };
  for (const Case& c : cases) {
    const std::string path = (dir_ / "bad.yaml").string();
    std::ofstream(path, std::ios::trunc) << c.text;
    try {
      LoadTune(path, {MAMBOSIM_SOURCE_DIR});
      ADD_FAILURE() << "accepted:\n" << c.text;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), path) << c.text;
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_EQ(e.key(), c.key) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace mambosim
