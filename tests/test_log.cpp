// Flight logs: the Rolling Spider example flight (tests/data/rolling_spider/) through
// configs/logs/rolling_spider.yaml, the reader's errors on bad logs, the estimator replay.

#include <cmath>
#include <fstream>

#include <matio.h>

#include <gtest/gtest.h>

#include "generated_docs.h"

#include <mambosim/io/config_error.h>
#include <mambosim/log/flight_log.h>
#include <mambosim/log/replay.h>
#include <mambosim/math/so3.h>
#include <mambosim/log/signals.h>
#include <mambosim/log/vibration.h>

#include "test_helpers.h"

namespace mambosim {
namespace {

using testing::SourcePath;

const std::string kLog = SourcePath("tests/data/rolling_spider/RSdata_exampleflight.mat");
const std::string kMapping = SourcePath("configs/logs/rolling_spider.yaml");

// The message of the ConfigError `f` throws ("" if none).
template <class F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(FlightLog, ReadsTheRollingSpiderExampleFlight) {
  const SignalTable table = ReadMatLog(kLog);
  // rt_yout's 29 ports and its time.
  EXPECT_EQ(table.signals.size(), 31u) << table.Names();  // rt_tout, rt_yout.time and its 29 ports
  ASSERT_NE(table.Find("motors_refout"), nullptr);
  EXPECT_EQ(table.Find("motors_refout")->values.cols(), 4);

  const FlightLog log = LoadFlightLog(kLog, kMapping);
  ASSERT_EQ(log.size(), 3600);
  EXPECT_DOUBLE_EQ(log.rate, 200.0);
  EXPECT_DOUBLE_EQ(log.t[0], 0.0);
  EXPECT_NEAR(log.t[3599], 17.995, 1e-9);
  EXPECT_EQ(log.channels.size(), 18u);  // every channel of the schema but time
  // The reversed motors (2 and 4) come out positive: the spin sign is gone.
  const Eigen::MatrixXd& m = log.Channel("commands.motors", "test");
  EXPECT_GT(m.minCoeff(), 0.0);
  EXPECT_NEAR(m(0, 1), 293.5089, 1e-3);
  // The flow port times 20 is a velocity (params opticalFlowToVelocity_gain).
  const Eigen::MatrixXd& cal = log.Channel("calibration.accelerometer", "test");
  EXPECT_NEAR(cal(0, 2), -9.5454, 1e-4);
  EXPECT_TRUE((cal.rowwise() - cal.row(0)).isZero(0.0));  // the start-up calibration is one value
  // A constant channel.
  EXPECT_DOUBLE_EQ(log.Channel("calibration.gyro_gain", "test")(1234, 1), 1.00644);
}

// The calibration is the flight software's: the onboard body rates p, q are (raw − sensorCal)
// divided by the gyro gains, to the last bits (r is low-pass filtered onboard, IIR_IMUgyro_r).
TEST(FlightLog, CalibrationIsTheFlightSoftwares) {
  const FlightLog log = LoadFlightLog(kLog, kMapping);
  const CalibratedImu imu = CalibrateImu(log, 9.81);
  const Eigen::MatrixXd& onboard = log.Channel("estimate.body_rates", "test");
  for (int axis = 0; axis < 2; ++axis)
    EXPECT_LT((imu.gyro_B.col(axis) - onboard.col(axis)).cwiseAbs().maxCoeff(), 1e-12) << axis;
}

class FlightLogErrors : public testing::TempDirTest {
 protected:
  // A flat MAT v5 file (one variable per signal) of the log's first 200 samples, with `edit`
  // applied to the variables first.
  template <class Edit>
  std::string WriteFlat(const std::string& name, Edit edit) {
    const SignalTable table = ReadMatLog(kLog);
    std::vector<LogSignal> vars;
    for (const LogSignal& s : table.signals) vars.push_back({s.name, s.values.topRows(200)});
    edit(vars);
    const std::string path = (dir_ / name).string();
    mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
    EXPECT_NE(mat, nullptr);
    for (const LogSignal& v : vars) {
      size_t dims[2] = {static_cast<size_t>(v.values.rows()), static_cast<size_t>(v.values.cols())};
      Eigen::MatrixXd data = v.values;  // column-major, as MAT stores it
      matvar_t* var = Mat_VarCreate(v.name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, data.data(), 0);
      Mat_VarWrite(mat, var, MAT_COMPRESSION_NONE);
      Mat_VarFree(var);
    }
    Mat_Close(mat);
    return path;
  }
  std::string WriteText(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  static void Drop(std::vector<LogSignal>& v, const std::string& name) {
    v.erase(std::remove_if(v.begin(), v.end(), [&](const LogSignal& s) { return s.name == name; }), v.end());
  }
  static LogSignal& Named(std::vector<LogSignal>& v, const std::string& name) {
    for (LogSignal& s : v)
      if (s.name == name) return s;
    throw std::runtime_error(name);
  }
};

TEST_F(FlightLogErrors, AFlatMatFileReadsLikeTheStructure) {
  const FlightLog log = LoadFlightLog(WriteFlat("flat.mat", [](auto&) {}), kMapping);
  const FlightLog full = LoadFlightLog(kLog, kMapping);
  ASSERT_EQ(log.size(), 200);
  for (const auto& [name, m] : log.channels) EXPECT_TRUE(m == full.channels.at(name).topRows(200)) << name;
}

TEST_F(FlightLogErrors, AMissingSignalIsNamedWithTheMappingsLineAndKey) {
  const std::string e = ErrorOf([&] { LoadFlightLog(WriteFlat("missing.mat", [](auto& v) { Drop(v, "ddzb"); }), kMapping); });
  EXPECT_NE(e.find("no signal 'ddzb'"), std::string::npos) << e;
  EXPECT_NE(e.find("rolling_spider.yaml:15: sensors.accelerometer.signals[2]"), std::string::npos) << e;
}

TEST_F(FlightLogErrors, AWrongLengthIsNamed) {
  const std::string e = ErrorOf([&] {
    LoadFlightLog(WriteFlat("short.mat", [](auto& v) { Named(v, "prsb").values.conservativeResize(150, 1); }), kMapping);
  });
  EXPECT_NE(e.find("prsb: 150 samples where time has 200"), std::string::npos) << e;
  EXPECT_NE(e.find("rolling_spider.yaml:18: sensors.pressure.signal"), std::string::npos) << e;
}

TEST_F(FlightLogErrors, ANanIsNamedWithItsSample) {
  const std::string e = ErrorOf([&] {
    LoadFlightLog(WriteFlat("nan.mat", [](auto& v) { Named(v, "ddxb").values(100, 0) = std::nan(""); }), kMapping);
  });
  EXPECT_NE(e.find("ddxb: nan at sample 100"), std::string::npos) << e;
}

TEST_F(FlightLogErrors, AMatV73FileIsRefused) {
  // The 128-byte header MATLAB writes before the HDF5 data of a -v7.3 file.
  std::string header = "MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: Mon Jan  1 00:00:00 2024 HDF5 schema 1.00 .";
  header.resize(116, ' ');
  header += std::string(8, '\0');
  header += std::string("\x00\x02IM", 4);
  header += std::string(384, '\0');
  const std::string e = ErrorOf([&] { LoadFlightLog(WriteText("v73.mat", header), kMapping); });
  EXPECT_NE(e.find("MAT v7.3 (HDF5)"), std::string::npos) << e;
  EXPECT_NE(ErrorOf([&] { ReadMatLog(WriteText("junk.mat", "hello")); }).find("not a MAT file"), std::string::npos);
}

TEST_F(FlightLogErrors, ADamagedStructureIsRefusedNotACrash) {
  // A fuzz finding (fuzz/inputs/log/damaged_struct.mat, from the example flight): libmatio read a
  // struct whose field pointers are missing without complaint, and its field accessors then read
  // through a null pointer (the CLI died with SIGSEGV). The damage is a size: the first variable
  // declares more data than it holds, and the file is refused there, before libmatio reads it.
  const std::string e = ErrorOf([] { ReadMatLog(SourcePath("fuzz/inputs/log/damaged_struct.mat")); });
  EXPECT_NE(e.find("damaged_struct.mat"), std::string::npos) << e;
  EXPECT_NE(e.find("variable 'rt_tout' (byte 128): data: declares 4244664448 bytes where its container holds 28800"),
            std::string::npos) << e;
}

// MAT v5 bytes written by hand (MATLAB's "MAT-File Format"), to say exactly what is damaged.
namespace mat {
std::string U32(std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); }
// A data element: tag and bytes, padded to 8.
std::string Element(std::uint32_t type, const std::string& bytes) {
  std::string e = U32(type) + U32(static_cast<std::uint32_t>(bytes.size())) + bytes;
  e.resize((e.size() + 7) / 8 * 8, '\0');
  return e;
}
std::string Doubles(std::size_t n) { return Element(9, std::string(8 * n, '\0')); }
// An miMATRIX of `array_class` with these dimensions and name, then `body`.
std::string Matrix(int array_class, std::vector<std::int32_t> dims, const std::string& name, const std::string& body) {
  std::string d;
  for (std::int32_t x : dims) d += U32(static_cast<std::uint32_t>(x));
  return Element(14, Element(6, U32(static_cast<std::uint32_t>(array_class)) + U32(0)) + Element(5, d) + Element(1, name) + body);
}
std::string Numeric(const std::string& name, std::int32_t rows, std::size_t stored) {
  return Matrix(6, {rows, 1}, name, Doubles(stored));
}
// The 128-byte header; `subsystem` is the offset of the subsystem data (0: none).
std::string File(const std::string& variables, std::uint64_t subsystem = 0) {
  std::string h = "MATLAB 5.0 MAT-file, written by test_log";
  h.resize(116, ' ');
  h += std::string(reinterpret_cast<const char*>(&subsystem), 8);
  h += std::string("\x00\x01IM", 4);
  return h + variables;
}
}  // namespace mat

TEST_F(FlightLogErrors, SizesTheFileDoesNotHoldAreRefusedNamingTheVariable) {
  // libmatio allocates what a variable's dimensions declare before reading it: the 1.3 KB fuzz
  // finding asked for 4.98 GB. Each size is checked against its parent and the file first.
  const std::string ok = mat::Numeric("t", 3, 3);
  auto error = [&](const std::string& file, const std::string& vars) { return ErrorOf([&] { ReadMatLog(WriteText(file, mat::File(vars))); }); };
  std::string e = error("dims.mat", ok + mat::Numeric("big", 1 << 30, 1) + mat::Numeric("after", 3, 3));
  EXPECT_NE(e.find("dims.mat: malformed MAT v5 data: variable 'big' (byte 216): data: 8 bytes of data for 1073741824 values of 8 bytes"),
            std::string::npos) << e;
  // A struct of 2^20 elements × 2 fields in a few bytes.
  const std::string fields = mat::U32(5 | (4u << 16)) + mat::U32(2) + mat::Element(1, std::string("a\0b\0", 4));
  e = error("struct.mat", ok + mat::Matrix(2, {1 << 20, 1}, "s", fields + mat::Numeric("", 1, 1)));
  EXPECT_NE(e.find("variable 's' (byte 216): declares 2097152 fields in 64 bytes"), std::string::npos) << e;
  // An element longer than the file (the name's size is a lie).
  std::string lie = mat::Numeric("x", 3, 3);
  lie.replace(44, 4, mat::U32(0xfffffff0u));
  e = error("name.mat", ok + lie);
  EXPECT_NE(e.find("the variable at byte 216: name: declares 4294967280 bytes where its container holds"), std::string::npos) << e;
}

TEST_F(FlightLogErrors, AVariableLibmatioStopsAtIsAnErrorNotTheEndOfTheFile) {
  // An element of another type between two variables: libmatio stops reading there, and every
  // later variable used to be dropped without a word.
  const std::string vars = mat::Numeric("t", 3, 3) + mat::Element(99, std::string(8, 'x')) + mat::Numeric("gyro", 3, 3);
  const std::string e = ErrorOf([&] { ReadMatLog(WriteText("stop.mat", mat::File(vars))); });
  EXPECT_NE(e.find("stop.mat: malformed MAT v5 data: the variable at byte 216: an element of type 99"), std::string::npos) << e;
  // The same file without it reads both.
  const SignalTable both = ReadMatLog(WriteText("both.mat", mat::File(mat::Numeric("t", 3, 3) + mat::Numeric("gyro", 3, 3))));
  EXPECT_EQ(both.Names(), "t, gyro");
}

TEST_F(FlightLogErrors, EveryKindOfVariableLibmatioWritesPassesTheChecks) {
  // The checks refuse only what is malformed: a file of every class libmatio writes (numeric of
  // several types, logical, char, cell, struct, sparse), compressed or not, reads, and
  // its real numeric variables are its signals.
  for (const matio_compression compression : {MAT_COMPRESSION_NONE, MAT_COMPRESSION_ZLIB}) {
    const std::string path = (dir_ / (compression == MAT_COMPRESSION_NONE ? "plain.mat" : "zlib.mat")).string();
    mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
    ASSERT_NE(mat, nullptr);
    auto write = [&](matvar_t* v) {
      ASSERT_NE(v, nullptr);
      Mat_VarWrite(mat, v, compression);
      Mat_VarFree(v);
    };
    double t[5] = {0, 0.005, 0.01, 0.015, 0.02};
    std::int8_t small[3] = {1, -2, 3};
    std::uint8_t flags[2] = {1, 0};
    char text[6] = "hello";
    std::size_t col[2] = {5, 1}, row3[2] = {1, 3}, row2[2] = {1, 2}, row5[2] = {1, 5}, one[2] = {1, 1};
    write(Mat_VarCreate("t", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, col, t, MAT_F_DONT_COPY_DATA));
    write(Mat_VarCreate("i8", MAT_C_INT8, MAT_T_INT8, 2, row3, small, MAT_F_DONT_COPY_DATA));
    write(Mat_VarCreate("flag", MAT_C_UINT8, MAT_T_UINT8, 2, row2, flags, MAT_F_DONT_COPY_DATA | MAT_F_LOGICAL));
    write(Mat_VarCreate("label", MAT_C_CHAR, MAT_T_UINT8, 2, row5, text, MAT_F_DONT_COPY_DATA));
    matvar_t* cell = Mat_VarCreate("c", MAT_C_CELL, MAT_T_CELL, 2, row2, nullptr, 0);
    Mat_VarSetCell(cell, 0, Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, col, t, 0));
    Mat_VarSetCell(cell, 1, Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT8, 2, row5, text, 0));
    write(cell);
    const char* names[2] = {"a", "b"};
    matvar_t* st = Mat_VarCreateStruct("s", 2, one, names, 2);
    Mat_VarSetStructFieldByName(st, "a", 0, Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, col, t, 0));
    Mat_VarSetStructFieldByName(st, "b", 0, Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT8, 2, row5, text, 0));
    write(st);
    mat_uint32_t ir[3] = {0, 1, 2}, jc[4] = {0, 1, 2, 3};
    double values[3] = {1, 1, 1};
    mat_sparse_t sparse = {3, ir, 3, jc, 4, 3, values};
    std::size_t square[2] = {3, 3};
    write(Mat_VarCreate("sp", MAT_C_SPARSE, MAT_T_DOUBLE, 2, square, &sparse, MAT_F_DONT_COPY_DATA));
    Mat_Close(mat);
    const SignalTable table = ReadMatLog(path);
    EXPECT_EQ(table.Names(), "t, i8, flag") << path;
    ASSERT_NE(table.Find("t"), nullptr);
    EXPECT_EQ(table.Find("t")->values(4, 0), 0.02);
    EXPECT_EQ(table.Find("i8")->values(1, 0), -2);
  }
}

