// Sweep statistics: the estimators against closed forms and published tables, and the ranking
// rule (a failed run never makes its group look better). The cross-check of a whole real sweep
// against numpy/scipy is tests/stats_crosscheck.py.
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <mambosim/sweep/stats.h>
#include <mambosim/sweep/summary.h>
#include "test_helpers.h"

namespace mambosim {
namespace {

// Round-off of sums of a handful of doubles of order 1.
constexpr double kRoundOff = 1e-12;

TEST(Percentile, LinearBetweenOrderStatistics) {
  // GIVEN 1..5 sorted: h = 4p, so p = 0.05 → 1.2, 0.5 → 3, 0.95 → 4.8 (Hyndman & Fan type 7).
  const std::vector<double> x{1, 2, 3, 4, 5};
  EXPECT_NEAR(Percentile(x, 0.05), 1.2, kRoundOff);
  EXPECT_NEAR(Percentile(x, 0.5), 3.0, kRoundOff);
  EXPECT_NEAR(Percentile(x, 0.95), 4.8, kRoundOff);
  EXPECT_EQ(Percentile(x, 0.0), 1.0);
  EXPECT_EQ(Percentile(x, 1.0), 5.0);
  EXPECT_EQ(Percentile({7.0}, 0.95), 7.0);
}

TEST(UpperTailMean, MeanOfTheWorstFivePercent) {
  // 100 values 1..100: the worst ⌈5⌉ = 5 are 96..100, mean 98.
  std::vector<double> x;
  for (int i = 1; i <= 100; ++i) x.push_back(i);
  EXPECT_NEAR(UpperTailMean(x, 0.95), 98.0, kRoundOff);
  // 8 values: ⌈0.4⌉ = 1, the maximum.
  EXPECT_EQ(UpperTailMean({1, 2, 3, 4, 5, 6, 7, 8}, 0.95), 8.0);
  // 21 values: ⌈1.05⌉ = 2.
  std::vector<double> y;
  for (int i = 1; i <= 21; ++i) y.push_back(i);
  EXPECT_NEAR(UpperTailMean(y, 0.95), 20.5, kRoundOff);
}

TEST(StudentT, QuantilesMatchTablesAndClosedForms) {
  // ν = 1 is the Cauchy distribution: t_p = tan(π (p − ½)); ν = 2: t = (2p − 1) √(2 / (4p(1 − p))).
  const double p = 0.975;
  EXPECT_NEAR(StudentTQuantile(p, 1), std::tan(M_PI * (p - 0.5)), 1e-9);
  EXPECT_NEAR(StudentTQuantile(p, 2), (2 * p - 1) * std::sqrt(2.0 / (4 * p * (1 - p))), 1e-11);
  // ν = 7 to 15 digits: 2.36462425159278530 (a 30-digit root of ½ I_x(3.5, ½) = 0.025, mpmath).
  EXPECT_NEAR(StudentTQuantile(p, 7), 2.3646242515927853, 1e-14);
  // Published two-sided 95 % critical values (e.g. NIST/SEMATECH e-Handbook, table 1.3.6.7.2), 3 decimals.
  EXPECT_NEAR(StudentTQuantile(p, 7), 2.365, 5e-4);
  EXPECT_NEAR(StudentTQuantile(p, 30), 2.042, 5e-4);
  EXPECT_NEAR(StudentTQuantile(p, 99), 1.984, 5e-4);
  // ν → ∞: the normal quantile 1.959964.
  EXPECT_NEAR(StudentTQuantile(p, 1e9), 1.959964, 1e-6);
  EXPECT_NEAR(StudentTQuantile(0.025, 7), -StudentTQuantile(0.975, 7), 1e-14);
}

TEST(ComputeStats, MeanStdAndInterval) {
  // 2, 4, 4, 4, 5, 5, 7, 9: mean 5, sample variance 32/7.
  const MetricStats s = ComputeStats({2, 4, 4, 4, 5, 5, 7, 9});
  EXPECT_EQ(s.n, 8);
  EXPECT_NEAR(s.mean, 5.0, kRoundOff);
  EXPECT_NEAR(s.std, std::sqrt(32.0 / 7.0), kRoundOff);
  const double half = StudentTQuantile(0.975, 7) * s.std / std::sqrt(8.0);
  EXPECT_NEAR(s.ci95_high - s.mean, half, kRoundOff);
  EXPECT_NEAR(s.mean - s.ci95_low, half, kRoundOff);
  EXPECT_EQ(s.min, 2.0);
  EXPECT_EQ(s.max, 9.0);
  EXPECT_EQ(s.cvar95, 9.0);
  // One value: no spread, no interval.
  const MetricStats one = ComputeStats({3.0});
  EXPECT_EQ(one.mean, 3.0);
  EXPECT_TRUE(std::isnan(one.std));
  EXPECT_TRUE(std::isnan(one.ci95_low));
  EXPECT_TRUE(std::isnan(ComputeStats({}).mean));
}

GroupStats Group(int runs, int completed, double mean_rmse) {
  GroupStats g;
  g.runs = runs;
  g.completed = completed;
  std::vector<double> v(static_cast<std::size_t>(completed), mean_rmse);
  g.metrics["rmse_position_3d_m"] = ComputeStats(v);
  return g;
}

TEST(RankGroups, FailuresCountBeforeTheMetric) {
  // GIVEN a group whose 7 completed runs are excellent but one run crashed, a worse group with
  // every run completed, a group with nothing completed, and a tie.
  std::vector<GroupStats> g{Group(8, 7, 0.001), Group(8, 8, 0.5), Group(8, 0, 0.0), Group(8, 8, 0.1),
                            Group(8, 8, 0.1)};
  RankGroups(g, "rmse_position_3d_m");
  // THEN completion ranks first, the mean breaks ties, ties share a rank, nothing-completed is last.
  EXPECT_EQ(g[3].rank, 1);
  EXPECT_EQ(g[4].rank, 1);
  EXPECT_EQ(g[1].rank, 3);
  EXPECT_EQ(g[0].rank, 4);
  EXPECT_EQ(g[2].rank, 5);
}

using StatsDirTest = testing::TempDirTest;

TEST_F(StatsDirTest, ALandedRunCountsAsCompleted) {
  // GIVEN a sweep directory whose group "a" has a completed run (rmse 0.1), a landed one (0.3:
  // it flew its full duration and ended on the ground, ground contact on) and a crashed one (0.01
  // over the part it flew), and whose group "b" has two completed runs (0.2)
  std::ofstream(dir_ / "sweep.json") << R"({"name": "landing", "grid_parameters": ["g"]})";
  const std::vector<std::string> header = SummaryHeader({"g"});
  auto row = [&](int id, const std::string& group, const std::string& status, double rmse) {
    std::vector<std::string> f(header.size());
    f[0] = std::to_string(id);
    f[1] = group;
    f[2] = status;
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == "rmse_position_3d_m") f[i] = FormatNumber(rmse);
    return CsvLine(f) + "\n";
  };
  std::ofstream(dir_ / "summary.csv") << CsvLine(header) + "\n" << row(0, "a", kStatusCompleted, 0.1)
                                      << row(1, "a", kStatusLanded, 0.3) << row(2, "a", "crashed", 0.01)
                                      << row(3, "b", kStatusCompleted, 0.2) << row(4, "b", kStatusCompleted, 0.2);
  // WHEN its statistics are computed
  const SweepStats s = ComputeSweepStats(dir_.string());
  ASSERT_EQ(s.groups.size(), 2u);
  const GroupStats& a = s.groups[0];
  // THEN the landed run is one of the completed runs of "a" and in its statistics, the crashed
  // run is apart, and "a" (2 of 3 ran to the end) ranks after "b" (2 of 2) despite its lower mean
  EXPECT_EQ(a.runs, 3);
  EXPECT_EQ(a.completed, 2);
  EXPECT_EQ(a.statuses.at(kStatusLanded), 1);
  EXPECT_EQ(a.metrics.at("rmse_position_3d_m").n, 2);
  EXPECT_NEAR(a.metrics.at("rmse_position_3d_m").mean, 0.2, kRoundOff);
  EXPECT_EQ(a.not_completed.at("rmse_position_3d_m").n, 1);
  EXPECT_EQ(a.rank, 2);
  EXPECT_EQ(s.groups[1].rank, 1);
}

TEST_F(StatsDirTest, OldMetricNamesAreRefusedNamingTheNewOnes) {
  // GIVEN a sweep directory of this version
  std::ofstream(dir_ / "sweep.json") << R"({"name": "names", "grid_parameters": ["g"]})";
  std::ofstream(dir_ / "summary.csv") << CsvLine(SummaryHeader({"g"})) << "\n";
  // WHEN --rank names a metric by its name before the renames, THEN the error names today's name
  try {
    ComputeSweepStats(dir_.string(), {}, "max_error_m");
    ADD_FAILURE() << "accepted --rank max_error_m";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "--rank");
    EXPECT_NE(std::string(e.what()).find("metric max_error_m was renamed max_position_error_m"), std::string::npos)
        << e.what();
  }
  // GIVEN a summary.csv written before the renames, WHEN its statistics are asked for, THEN the
  // error names the file, its first old column and that column's new name
  std::string old = CsvLine(SummaryHeader({"g"}));
  old.replace(old.find("rmse_position_x_m"), std::string("rmse_position_x_m").size(), "rmse_x_m");
  std::ofstream(dir_ / "summary.csv", std::ios::trunc) << old << "\n";
  try {
    ComputeSweepStats(dir_.string());
    ADD_FAILURE() << "accepted an old summary.csv";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), (dir_ / "summary.csv").string());
    EXPECT_EQ(e.line(), 1);
    EXPECT_NE(std::string(e.what()).find("rmse_x_m is now rmse_position_x_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mambosim

namespace mambosim {
namespace {

TEST(Wilcoxon, ExactDistributionAgainstCountedSubsets) {
  // d = (1, 2, 3): W+ = 6, the top of its range; of the 2³ sign patterns one reaches it: p = 2/8.
  WilcoxonResult r = WilcoxonSignedRank({1.0, 2.0, 3.0});
  EXPECT_TRUE(r.exact);
  EXPECT_EQ(r.statistic, 0.0);
  EXPECT_DOUBLE_EQ(r.p_value, 0.25);
  // d = (1, −2, 3, 4, 5): W− = 2; the subsets of {1..5} with sum ≤ 2 are {}, {1}, {2}: p = 2·3/32.
  r = WilcoxonSignedRank({1.0, -2.0, 3.0, 4.0, 5.0});
  EXPECT_EQ(r.statistic, 2.0);
  EXPECT_DOUBLE_EQ(r.p_value, 6.0 / 32.0);
  // The centre of the distribution (W+ = n(n+1)/4 = 5 for n = 4: {1, 4} against {2, 3}): p = 1.
  EXPECT_EQ(WilcoxonSignedRank({1.0, -2.0, -3.0, 4.0}).p_value, 1.0);
}

TEST(Wilcoxon, ZerosAndTiesTakeTheCorrectedNormalApproximation) {
  // A zero: dropped, n = 3, mean 3, variance 3·4·7/24; T = 0.
  WilcoxonResult r = WilcoxonSignedRank({0.0, 1.0, 2.0, 3.0});
  EXPECT_FALSE(r.exact);
  EXPECT_EQ(r.n, 3);
  EXPECT_NEAR(r.p_value, std::erfc(3.0 / std::sqrt(3.5) / std::sqrt(2.0)), 1e-15);
  // Ties (|d| = 1, 1, 2): mid-ranks 1.5, 1.5, 3; W− = 1.5; variance (3·4·7 − ½·2·3)/24.
  r = WilcoxonSignedRank({1.0, -1.0, 2.0});
  EXPECT_FALSE(r.exact);
  EXPECT_EQ(r.statistic, 1.5);
  EXPECT_NEAR(r.p_value, std::erfc(std::abs(1.5 - 3.0) / std::sqrt(81.0 / 24.0) / std::sqrt(2.0)), 1e-15);
  // Nothing but zeros: no test.
  EXPECT_TRUE(std::isnan(WilcoxonSignedRank({0.0, 0.0}).p_value));
}

}  // namespace
}  // namespace mambosim
