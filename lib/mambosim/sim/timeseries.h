#pragma once
/// The time series' columns (docs/design.md §8, docs/timeseries-columns.md): one table of fields —
/// names, unit, meaning, the group that switches it on, and how its values are read from a Sample —
/// from which the CSV and .npy headers and rows, the Python reader's column list and
/// docs/timeseries-columns.md are all made. A new column is one row here.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <mambosim/io/atomic_file.h>
#include <mambosim/io/timeseries.h>
#include <mambosim/sim/sample.h>

namespace mambosim {

/// Which switched-on effect a column belongs to (nominal runs write kBase only).
enum class ColumnGroup {
  kBase,        // always
  kWind,        // a `wind` section is configured
  kEstimation,  // an estimator is in the loop (estimator.type ≠ truth)
};

/// The optional groups a run writes, in the table's order after the base columns.
struct ColumnGroups {
  bool wind = false;        // wind_x, wind_y, wind_z: the wind in I
  bool estimation = false;  // est_* and the sensor readings
  bool Has(ColumnGroup g) const {
    return g == ColumnGroup::kBase || (g == ColumnGroup::kWind && wind) || (g == ColumnGroup::kEstimation && estimation);
  }
};

/// One field of the time series: `width` adjacent columns read together from a Sample.
struct TimeseriesField {
  std::array<const char*, 4> names;  // the columns, in order (the first `width`)
  int width;
  const char* unit;                  // SI, or "" (a flag, a quaternion component)
  const char* meaning;               // one line, for docs/timeseries-columns.md
  ColumnGroup group;
  void (*extract)(const Sample& s, double* out);  // writes `width` values
};

/// Every field, in column order (each group's fields together, base first).
const std::vector<TimeseriesField>& TimeseriesFields();

/// The header, in column order, for the groups switched on.
std::vector<std::string> TimeseriesColumns(const ColumnGroups& groups = {});

/// docs/timeseries-columns.md's column reference, generated from the table (a test holds the file to it).
std::string TimeseriesColumnsMarkdown();

/// Formats samples as they come: the header, then every `decimation`-th sample and always the
/// last one (the end of the run, or what ended it). Bytes go to `sink` as TableFormatter hands
/// them over; once Finished, Header() is the header to put in place of the first (.npy).
class TimeseriesFormatter {
 public:
  using Sink = TableFormatter::Sink;
  TimeseriesFormatter(int decimation, Sink sink, TimeseriesFormat format = TimeseriesFormat::kCsv,
                      const ColumnGroups& groups = {});
  /// Takes the next sample (time order).
  void Add(const Sample& s);
  /// Writes the last sample if decimation skipped it and hands over what is buffered.
  void Finish();
  /// The file's header for the rows written so far.
  std::string Header() const { return table_.Header(); }

 private:
  void WriteRow(const Sample& s);

  int decimation_;
  std::vector<const TimeseriesField*> fields_;  // those of the groups switched on
  std::vector<double> row_;
  TableFormatter table_;
  long added_ = 0;
  bool last_pending_ = false;  // the latest sample was skipped by decimation
  Sample last_;
};

/// The whole file of a log (CSV text, or the bytes of the .npy file).
std::string TimeseriesCsv(const std::vector<Sample>& log, int decimation,
                          TimeseriesFormat format = TimeseriesFormat::kCsv, const ColumnGroups& groups = {});

/// Streams the time series to `path` while a run is flown, atomically (TableFileWriter).
class TimeseriesCsvWriter {
 public:
  TimeseriesCsvWriter(std::string path, int decimation, TimeseriesFormat format = TimeseriesFormat::kCsv,
                      const ColumnGroups& groups = {});
  TimeseriesCsvWriter(const TimeseriesCsvWriter&) = delete;
  TimeseriesCsvWriter& operator=(const TimeseriesCsvWriter&) = delete;
  void Add(const Sample& s) { formatter_.Add(s); }
  /// Finishes the file and moves it into place.
  void Commit();

 private:
  AtomicFile file_;  // before formatter_, whose sink writes to it
  TimeseriesFormat format_;
  TimeseriesFormatter formatter_;
};

/// The time series of a log streamed to `path` (atomically).
void WriteTimeseriesCsv(const std::string& path, const std::vector<Sample>& log, int decimation,
                        TimeseriesFormat format = TimeseriesFormat::kCsv, const ColumnGroups& groups = {});

}  // namespace mambosim