TEST_F(FlightLogErrors, AVariableWithoutANameIsRefused) {
  // A fuzz finding: a variable named "" (or "\0") became a signal with an empty name.
  const std::string t = mat::Numeric("t", 3, 3);
  std::string e = ErrorOf([&] { ReadMatLog(WriteText("noname.mat", mat::File(t + mat::Numeric(std::string("\0", 1), 3, 3)))); });
  EXPECT_NE(e.find("noname.mat: the variable at byte 216 has no name"), std::string::npos) << e;
  e = ErrorOf([&] { ReadMatLog(WriteText("twice.mat", mat::File(t + t))); });
  EXPECT_NE(e.find("twice.mat: two variables named 't'"), std::string::npos) << e;
  // MATLAB's subsystem data (the header's offset points at it) is an unnamed uint8 array: not a signal.
  const std::string subsystem = mat::Matrix(9, {8, 1}, "", mat::Element(2, std::string(8, '\0')));
  const SignalTable table = ReadMatLog(WriteText("subsystem.mat", mat::File(t + subsystem, 128 + t.size())));
  EXPECT_EQ(table.Names(), "t");
}

TEST_F(FlightLogErrors, MappingErrorsNameFileLineAndKey) {
  const std::string base = testing::ReadFile(kMapping);
  auto with = [&](const std::string& from, const std::string& to) {
    std::string text = base;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    return WriteText("mapping.yaml", text);
  };
  EXPECT_NE(ErrorOf([&] { LoadFlightLog(kLog, with("  gyro: {signals", "  gyroscope: {signals")); })
                .find("mapping.yaml:16: sensors.gyroscope: unknown key"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { LoadFlightLog(kLog, with("unit: rad/s}\n  sonar", "unit: rpm}\n  sonar")); })
                .find("sensors.gyro.unit: unknown rate unit 'rpm' (known: rad/s, deg/s)"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { LoadFlightLog(kLog, with("[ddxb, ddyb, ddzb]", "[ddxb, ddyb]")); })
                .find("sensors.accelerometer.signals: expected a list of 3"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { LoadFlightLog(kLog, with("columns: [0, 1, 2, 3]", "columns: [0, 1, 2, 4]")); })
                .find("signal 'motors_refout' has 4 column(s), no column 4"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { LoadFlightLog(kLog, with("rate: 200", "rate: 100")); }).find("not 1/rate = 0.01 s"), std::string::npos);
}

