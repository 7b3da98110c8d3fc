// The time series' column table: headers, rows and docs/timeseries-columns.md all come from it.
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include <mambosim/math/so3.h>
#include <mambosim/sim/timeseries.h>

namespace mambosim {
namespace {

const std::string kDocs = std::string(MAMBOSIM_SOURCE_DIR) + "/docs/timeseries-columns.md";

// A sample whose every logged quantity is a distinct number, so a column reading the wrong
// field shows.
Sample DistinctSample() {
  Sample s;
  s.t = 0.125;
  s.x.p_I = Vector3d(1.5, -2.25, -0.75);
  s.x.v_I = Vector3d(0.1, 0.2, 0.3);
  s.x.q_IB = Quaterniond(Eigen::AngleAxisd(0.3, Vector3d(0.2, -0.5, 0.8).normalized()));
  s.x.w_B = Vector3d(0.01, 0.02, 0.03);
  s.x.rotor_speed = Vector4d(1000, 1001, 1002, 1003);
  s.motor_cmd = Vector4d(100, 101, 102, 103);
  s.ref.p_I = Vector3d(1.0, -2.0, -1.0);
  s.ref.v_I = Vector3d(0.4, 0.5, 0.6);
  s.ref.a_I = Vector3d(0.7, 0.8, 0.9);
  s.ref.yaw = 0.33;
  s.u.thrust = 0.61;
  s.u.tau_B = Vector3d(1e-4, 2e-4, 3e-4);
  s.wind_I = Vector3d(3.0, -1.0, 0.5);
  s.estimated = true;
  s.x_est.p_I = Vector3d(1.4, -2.2, -0.7);
  s.x_est.v_I = Vector3d(0.11, 0.21, 0.31);
  s.x_est.q_IB = Quaterniond(Eigen::AngleAxisd(0.2, Vector3d(0.1, 0.3, -0.9).normalized()));
  s.x_est.w_B = Vector3d(0.011, 0.021, 0.031);
  s.sensors.gyro_B = Vector3d(0.012, 0.022, 0.032);
  s.sensors.accel_B = Vector3d(0.5, -0.4, -9.7);
  s.sensors.sonar_range = 0.74;
  s.sensors.sonar_valid = true;
  s.sensors.flow_B = Vector2d(0.05, -0.06);
  s.sensors.flow_valid = false;
  s.sensors.baro_altitude = 0.77;
  return s;
}

// column → value of one CSV row.
std::map<std::string, double> ParseRow(const std::string& csv) {
  std::istringstream in(csv);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  std::istringstream h(header), r(row);
  std::map<std::string, double> out;
  for (std::string name, value; std::getline(h, name, ',') && std::getline(r, value, ',');) out[name] = std::stod(value);
  return out;
}

TEST(TimeseriesColumns, GroupsAppendTheirColumnsInTableOrder) {
  const auto base = TimeseriesColumns();
  ASSERT_EQ(base.size(), 42u);
  EXPECT_EQ(base.front(), "t");
  EXPECT_EQ(base.back(), "ez");
  ColumnGroups wind;
  wind.wind = true;
  ColumnGroups all = wind;
  all.estimation = true;
  EXPECT_EQ(TimeseriesColumns(wind).size(), 45u);
  const auto every = TimeseriesColumns(all);
  ASSERT_EQ(every.size(), 42u + 3u + 24u);
  EXPECT_EQ(every[42], "wind_x");
  EXPECT_EQ(every[45], "est_x");
  EXPECT_EQ(every.back(), "baro_alt");
  EXPECT_EQ(std::set<std::string>(every.begin(), every.end()).size(), every.size()) << "a column name twice";
  for (const TimeseriesField& f : TimeseriesFields()) {
    EXPECT_GE(f.width, 1);
    EXPECT_LE(f.width, 4);
    EXPECT_NE(std::string(f.meaning), "");
  }
}

TEST(TimeseriesColumns, EachColumnReadsItsOwnQuantity) {
  // GIVEN a sample with distinct values WHEN it is written with every group THEN each named
  // column holds the quantity its name says (to the bit: shortest round-trip text).
  const Sample s = DistinctSample();
  ColumnGroups all;
  all.wind = all.estimation = true;
  const auto row = ParseRow(TimeseriesCsv({s}, 1, TimeseriesFormat::kCsv, all));
  ASSERT_EQ(row.size(), TimeseriesColumns(all).size());
  const Vector3d euler = EulerZyxFromQuaternion(s.x.q_IB), est_euler = EulerZyxFromQuaternion(s.x_est.q_IB);
  const std::map<std::string, double> expected = {
      {"t", s.t}, {"x", 1.5}, {"y", -2.25}, {"z", -0.75}, {"vz", 0.3}, {"qw", s.x.q_IB.w()}, {"qz", s.x.q_IB.z()},
      {"wy_B", 0.02}, {"roll", euler.x()}, {"pitch", euler.y()}, {"yaw", euler.z()}, {"rotor_speed3", 1002},
      {"cmd4", 103}, {"ref_y", -2.0}, {"ref_vz", 0.6}, {"ref_ax", 0.7}, {"ref_yaw", 0.33}, {"thrust_cmd", 0.61},
      {"tau_y", 2e-4}, {"ex", 0.5}, {"ey", -0.25}, {"ez", 0.25}, {"wind_x", 3.0}, {"wind_z", 0.5},
      {"est_y", -2.2}, {"est_vx", 0.11}, {"est_yaw", est_euler.z()}, {"est_wz_B", 0.031}, {"gyro_x", 0.012},
      {"acc_z", -9.7}, {"sonar_range", 0.74}, {"sonar_valid", 1.0}, {"flow_y", -0.06}, {"flow_valid", 0.0},
      {"baro_alt", 0.77}};
  for (const auto& [name, value] : expected) {
    ASSERT_TRUE(row.count(name)) << name;
    EXPECT_EQ(row.at(name), value) << name;
  }
}

TEST(TimeseriesColumns, NpyHoldsTheCsvsColumnsAndDoubles) {
  // The .npy header names the same columns; its one record holds the same doubles.
  const Sample s = DistinctSample();
  ColumnGroups all;
  all.wind = all.estimation = true;
  const std::string npy = TimeseriesCsv({s}, 1, TimeseriesFormat::kNpy, all);
  const auto columns = TimeseriesColumns(all);
  const std::size_t header_len = static_cast<unsigned char>(npy[8]) | (static_cast<unsigned char>(npy[9]) << 8);
  const std::string dict = npy.substr(10, header_len);
  EXPECT_NE(dict.find("'shape': (1,)"), std::string::npos) << dict;
  ASSERT_EQ(npy.size(), 10 + header_len + columns.size() * sizeof(double));
  const auto row = ParseRow(TimeseriesCsv({s}, 1, TimeseriesFormat::kCsv, all));
  for (std::size_t c = 0; c < columns.size(); ++c) {
    EXPECT_NE(dict.find("('" + columns[c] + "', '<f8')"), std::string::npos) << columns[c];
    double v;
    std::memcpy(&v, npy.data() + 10 + header_len + c * sizeof(double), sizeof v);
    EXPECT_EQ(v, row.at(columns[c])) << columns[c];
  }
}

TEST(TimeseriesFormats, TheTableNamesEveryFormatOnce) {
  std::set<std::string> names, files;
  for (const TimeseriesFormatDef& d : TimeseriesFormats()) {
    names.insert(d.name);
    files.insert(d.file_name);
    EXPECT_EQ(&FormatDef(d.format), &d);
  }
  EXPECT_EQ(names, (std::set<std::string>{"csv", "npy"}));
  EXPECT_EQ(files.size(), TimeseriesFormats().size());
  EXPECT_STREQ(TimeseriesFileName(TimeseriesFormat::kNpy), "timeseries.npy");
}

TEST(TimeseriesColumns, DocsTimeseriesColumnsMdIsTheTable) {
  // docs/timeseries-columns.md is generated from the table; MAMBOSIM_WRITE_DOCS=1 rewrites it.
  const std::string generated = TimeseriesColumnsMarkdown();
  if (std::getenv("MAMBOSIM_WRITE_DOCS")) std::ofstream(kDocs, std::ios::binary) << generated;
  std::ifstream in(kDocs, std::ios::binary);
  ASSERT_TRUE(in) << kDocs << " is missing: run this test with MAMBOSIM_WRITE_DOCS=1";
  const std::string written((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(written, generated) << "docs/timeseries-columns.md differs from the column table: rerun "
                                   "MAMBOSIM_WRITE_DOCS=1 build/release/tests/test_timeseries_columns";
}

}  // namespace
}  // namespace mambosim
