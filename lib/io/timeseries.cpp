#include "io/timeseries.h"

#include <cassert>
#include <cstring>
#include <stdexcept>

#include "io/number_format.h"
#include "math/check.h"
#include "math/so3.h"

namespace mambosim {

const std::vector<std::string>& TimeseriesColumns() {
  static const std::vector<std::string> kColumns = {
      "t", "x", "y", "z", "vx", "vy", "vz", "qw", "qx", "qy", "qz", "p", "q", "r",
      "roll", "pitch", "yaw", "w1", "w2", "w3", "w4", "cmd1", "cmd2", "cmd3", "cmd4",
      "ref_x", "ref_y", "ref_z", "ref_vx", "ref_vy", "ref_vz", "ref_ax", "ref_ay", "ref_az", "ref_yaw",
      "thrust_cmd", "tau_x", "tau_y", "tau_z", "ex", "ey", "ez"};
  return kColumns;
}

namespace {

// 64 KiB chunks: `mambosim run`, which streams while flying, took 0.6 ms longer with 256 KiB and
// 3 ms longer with 1 MiB (the buffer's fresh pages), though fewer writes saved ~0.3 ms in `bench`.
constexpr std::size_t kChunk = 64 * 1024;
constexpr std::size_t kColumnCount = 42;
constexpr std::size_t kMaxRow = 25 * kColumnCount + kFormatShortestBufferSize;  // FormatShortestList's bound

// A row's numbers in column order, written in one FormatShortestList call (shortest round-trip
// form, comma-separated).
class Row {
 public:
  Row& operator<<(double v) {
    assert(n_ < kColumnCount);
    values_[n_++] = v;
    return *this;
  }
  Row& operator<<(const Vector3d& v) { return *this << v.x() << v.y() << v.z(); }
  Row& operator<<(const Vector4d& v) { return *this << v[0] << v[1] << v[2] << v[3]; }
  /// Writes the row and its newline at out (kMaxRow bytes); returns one past the newline.
  char* WriteTo(char* out) const {
    char* end = FormatShortestList(out, values_, n_, ',');
    *end++ = '\n';
    return end;
  }

 private:
  double values_[kColumnCount];
  std::size_t n_ = 0;
};

}  // namespace

TimeseriesFormatter::TimeseriesFormatter(int decimation, Sink sink)
    : decimation_(decimation), sink_(std::move(sink)), buf_(kChunk + kMaxRow) {
  if (decimation_ < 1) throw std::invalid_argument("timeseries decimation must be at least 1");
  MAMBOSIM_CHECK(TimeseriesColumns().size() == kColumnCount, "Row holds one value per column");
  std::string header;
  for (const std::string& c : TimeseriesColumns()) header += (header.empty() ? "" : ",") + c;
  header += '\n';
  std::memcpy(buf_.data(), header.data(), header.size());
  used_ = header.size();
}

void TimeseriesFormatter::Add(const Sample& s) {
  if (added_++ % decimation_ == 0) {
    WriteRow(s);
    last_pending_ = false;
  } else {
    last_ = s;
    last_pending_ = true;
  }
}

void TimeseriesFormatter::Finish() {
  if (last_pending_) WriteRow(last_);
  last_pending_ = false;
  Flush();
}

void TimeseriesFormatter::WriteRow(const Sample& s) {
  const State& x = s.x;
  // Column order: TimeseriesColumns().
  Row row;
  row << s.t << x.p_I << x.v_I << x.q_IB.w() << x.q_IB.x() << x.q_IB.y() << x.q_IB.z() << x.w_B
      << EulerZyxFromQuaternion(x.q_IB) << x.rotor_speed << s.u.motor_cmd << s.ref.p_I << s.ref.v_I
      << s.ref.a_I << s.ref.yaw << s.u.thrust << s.u.tau_B << Vector3d(x.p_I - s.ref.p_I);
  used_ = static_cast<std::size_t>(row.WriteTo(buf_.data() + used_) - buf_.data());
  if (used_ >= kChunk) Flush();
}

void TimeseriesFormatter::Flush() {
  if (used_ > 0) sink_(buf_.data(), used_);
  used_ = 0;
}

std::string TimeseriesCsv(const std::vector<Sample>& log, int decimation) {
  std::string all;
  // About 20 chars per number: one allocation instead of a doubling series (each a fresh mapping
  // whose page faults cost more than the formatting).
  if (decimation >= 1) all.reserve((log.size() / static_cast<std::size_t>(decimation) + 2) * kColumnCount * 20);
  TimeseriesFormatter f(decimation, [&all](const char* data, std::size_t size) { all.append(data, size); });
  for (const Sample& s : log) f.Add(s);
  f.Finish();
  return all;
}

TimeseriesCsvWriter::TimeseriesCsvWriter(std::string path, int decimation)
    : file_(std::move(path)),
      formatter_(decimation, [this](const char* data, std::size_t size) { file_.Write(data, size); }) {}

void TimeseriesCsvWriter::Commit() {
  formatter_.Finish();
  file_.Commit();
}

void WriteTimeseriesCsv(const std::string& path, const std::vector<Sample>& log, int decimation) {
  TimeseriesCsvWriter w(path, decimation);
  for (const Sample& s : log) w.Add(s);
  w.Commit();
}

}  // namespace mambosim