TEST_F(FlightLogErrors, AMappingsShapesReadAsDeclared) {
  // GIVEN the shipped mapping with the accelerometer's signals as a block list, the gyro gain as
  // one number for every axis and the flow's scale one per column
  std::string text = testing::ReadFile(kMapping);
  auto replace = [&text](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("  accelerometer: {signals: [ddxb, ddyb, ddzb], unit: m/s^2}",
          "  accelerometer:\n    signals:\n      - ddxb\n      - ddyb\n      - ddzq\n    unit: m/s^2");
  replace("gyro_gain: {value: [0.99861, 1.00644, 0.99997]}", "gyro_gain: {value: 2}");
  replace("scale: 20", "scale: [20, -10]");
  // THEN a missing signal of the block list is named at its own line
  const std::string bad = WriteText("block.yaml", text);
  EXPECT_NE(ErrorOf([&] { LoadFlightLog(kLog, bad); }).find("block.yaml:19: sensors.accelerometer.signals[2]: no signal 'ddzq'"),
            std::string::npos);
  // AND, that signal named right, the constant and the scales are the channels' columns
  replace("      - ddzq", "      - ddzb");
  const FlightLog log = LoadFlightLog(kLog, WriteText("shapes.yaml", text));
  const FlightLog shipped = LoadFlightLog(kLog, kMapping);
  EXPECT_EQ(log.Channel("calibration.gyro_gain", "test").row(0), Eigen::RowVector3d(2, 2, 2));
  EXPECT_EQ(log.Channel("sensors.accelerometer", "test"), shipped.Channel("sensors.accelerometer", "test"));
  const Eigen::MatrixXd& flow = log.Channel("sensors.optical_flow", "test");
  EXPECT_EQ(flow.col(0), shipped.Channel("sensors.optical_flow", "test").col(0));
  EXPECT_EQ(flow.col(1), -0.5 * shipped.Channel("sensors.optical_flow", "test").col(1));  // exact: a power of 2
}

// docs/hardware.md's "Every key of a mapping file" is generated from VisitLogMapping and
// VisitLogChannel (LogMappingReference): every channel is in it with its width and units, and
// the committed file matches (MAMBOSIM_WRITE_DOCS=1 build/release/tests/test_log rewrites it).
TEST(MappingDocs, TheReferenceListsEveryChannelAndKey) {
  const std::string doc = LogMappingReference();
  for (const LogChannelSpec& s : LogChannelSpecs())
    EXPECT_NE(doc.find(std::string("| `") + s.name + "` | section | "), std::string::npos) << s.name;
  for (const char* key : {"signal", "signals", "columns", "value", "scale", "unit"})
    EXPECT_NE(doc.find(std::string("| `") + key + "` | "), std::string::npos) << key;
  EXPECT_NE(doc.find("| `rate` | number | required | &gt; 0 | Hz |"), std::string::npos) << doc;
  EXPECT_NE(doc.find("| `time` | section | required | | | 1 column (s, ms): sample time stamps |"), std::string::npos) << doc;
  EXPECT_NE(doc.find("| `sensors.gyro` | section | optional | | | 3 columns (rad/s, deg/s): raw angular rate in B (FRD) |"),
            std::string::npos)
      << doc;
  EXPECT_NE(doc.find("| `columns` | list of integers |  | [0, 1048576] |"), std::string::npos) << doc;
  // Rows under a channel are in the channel table only.
  EXPECT_EQ(doc.find("`sensors.gyro.signal`"), std::string::npos);
}

TEST(MappingDocs, TheCommittedFileMatchesTheDeclarations) {
  testing::ExpectGeneratedPart(SourcePath("docs/hardware.md"), "<!-- Generated from the mapping file's visit functions",
                               LogMappingReference(), "test_log");
}

TEST_F(FlightLogErrors, CsvLogs) {
  const std::string mapping = WriteText("m.yaml",
                                        "rate: 100\ntime: {signal: t, unit: ms}\n"
                                        "commands:\n  motors: {signal: cmd, unit: command, scale: [1, -1, 1, -1]}\n");
  const FlightLog log = LoadFlightLog(WriteText("a.csv", "t,cmd[0],cmd[1],cmd[2],cmd[3]\n0,1,-2,3,-4\n10,5,-6,7,-8\n"), mapping);
  ASSERT_EQ(log.size(), 2);
  EXPECT_DOUBLE_EQ(log.t[1], 0.01);
  EXPECT_EQ(log.Channel("commands.motors", "test").row(1), Eigen::RowVector4d(5, 6, 7, 8));
  EXPECT_NE(ErrorOf([&] { LoadFlightLog(WriteText("b.csv", "t,cmd[0],cmd[1],cmd[2],cmd[3]\n0,1,2,3\n"), mapping); })
                .find("b.csv:2: 4 cells where the header has 5"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { LoadFlightLog(WriteText("c.csv", "t,cmd[0],cmd[1],cmd[2],cmd[3]\n0,1,x,3,4\n10,1,2,3,4\n"), mapping); })
                .find("c.csv:2: cell 'x' (column 3) is not a number"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { LoadFlightLog(WriteText("d.csv", "t,cmd[0],cmd[1],cmd[2],cmd[3]\n0,1,2,3,nan\n10,1,2,3,4\n"), mapping); })
                .find("cmd: nan at sample 0 (column 3"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { LoadFlightLog(WriteText("e.csv", "t,cmd\n0,1\n10,1\n"), mapping); })
                .find("signal 'cmd' has 1 column(s), no column 1"),
            std::string::npos);
}

// mambosim's estimator on the flight's own sensors against the onboard estimate
// (docs/hardware.md). The attitude is the same complementary filter (gyro integration, the 0.2 %
// accelerometer gate open on under 1 % of samples) and agrees to < 0.001 rad RMS; the velocity is
// the flow through both filters (0.017 m/s; the flow corrects the horizontal velocity only, as the
// flight software's separate filters do); x, y are integrated velocity in both (their take-off
// offsets taken out: 0.021 and 0.009 m) and z the sonar through different altitude filters. Bounds
// are about twice the measured values (x, y: twice the larger): a wrong calibration (the gyro bias of 0.035 rad/s left in)
// drifts the attitude by 0.5 rad over the flight, a wrong flow conversion gives 0.1 m/s.
TEST(Replay, MambosimsEstimatorFollowsTheOnboardOne) {
  const FlightLog log = LoadFlightLog(kLog, kMapping);
  const ScenarioConfig c = testing::LoadShipped("rolling_spider_flight");
  const ReplayResult r = ReplayEstimator(log, c.sim.sensing.estimator, c.sim.sensing.suite);
  EXPECT_NEAR(r.t[r.compare_from], 1.495, 1e-9);  // 0.5 s after the take-off phase
  EXPECT_LT(r.Signal("roll").rmse, 0.0015);
  EXPECT_LT(r.Signal("pitch").rmse, 0.0015);
  EXPECT_LT(r.Signal("yaw").rmse, 0.0005);
  EXPECT_LT(r.Signal("vx").rmse, 0.05);
  EXPECT_LT(r.Signal("vy").rmse, 0.05);
  EXPECT_LT(r.Signal("x").rmse, 0.04);
  EXPECT_LT(r.Signal("y").rmse, 0.03);
  EXPECT_LT(r.Signal("z").rmse, 0.2);
  EXPECT_LT(r.Signal("vz").rmse, 0.5);
  EXPECT_LT(r.gate_open_fraction, 0.02);  // the vibration keeps the gate shut
  // Without the calibration the gyro bias is integrated: the attitude drifts away.
  FlightLog uncalibrated = log;
  uncalibrated.channels["calibration.gyro"].setZero();
  EXPECT_GT(ReplayEstimator(uncalibrated, c.sim.sensing.estimator, c.sim.sensing.suite).Signal("roll").max_abs, 0.1);
}

// The hover vibration of the log (one window, 2.49–6.5 s: 4 s after the first set point settles)
// and the fitted model's: σ in the 40–100 Hz band within 10 % per axis over a 60 s simulated hover
// (the estimate of a narrow band's variance from 60 s has ~5 % 1σ), the centre within 5 Hz.
TEST(Vibration, TheFittedModelReproducesTheHoverBand) {
  const FlightLog log = LoadFlightLog(kLog, kMapping);
  const std::vector<TimeWindow> hover = HoverWindows(log);
  ASSERT_EQ(hover.size(), 1u);
  EXPECT_NEAR(hover[0].start, 2.49, 1e-9);
  EXPECT_NEAR(hover[0].end, 6.505, 1e-9);
  const ScenarioConfig c = testing::LoadShipped("rolling_spider_flight");
  const VibrationStats measured = LogVibration(log, hover, c.vehicle.command_to_speed_sq);
  EXPECT_NEAR(measured.accel[2].sigma, 2.24, 0.1);  // m/s², ~170 times the at-rest 1σ
  EXPECT_NEAR(measured.accel[2].centre, 72.5, 3.0);
  EXPECT_NEAR(measured.rotor_speed, 1896.0, 5.0);
  SensorSuiteParams sensors = c.sim.sensing.suite;
  sensors.accelerometer.vibration = FitVibration(measured.accel, measured.rotor_speed, log.rate);
  sensors.gyro.vibration = FitVibration(measured.gyro, measured.rotor_speed, log.rate);
  const VibrationStats sim = SimulatedHoverVibration(sensors, c.sim.ts, c.vehicle.gravity, 60.0, measured.rotor_speed);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(sim.accel[a].sigma / measured.accel[a].sigma, 1.0, 0.1) << a;
    EXPECT_NEAR(sim.gyro[a].sigma / measured.gyro[a].sigma, 1.0, 0.1) << a;
    EXPECT_NEAR(sim.accel[a].centre, measured.accel[a].centre, 5.0) << a;
  }
  // The shipped estimator file carries this fit (configs/estimators/rolling_spider.yaml).
  EXPECT_NEAR(c.sim.sensing.suite.accelerometer.vibration.sigma.z(), sensors.accelerometer.vibration.sigma.z(), 1e-3);
  // Vibration grows with ω²: at half the rotor speed a quarter of the σ.
  const VibrationStats slow = SimulatedHoverVibration(sensors, c.sim.ts, c.vehicle.gravity, 60.0, 0.5 * measured.rotor_speed);
  EXPECT_NEAR(slow.accel[2].sigma / sim.accel[2].sigma, 0.25, 0.03);
}

