// Run outputs: samples streamed while flying (the CSV writer, the metrics) are exactly the logged
// ones, and `mambosim run`'s streamed files equal the ones written from a kept log (docs/design.md §8).
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include <mambosim/scenario/output.h>
#include "test_helpers.h"

namespace mambosim {
namespace {
namespace fs = std::filesystem;
using testing::LoadShipped;

using testing::ReadFile;

class Outputs : public testing::TempDirTest {
 protected:
  // metrics.json without its wall-time line (the only value two runs may not share).
  static std::string MetricsWithoutWallTime(const fs::path& p) {
    std::istringstream in(ReadFile(p));
    std::string line, out;
    while (std::getline(in, line)) {
      if (line.find("\"wall_time_s\"") == std::string::npos) out += line + "\n";
    }
    return out;
  }
};

// A completed TG-ELQR flight and a hover that crashes part-way (its last sample is the strike).
std::vector<ScenarioConfig> Cases() {
  return {LoadShipped("paper_lemniscate", "tgelqr", {"duration=2"}),
          LoadShipped("hover", "", {"initial_state.velocity_offset=[0, 0, 5]", "output.decimation=7"})};
}

TEST_F(Outputs, StreamedSamplesAndMetricsEqualTheKeptLogs) {
  for (const ScenarioConfig& c : Cases()) {
    const RunResult kept = RunScenario(c);
    std::vector<Sample> streamed;
    SampleOutput output;
    output.keep_log = false;
    output.sink = [&streamed](const Sample& s) { streamed.push_back(s); };
    const RunResult lean = RunScenario(c, output);
    EXPECT_TRUE(lean.sim.log.empty());
    ASSERT_EQ(streamed.size(), kept.sim.log.size()) << c.name;
    EXPECT_EQ(TimeseriesCsv(streamed, 1), TimeseriesCsv(kept.sim.log, 1)) << c.name;
    EXPECT_EQ(lean.report.status, kept.report.status);
    EXPECT_EQ(kept.report.status, c.name == "hover" ? RunStatus::kCrashed : RunStatus::kCompleted);
    // Metrics accumulated on the fly equal the ones computed from the log, bit for bit.
    const Metrics from_log = ComputeMetrics(kept.sim.log, c.metrics);
    for (const Metrics& m : {kept.report.metrics, lean.report.metrics}) {
      EXPECT_EQ(m.samples, from_log.samples);
      EXPECT_EQ(m.rmse_position, from_log.rmse_position);
      EXPECT_EQ(m.rmse_position_3d, from_log.rmse_position_3d);
      EXPECT_EQ(m.max_position_error, from_log.max_position_error);
      EXPECT_EQ(m.final_position_error, from_log.final_position_error);
      EXPECT_EQ(m.rmse_velocity_3d, from_log.rmse_velocity_3d);
      EXPECT_EQ(m.rms_attitude_error_deg, from_log.rms_attitude_error_deg);
      EXPECT_EQ(m.rms_thrust, from_log.rms_thrust);
      EXPECT_EQ(m.rms_torque, from_log.rms_torque);
      EXPECT_EQ(m.saturation_fraction, from_log.saturation_fraction);
    }
  }
}

TEST_F(Outputs, RunToDirectoryWritesTheSameFilesAsAKeptLog) {
  for (const ScenarioConfig& c : Cases()) {
    const fs::path streamed = dir_ / ("streamed_" + c.name), kept = dir_ / ("kept_" + c.name);
    const RunResult a = RunToDirectory(streamed.string(), c);
    EXPECT_TRUE(a.sim.log.empty());
    const RunResult b = RunScenario(c);
    WriteRunOutputs(kept.string(), c, b);
    for (const char* file : {"timeseries.csv", "resolved.yaml"}) {
      EXPECT_EQ(ReadFile(streamed / file), ReadFile(kept / file)) << c.name << " " << file;
    }
    EXPECT_EQ(MetricsWithoutWallTime(streamed / "metrics.json"), MetricsWithoutWallTime(kept / "metrics.json"));
    // Nothing but the three files (no temporaries left behind).
    EXPECT_EQ(std::distance(fs::directory_iterator(streamed), fs::directory_iterator()), 3);
  }
}

TEST_F(Outputs, AnUnfinishedTimeseriesLeavesNoFile) {
  const RunResult r = RunScenario(LoadShipped("hover", "", {"duration=1"}));
  const fs::path path = dir_ / "timeseries.csv";
  {
    TimeseriesCsvWriter w(path.string(), 1);
    for (const Sample& s : r.sim.log) w.Add(s);  // 201 rows: more than the first chunk
    // destroyed without Commit(), as when the run throws part-way
  }
  EXPECT_TRUE(fs::is_empty(dir_));
  EXPECT_THROW(TimeseriesCsvWriter((dir_ / "missing" / "timeseries.csv").string(), 1), std::runtime_error);
}

// output.format: npy. The .npy layout is checked here against the NumPy format 1.0 spec (NEP 1);
// tests/npy_matches_csv.py loads it with numpy itself and compares it with the CSV to the bit.
TEST_F(Outputs, NpyIsANumpyStructuredArrayOfTheCsvColumnsAndValues) {
  for (ScenarioConfig c : Cases()) {
    c.output.format = TimeseriesFormat::kNpy;
    const fs::path streamed = dir_ / ("npy_" + c.name), kept = dir_ / ("kept_npy_" + c.name);
    RunToDirectory(streamed.string(), c);
    const RunResult r = RunScenario(c);
    WriteRunOutputs(kept.string(), c, r);
    const std::string npy = ReadFile(streamed / "timeseries.npy");
    EXPECT_EQ(npy, ReadFile(kept / "timeseries.npy")) << c.name;
    EXPECT_EQ(npy, TimeseriesCsv(r.sim.log, c.output.decimation, TimeseriesFormat::kNpy));
    EXPECT_FALSE(fs::exists(streamed / "timeseries.csv"));
    // Magic, version 1.0, little-endian header length; data aligned to 64 bytes.
    ASSERT_GT(npy.size(), 10u);
    EXPECT_EQ(npy.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
    const std::size_t header_len = static_cast<unsigned char>(npy[8]) + 256u * static_cast<unsigned char>(npy[9]);
    EXPECT_EQ((10 + header_len) % 64, 0u);
    const std::string header = npy.substr(10, header_len);
    EXPECT_EQ(header.back(), '\n');
    // One '<f8' field per CSV column, in CSV order; the shape counts the CSV's data rows.
    const std::string csv = TimeseriesCsv(r.sim.log, c.output.decimation);
    const long rows = std::count(csv.begin(), csv.end(), '\n') - 1;
    std::string descr;
    for (const std::string& col : TimeseriesColumns()) descr += "('" + col + "', '<f8'), ";
    EXPECT_NE(header.find("{'descr': [" + descr + "], 'fortran_order': False, 'shape': (" + std::to_string(rows) + ",), }"),
              std::string::npos) << header;
    ASSERT_EQ(npy.size(), 10 + header_len + static_cast<std::size_t>(rows) * TimeseriesColumns().size() * 8);
    // The first record is the first CSV row: t = 0 and the initial position.
    double first[3];
    std::memcpy(first, npy.data() + 10 + header_len, sizeof first);
    EXPECT_EQ(first[0], 0.0);
    EXPECT_EQ(first[1], r.sim.log.front().x.p_I.x());
    EXPECT_EQ(first[2], r.sim.log.front().x.p_I.y());
    // resolved.yaml names the format and reproduces it; a CSV run's resolved.yaml has no such key.
    const std::string resolved = ReadFile(streamed / "resolved.yaml");
    EXPECT_NE(resolved.find("  format: npy\n"), std::string::npos) << resolved;
    EXPECT_EQ(LoadScenarioConfig((streamed / "resolved.yaml").string()).output.format, TimeseriesFormat::kNpy);
    c.output.format = TimeseriesFormat::kCsv;
    EXPECT_EQ(ResolvedYaml(c).find("format:"), std::string::npos);
  }
}

TEST(TimeseriesColumns, EachNamedColumnHoldsTheFieldItsNameSays) {
  // GIVEN a sample whose body rates, rotor speeds and estimated body rates are all distinct
  Sample s;
  s.t = 0.25;
  s.x.w_B = {0.11, -0.22, 0.33};
  s.x.rotor_speed = {401.0, 402.0, 403.0, 404.0};
  s.motor_cmd = {101.0, 102.0, 103.0, 104.0};
  s.x_est.w_B = {-0.44, 0.55, -0.66};
  s.estimated = true;
  ColumnGroups groups;
  groups.estimation = true;
  // WHEN it is written as timeseries.csv
  std::istringstream csv(TimeseriesCsv({s}, 1, TimeseriesFormat::kCsv, groups));
  std::string head, row;
  std::getline(csv, head);
  std::getline(csv, row);
  std::map<std::string, double> at;
  std::istringstream hs(head), rs(row);
  for (std::string h, v; std::getline(hs, h, ',') && std::getline(rs, v, ',');) at[h] = std::stod(v);
  // THEN the columns named after w_B, rotor_speed and the estimate's w_B hold exactly those
  // (docs/outputs.md "timeseries.csv"; renamed from p q r, w1..w4, est_p..r), and the old names are gone
  const std::map<std::string, double> want = {
      {"wx_B", 0.11},          {"wy_B", -0.22},         {"wz_B", 0.33},          {"rotor_speed1", 401.0},
      {"rotor_speed2", 402.0}, {"rotor_speed3", 403.0}, {"rotor_speed4", 404.0}, {"cmd1", 101.0},
      {"cmd4", 104.0},         {"est_wx_B", -0.44},     {"est_wy_B", 0.55},      {"est_wz_B", -0.66}};
  for (const auto& [name, value] : want) {
    ASSERT_TRUE(at.count(name)) << name << " missing from " << head;
    EXPECT_EQ(at.at(name), value) << name;
  }
  for (const char* old : {"p", "q", "r", "w1", "w2", "w3", "w4", "est_p", "est_q", "est_r"})
    EXPECT_FALSE(at.count(old)) << old;
}

}  // namespace
}  // namespace mambosim
