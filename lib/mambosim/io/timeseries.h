#pragma once
/// The time series' file formats (docs/design.md §8): a table of named double columns written row
/// by row as CSV or .npy, streamed while the run is flown. What the columns are is the engine's
/// (sim/timeseries.h); this module knows only names and numbers.

#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace mambosim {

/// The file formats of the time series (output.format).
enum class TimeseriesFormat {
  kCsv,  // timeseries.csv: shortest round-trip decimal text
  kNpy,  // timeseries.npy: NumPy format 1.0, a 1-D structured array, one '<f8' field per column
};

/// One file format: everything the writers need to know of it.
struct TimeseriesFormatDef {
  TimeseriesFormat format;
  const char* name;       // its output.format value
  const char* file_name;  // in a run directory
  /// The file's header for these columns and `rows` rows (the same length whatever `rows`).
  std::string (*header)(const std::vector<std::string>& columns, long rows);
  /// Writes one row of `n` values at `out` (25 n + kFormatShortestBufferSize bytes); returns one past it.
  char* (*write_row)(char* out, const double* values, std::size_t n);
  bool header_counts_rows;  // the header holds the row count: rewritten in place once finished
};

/// Every format, in the order output.format lists them.
const std::vector<TimeseriesFormatDef>& TimeseriesFormats();
/// The definition of `format`.
const TimeseriesFormatDef& FormatDef(TimeseriesFormat format);
/// output.format's values: name → format, in table order.
std::vector<std::pair<const char*, TimeseriesFormat>> TimeseriesFormatNames();
/// The time series' file name for a format: "timeseries.csv" or "timeseries.npy".
inline const char* TimeseriesFileName(TimeseriesFormat format) { return FormatDef(format).file_name; }

/// Formats rows as they come: the header first, then each row. Bytes go to `sink` in chunks of
/// about 64 KiB, the rest at Finish(). A format whose header counts rows writes a count of 0
/// first: once finished, Header() is the header to put in its place (the same length).
class TableFormatter {
 public:
  using Sink = std::function<void(const char* data, std::size_t size)>;
  TableFormatter(Sink sink, TimeseriesFormat format, std::vector<std::string> columns);
  /// Takes the next row: columns().size() values.
  void AddRow(const double* values);
  /// Hands over what is buffered.
  void Finish();
  /// The file's header for the rows written so far.
  std::string Header() const { return def_->header(columns_, rows_); }
  const std::vector<std::string>& columns() const { return columns_; }
  const TimeseriesFormatDef& format() const { return *def_; }

 private:
  void Flush();

  Sink sink_;
  const TimeseriesFormatDef* def_;
  std::vector<std::string> columns_;
  std::size_t max_row_;
  std::vector<char> buf_;
  std::size_t used_ = 0;
  long rows_ = 0;
};

}  // namespace mambosim
