// Fuzz target: the flight-log readers (lib/mambosim/log): MAT v5 through libmatio and the
// structure-with-time walker, CSV, and the mapping file that turns signals into channels
// (LoadFlightLog).
//
// Contract (docs/hardware.md, log/flight_log.h): whatever the log and mapping files hold, the
// reader returns the whole log or throws a ConfigError naming the file; never another exception,
// a crash or undefined behaviour. Property of a log read: time is finite and strictly increasing,
// and every channel has one finite row per time stamp.
//
// Input: the log file (a MAT file when it starts with "MATLAB", else CSV), then optionally a line
// "==> mapping.yaml <==" and a mapping file (no such line: configs/logs/rolling_spider.yaml, or
// for a CSV log the small mapping below, so both readers reach LoadFlightLog's checks).

#include <cmath>
#include <string>

#include "fuzz_support.h"
#include <mambosim/log/flight_log.h>
#include <mambosim/log/signals.h>

namespace {

// Maps a CSV log with the columns t, ax, ay, az, gx, gy, gz, m[0..3] (fuzz/inputs/log/*.csv).
constexpr const char* kCsvMapping =
    "name: fuzz\n"
    "rate: 200\n"
    "time: {signal: t, unit: s}\n"
    "sensors:\n"
    "  accelerometer: {signals: [ax, ay, az], unit: m/s^2}\n"
    "  gyro: {signals: [gx, gy, gz], unit: rad/s}\n"
    "commands:\n"
    "  motors: {signal: m, columns: [0, 1, 2, 3], scale: [1, -1, 1, -1], unit: command}\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mambosim;
  static const fuzz::Sandbox box;
  static const std::string kSeparator = "\n==> mapping.yaml <==\n";
  const std::string text = fuzz::Text(data, size);
  const std::size_t cut = text.find(kSeparator);
  const std::string log_text = text.substr(0, cut);
  const bool mat = log_text.rfind("MATLAB", 0) == 0;
  const std::string log = box.Write(mat ? "log.mat" : "log.csv", log_text);
  std::string mapping;
  if (cut != std::string::npos) mapping = box.Write("mapping.yaml", text.substr(cut + kSeparator.size()));
  else if (mat) mapping = (box.root() / "configs" / "logs" / "rolling_spider.yaml").string();
  else mapping = box.Write("mapping.yaml", kCsvMapping);

  // The raw signals alone: every signal a matrix with a name.
  if (const auto table = fuzz::Accepted("ReadLogSignals", [&] { return ReadLogSignals(log); }))
    for (const LogSignal& s : table->signals)
      if (s.name.empty()) fuzz::Finding("ReadLogSignals returned a signal without a name");

  const auto flight = fuzz::Accepted("LoadFlightLog", [&] { return LoadFlightLog(log, mapping); });
  if (!flight) return 0;
  const Eigen::Index n = flight->size();
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!std::isfinite(flight->t[i])) fuzz::Finding("LoadFlightLog returned a non-finite time");
    if (i > 0 && !(flight->t[i] > flight->t[i - 1])) fuzz::Finding("LoadFlightLog returned time not increasing");
  }
  for (const auto& [name, m] : flight->channels) {
    if (m.rows() != n) fuzz::Finding("channel " + name + " has not one row per time stamp");
    if (!m.allFinite()) fuzz::Finding("channel " + name + " holds a non-finite value");
  }
  return 0;
}