// hardware_like's sensors (configs/estimators/simulink.yaml, docs/hardware.md §7) carry the log's
// hover vibration: simulated in a still hover at the log's rotor speed they give the log's σ in the
// 40–100 Hz band within 10 % per axis (the 60 s estimate's ~5 % 1σ, as above) and its centre
// within 5 Hz. A sensor at rest (the shipped values before, 0.018 m/s² and 7e-4 rad/s per sample)
// is 40–120× below.
TEST(Vibration, HardwareLikeSensorsCarryTheLogsHoverBand) {
  const FlightLog log = LoadFlightLog(kLog, kMapping);
  const std::vector<TimeWindow> hover = HoverWindows(log);
  const ScenarioConfig rs = testing::LoadShipped("rolling_spider_flight");
  const VibrationStats measured = LogVibration(log, hover, rs.vehicle.command_to_speed_sq);
  for (const char* scenario : {"hardware_like", "hardware_like_indoor", "hardware_like_takeoff"}) {
    const ScenarioConfig c = testing::LoadShipped(scenario);
    ASSERT_TRUE(c.sim.sensing.suite.accelerometer.vibration.enabled()) << scenario;
    const VibrationStats sim =
        SimulatedHoverVibration(c.sim.sensing.suite, c.sim.ts, c.vehicle.gravity, 60.0, measured.rotor_speed);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(sim.accel[a].sigma / measured.accel[a].sigma, 1.0, 0.1) << scenario << " " << a;
      EXPECT_NEAR(sim.gyro[a].sigma / measured.gyro[a].sigma, 1.0, 0.1) << scenario << " " << a;
      EXPECT_NEAR(sim.accel[a].centre, measured.accel[a].centre, 5.0) << scenario << " " << a;
    }
  }
}

