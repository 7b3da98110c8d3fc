#include <mambosim/io/timeseries.h>

#include <cstring>

#include <mambosim/io/number_format.h>
#include <mambosim/math/check.h>

namespace mambosim {

namespace {

// 64 KiB chunks: larger ones cost a streaming run more in fresh pages than their fewer writes
// save (docs/design.md §14).
constexpr std::size_t kChunk = 64 * 1024;

std::string CsvHeader(const std::vector<std::string>& columns, long /*rows*/) {
  std::string header;
  for (const std::string& c : columns) header += (header.empty() ? "" : ",") + c;
  return header + '\n';
}

// Shortest round-trip form, comma-separated, one FormatShortestList call.
char* CsvRow(char* out, const double* values, std::size_t n) {
  char* end = FormatShortestList(out, values, n, ',');
  *end++ = '\n';
  return end;
}

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, ".npy records are written as '<f8' from memory");

// The .npy header (NumPy format 1.0: magic, version, header length, a Python dict literal padded
// with spaces to a multiple of 64 bytes, NEP 1). Its length does not depend on `rows` (room for
// 20 digits), so the header written first can be replaced in place once the rows are counted.
std::string NpyHeader(const std::vector<std::string>& columns, long rows) {
  std::string dict = "{'descr': [";
  for (const std::string& c : columns) dict += "('" + c + "', '<f8'), ";
  dict += "], 'fortran_order': False, 'shape': (";
  const std::size_t fixed = dict.size() + std::string(",), }").size();
  dict += std::to_string(rows) + ",), }";
  constexpr std::size_t kPrefix = 10;  // "\x93NUMPY", version 1.0, uint16 header length
  const std::size_t total = (kPrefix + fixed + 20 + 1 + 63) / 64 * 64;
  const std::size_t header_len = total - kPrefix;
  dict.append(header_len - 1 - dict.size(), ' ');
  dict += '\n';
  std::string out = "\x93NUMPY";
  out += '\x01';
  out += '\x00';
  out += static_cast<char>(header_len & 0xff);
  out += static_cast<char>(header_len >> 8);
  return out + dict;
}

// One .npy record: n little-endian IEEE doubles.
char* NpyRow(char* out, const double* values, std::size_t n) {
  std::memcpy(out, values, n * sizeof(double));
  return out + n * sizeof(double);
}

}  // namespace

const std::vector<TimeseriesFormatDef>& TimeseriesFormats() {
  static const std::vector<TimeseriesFormatDef> formats = {
      {TimeseriesFormat::kCsv, "csv", "timeseries.csv", CsvHeader, CsvRow, false},
      {TimeseriesFormat::kNpy, "npy", "timeseries.npy", NpyHeader, NpyRow, true},
  };
  return formats;
}

const TimeseriesFormatDef& FormatDef(TimeseriesFormat format) {
  for (const TimeseriesFormatDef& d : TimeseriesFormats())
    if (d.format == format) return d;
  MAMBOSIM_CHECK(false, "FormatDef: a TimeseriesFormat without a row in TimeseriesFormats()");
  return TimeseriesFormats().front();
}

std::vector<std::pair<const char*, TimeseriesFormat>> TimeseriesFormatNames() {
  std::vector<std::pair<const char*, TimeseriesFormat>> names;
  for (const TimeseriesFormatDef& d : TimeseriesFormats()) names.emplace_back(d.name, d.format);
  return names;
}

TableFormatter::TableFormatter(Sink sink, TimeseriesFormat format, std::vector<std::string> columns)
    : sink_(std::move(sink)),
      def_(&FormatDef(format)),
      columns_(std::move(columns)),
      max_row_(25 * columns_.size() + kFormatShortestBufferSize),  // FormatShortestList's bound
      buf_(kChunk + max_row_) {
  const std::string header = Header();
  if (header.size() > buf_.size()) buf_.resize(header.size());
  std::memcpy(buf_.data(), header.data(), header.size());
  used_ = header.size();
}

void TableFormatter::AddRow(const double* values) {
  if (used_ + max_row_ > buf_.size()) Flush();
  char* end = def_->write_row(buf_.data() + used_, values, columns_.size());
  used_ = static_cast<std::size_t>(end - buf_.data());
  ++rows_;
  if (used_ >= kChunk) Flush();
}

void TableFormatter::Finish() { Flush(); }

void TableFormatter::Flush() {
  if (used_ > 0) sink_(buf_.data(), used_);
  used_ = 0;
}

}  // namespace mambosim
