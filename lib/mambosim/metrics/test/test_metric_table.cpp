// The one metric vocabulary (docs/design.md §8): every metric is defined once in the table, and
// metrics.json, summary.csv and the README say exactly its names, with the values of the fields
// they name.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <mambosim/scenario/output.h>
#include <mambosim/sweep/summary.h>

namespace mambosim {
namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A report whose every number differs from every other, so that a metric reading the wrong field
// cannot pass: field k holds 0.1 + k/64 (exact in binary), the counters 1000 + k.
RunReport DistinctReport(bool estimation) {
  RunReport r;
  r.scenario = "s";
  r.controller = "c";
  r.estimation = estimation;
  double v = 0.1;
  auto next = [&v] { return v += 1.0 / 64.0; };
  Metrics& m = r.metrics;
  m.samples = 977;
  m.rmse_position = {next(), next(), next()};
  m.rmse_position_3d = next();
  m.max_position_error = next();
  m.rmse_velocity_3d = next();
  m.rms_attitude_error_deg = next();
  m.rms_thrust = next();
  m.rms_torque = next();
  m.saturation_fraction = next();
  m.final_position_error = next();
  m.estimated_samples = 5;
  m.estimation_rmse_position = {next(), next(), next()};
  m.estimation_rmse_position_3d = next();
  m.estimation_rmse_velocity_3d = next();
  m.estimation_rms_attitude_error_deg = next();
  r.cvode = {1001, 1002, 1003, 1004, 1005, 1006};
  r.simulated_time = next();
  r.wall_time = 0.5;
  return r;
}

// What each name means, written out by hand here (independently of the table's getters).
std::map<std::string, double> Expected(const RunReport& r) {
  const Metrics& m = r.metrics;
  return {{"samples", static_cast<double>(m.samples)},
          {"rmse_position_x_m", m.rmse_position.x()},
          {"rmse_position_y_m", m.rmse_position.y()},
          {"rmse_position_z_m", m.rmse_position.z()},
          {"rmse_position_3d_m", m.rmse_position_3d},
          {"max_position_error_m", m.max_position_error},
          {"final_position_error_m", m.final_position_error},
          {"rmse_velocity_mps", m.rmse_velocity_3d},
          {"rms_attitude_error_deg", m.rms_attitude_error_deg},
          {"rms_thrust_n", m.rms_thrust},
          {"rms_torque_nm", m.rms_torque},
          {"saturation_fraction", m.saturation_fraction},
          {"estimation_rmse_position_x_m", m.estimation_rmse_position.x()},
          {"estimation_rmse_position_y_m", m.estimation_rmse_position.y()},
          {"estimation_rmse_position_z_m", m.estimation_rmse_position.z()},
          {"estimation_rmse_position_3d_m", m.estimation_rmse_position_3d},
          {"estimation_rmse_velocity_mps", m.estimation_rmse_velocity_3d},
          {"estimation_rms_attitude_error_deg", m.estimation_rms_attitude_error_deg},
          {"cvode_steps", static_cast<double>(r.cvode.steps)},
          {"cvode_rhs_evals", static_cast<double>(r.cvode.rhs_evals)},
          {"cvode_error_test_failures", static_cast<double>(r.cvode.error_test_failures)},
          {"cvode_nonlinear_failures", static_cast<double>(r.cvode.nonlinear_failures)},
          {"cvode_reinits", static_cast<double>(r.cvode.reinits)},
          {"cvode_fallback_reinits", static_cast<double>(r.cvode.fallback_reinits)},
          {"simulated_time_s", r.simulated_time}};
}

TEST(MetricTable, NamesAreUniqueAndCarryTheirUnit) {
  // The project's convention: a name ends in its unit; a count or a fraction says so instead.
  const std::map<std::string, std::string> suffix = {{"m", "_m"},   {"m/s", "_mps"}, {"deg", "_deg"}, {"N", "_n"},
                                                     {"N m", "_nm"}, {"s", "_s"},     {"fraction", "_fraction"}};
  std::set<std::string> names;
  for (const MetricDef& m : MetricTable()) {
    EXPECT_TRUE(names.insert(m.name).second) << m.name << " defined twice";
    EXPECT_EQ(FindMetric(m.name), &m);
    EXPECT_FALSE(RenamedMetric(m.name)) << m.name << " is also an old name";
    if (*m.unit) {
      ASSERT_TRUE(suffix.count(m.unit)) << m.name << ": unit " << m.unit;
      EXPECT_TRUE(EndsWith(m.name, suffix.at(m.unit))) << m.name << " does not end in " << suffix.at(m.unit);
    } else {
      EXPECT_TRUE(m.integer) << m.name << ": no unit, so a count";
    }
    EXPECT_TRUE(*m.label && *m.description) << m.name;
    EXPECT_GT(m.digits, 0) << m.name;
  }
  EXPECT_EQ(names.size(), Expected(DistinctReport(true)).size());
  EXPECT_FALSE(FindMetric("no_such_metric"));
}

TEST(MetricTable, EveryOldNameMapsToAMetric) {
  for (const char* old : {"rmse_x_m", "rmse_y_m", "rmse_z_m", "rmse_3d_m", "max_error_m", "final_error_m",
                          "rms_attitude_deg", "rmse_position_m.3d", "estimation_rmse_position_m.x", "cvode.steps",
                          "cvode.fallback_reinits"}) {
    const char* now = RenamedMetric(old);
    ASSERT_TRUE(now) << old;
    EXPECT_TRUE(FindMetric(now)) << old << " → " << now;
  }
  EXPECT_FALSE(RenamedMetric("rmse_velocity_mps"));  // unchanged names are not "renamed"
  EXPECT_EQ(UnknownMetricMessage("max_error_m", MetricNames()),
            "metric max_error_m was renamed max_position_error_m in this version");
  // Renamed to a metric the reader does not accept: listed as unknown, with what it accepts.
  EXPECT_EQ(UnknownMetricMessage("cvode.reinits", {"a", "b"}), "unknown metric cvode.reinits (known: a, b)");
}

TEST(MetricTable, MetricsJsonHoldsEveryMetricUnderItsName) {
  for (bool estimation : {false, true}) {
    // GIVEN a report whose every value is distinct
    const RunReport r = DistinctReport(estimation);
    // WHEN it is written as metrics.json
    const nlohmann::ordered_json j = nlohmann::ordered_json::parse(MetricsJson(r));
    // THEN every key but the run's identity and window is a metric of the table, holding the
    // value of the field its name means; the estimation metrics only with an estimator
    std::set<std::string> seen;
    for (const auto& [key, value] : j.items()) {
      if (key == "scenario" || key == "controller" || key == "status" || key == "message" || key == "wall_time_s" ||
          key == "window")
        continue;
      ASSERT_TRUE(FindMetric(key)) << "metrics.json key " << key << " is not in the table";
      EXPECT_EQ(value.get<double>(), Expected(r).at(key)) << key;
      EXPECT_EQ(value.is_number_integer(), FindMetric(key)->integer) << key;
      seen.insert(key);
    }
    for (const MetricDef& m : MetricTable())
      EXPECT_EQ(seen.count(m.name), m.group != MetricGroup::kEstimation || estimation ? 1u : 0u) << m.name;
  }
}

TEST(MetricTable, SummaryColumnsAreTheTablesSummaryMetrics) {
  const RunReport r = DistinctReport(false);
  RunOutcome o;
  o.status = "completed";
  o.has_report = true;
  o.report = r;
  std::vector<std::string> header, row;
  SplitCsvLine(CsvLine(SummaryHeader({"p"})), header);
  SplitCsvLine(SummaryRow(3, {std::string("v")}, o), row);
  ASSERT_EQ(header.size(), row.size());
  std::vector<std::string> metric_columns(header.begin() + 3, header.end() - 1);
  std::vector<std::string> want;
  for (const MetricDef* m : SummaryMetrics()) want.emplace_back(m->name);
  EXPECT_EQ(metric_columns, want);
  for (std::size_t i = 3; i + 1 < header.size(); ++i)
    EXPECT_EQ(std::stod(row[i]), Expected(r).at(header[i])) << header[i];
}

TEST(MetricTable, EstimatorSweepsAddTheEstimationMetricsInTableOrder) {
  // A sweep that flies an estimator: the summary columns plus every estimation metric, in the
  // table's order, each cell the report's own number; a run of it without an estimator: empty cells.
  std::vector<std::string> want;
  for (const MetricDef& m : MetricTable())
    if (m.summary || m.group == MetricGroup::kEstimation) want.emplace_back(m.name);
  std::vector<std::string> got;
  for (const MetricDef* m : SummaryMetrics(true)) got.emplace_back(m->name);
  EXPECT_EQ(got, want);
  EXPECT_EQ(SummaryMetrics(true).size(), SummaryMetrics().size() + 6);
  for (const bool estimated : {true, false}) {
    RunOutcome o;
    o.status = "completed";
    o.has_report = true;
    o.report = DistinctReport(estimated);
    std::vector<std::string> header, row;
    SplitCsvLine(CsvLine(SummaryHeader({"p"}, true)), header);
    SplitCsvLine(SummaryRow(3, {std::string("v")}, o, true), row);
    ASSERT_EQ(header.size(), row.size());
    for (std::size_t i = 3; i + 1 < header.size(); ++i) {
      if (FindMetric(header[i])->group == MetricGroup::kEstimation && !estimated)
        EXPECT_EQ(row[i], "") << header[i];
      else
        EXPECT_EQ(std::stod(row[i]), Expected(o.report).at(header[i])) << header[i];
    }
  }
}

TEST(MetricTable, TheDocumentationDocumentsEveryMetric) {
  // docs/outputs.md's metrics table is where a user looks a name up: every metric has its row.
  std::ifstream in(std::string(MAMBOSIM_SOURCE_DIR) + "/docs/outputs.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string readme = ss.str();
  for (const MetricDef& m : MetricTable())
    EXPECT_NE(readme.find(std::string("| `") + m.name + "` |"), std::string::npos) << m.name << " has no row in docs/outputs.md";
}

}  // namespace
}  // namespace mambosim