// What the log's calibration left: the calibrated hover specific force has a mean of
// (−0.192, −0.032) m/s² in x, y (its eight 0.5 s blocks scatter by ±0.03 in x), a residual bias
// and not motion: the onboard velocity changes by 0.22 m/s over the 4 s window (0.055 m/s²), and
// the onboard pitch sits 0.022 rad nose-down, which a level calibration on a floor pitched 1.1° up
// predicts (the estimate starts level on it). As a floor tilt at calibration: roll −0.19°, pitch
// 1.12°; hardware_like's calibration carries that tilt (to its two printed decimals) and the
// suite's residual bias then is the log's mean.
TEST(Calibration, TheLogsHoverResidualIsAFloorTiltHardwareLikeCarries) {
  const FlightLog log = LoadFlightLog(kLog, kMapping);
  const CalibrationResidual r = HoverCalibrationResidual(log, HoverWindows(log), 9.81);
  EXPECT_NEAR(r.hover_mean.x(), -0.192, 0.005);
  EXPECT_NEAR(r.hover_mean.y(), -0.032, 0.005);
  EXPECT_NEAR(r.floor_tilt.y() * 180.0 / M_PI, 1.12, 0.01);
  EXPECT_NEAR(r.floor_tilt.x() * 180.0 / M_PI, -0.19, 0.01);
  for (const char* scenario : {"hardware_like", "hardware_like_indoor", "hardware_like_takeoff"}) {
    const ScenarioConfig c = testing::LoadShipped(scenario);
    SensorSuiteParams p = c.sim.sensing.suite;
    ASSERT_TRUE(p.calibration.enabled) << scenario;
    EXPECT_NEAR(p.calibration.floor_tilt.x(), r.floor_tilt.x(), 0.005 * M_PI / 180.0) << scenario;
    EXPECT_NEAR(p.calibration.floor_tilt.y(), r.floor_tilt.y(), 0.005 * M_PI / 180.0) << scenario;
    // Without the calibration's own noise, the suite's residual accelerometer bias is the log's mean.
    p.accelerometer.noise_density = 0.0;
    const SensorSuite suite(p, c.sim.ts, c.vehicle.gravity, 0.0);
    EXPECT_NEAR(suite.accel_bias().x(), r.hover_mean.x(), 0.002) << scenario;
    EXPECT_NEAR(suite.accel_bias().y(), r.hover_mean.y(), 0.002) << scenario;
  }
}

// The start-up calibration leaves only what it cannot see: the turn-on bias is gone, the floor's
// tilt stays as an accelerometer bias g·(sin θ, −sin φ cos θ, ...) − level, the mean of its own
// noise as 1σ N √rate/√n.
TEST(Calibration, LeavesTheFloorTiltAndItsOwnNoise) {
  SensorSuiteParams p;
  p.accelerometer.bias = Vector3d(0.3, -0.2, 0.25);  // turn-on, removed
  p.gyro.bias = Vector3d(0.03, -0.01, 0.02);
  p.calibration.enabled = true;
  p.calibration.samples = 400;
  p.calibration.floor_tilt = Vector2d(0.01, -0.02);  // rad
  SensorSuite suite(p, 0.005, 9.81, 0.0);
  const Vector3d tilted = SpecificForce(QuaternionFromEulerZyx(0.01, -0.02, 0.0), Vector3d::Zero(), 9.81);
  EXPECT_TRUE(suite.accel_bias().isApprox(Vector3d(0, 0, -9.81) - tilted, 1e-12));
  EXPECT_TRUE(suite.gyro_bias().isZero(0.0));  // noise-free sensors: nothing else is left
  p.gyro.noise_density = 5e-5;
  double sum2 = 0.0;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    p.seed = seed;
    sum2 += SensorSuite(p, 0.005, 9.81, 0.0).gyro_bias().squaredNorm() / 3.0;
  }
  EXPECT_NEAR(std::sqrt(sum2 / 400.0), 5e-5 * std::sqrt(200.0 / 400.0), 0.1 * 5e-5 * std::sqrt(0.5));
}

}  // namespace
}  // namespace mambosim
