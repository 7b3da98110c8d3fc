#include <algorithm>
#include <mambosim/log/signals.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>

#include <matio.h>

#include <mambosim/io/config_error.h>
#include <mambosim/io/text_file.h>
#include <mambosim/log/mat5_walker.h>

namespace mambosim {

const LogSignal* SignalTable::Find(const std::string& name) const {
  for (const LogSignal& s : signals)
    if (s.name == name) return &s;
  return nullptr;
}

std::string SignalTable::Names() const {
  std::string out;
  for (const LogSignal& s : signals) out += (out.empty() ? "" : ", ") + s.name;
  return out.empty() ? "none" : out;
}

namespace {

[[noreturn]] void Fail(const std::string& file, const std::string& what, int line = 0, const std::string& key = "") {
  throw ConfigError(file, line, key, what);
}

// The MAT header: 116 bytes of text, 8 of subsystem offset, a 2-byte version and the 'IM'/'MI'
// endian mark. Version 0x0100 is MAT v5; 0x0200 is v7.3, an HDF5 file behind the same header.
std::string CheckMatHeader(const std::string& path) {
  std::string bytes = ReadInputFile(path);  // a clear error for a missing or odd file
  if (bytes.size() < 128 || bytes.compare(0, 6, "MATLAB") != 0)
    Fail(path, "not a MAT file (no 'MATLAB ... MAT-file' header)");
  const unsigned char* v = reinterpret_cast<const unsigned char*>(bytes.data()) + 124;
  const bool little = bytes[126] == 'I' && bytes[127] == 'M';
  const unsigned version = little ? (v[0] | (v[1] << 8)) : ((v[0] << 8) | v[1]);
  if (version == 0x0200)
    Fail(path, "a MAT v7.3 (HDF5) file: save it as MAT v5 (MATLAB: save(FILE, '-v7') or '-v6')");
  if (version != 0x0100) Fail(path, "unknown MAT file version 0x" + std::to_string(version));
  return bytes;
}

struct MatCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFree {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using MatPtr = std::unique_ptr<mat_t, MatCloser>;
using VarPtr = std::unique_ptr<matvar_t, VarFree>;

bool IsNumeric(const matvar_t* v) {
  switch (v->class_type) {
    case MAT_C_DOUBLE: case MAT_C_SINGLE: case MAT_C_INT8: case MAT_C_UINT8: case MAT_C_INT16:
    case MAT_C_UINT16: case MAT_C_INT32: case MAT_C_UINT32: case MAT_C_INT64: case MAT_C_UINT64:
      return true;
    default:
      return false;
  }
}

template <class T>
double At(const void* data, std::size_t i) {
  return static_cast<double>(static_cast<const T*>(data)[i]);
}

// A real numeric matrix (column-major in the file) as samples × columns.
Eigen::MatrixXd Numeric(const std::string& path, const std::string& name, const matvar_t* v) {
  if (!IsNumeric(v)) Fail(path, "variable '" + name + "' is not numeric");
  if (v->isComplex) Fail(path, "variable '" + name + "' is complex");
  if (v->rank != 2) Fail(path, "variable '" + name + "' has " + std::to_string(v->rank) + " dimensions (at most 2)");
  const std::size_t rows = v->dims[0], cols = v->dims[1];
  if (rows * cols > 0 && v->data == nullptr) Fail(path, "variable '" + name + "' has no data (unreadable)");
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  for (std::size_t c = 0; c < cols; ++c)
    for (std::size_t r = 0; r < rows; ++r) {
      const std::size_t i = c * rows + r;
      double x = 0.0;
      switch (v->class_type) {
        case MAT_C_DOUBLE: x = At<double>(v->data, i); break;
        case MAT_C_SINGLE: x = At<float>(v->data, i); break;
        case MAT_C_INT8: x = At<std::int8_t>(v->data, i); break;
        case MAT_C_UINT8: x = At<std::uint8_t>(v->data, i); break;
        case MAT_C_INT16: x = At<std::int16_t>(v->data, i); break;
        case MAT_C_UINT16: x = At<std::uint16_t>(v->data, i); break;
        case MAT_C_INT32: x = At<std::int32_t>(v->data, i); break;
        case MAT_C_UINT32: x = At<std::uint32_t>(v->data, i); break;
        case MAT_C_INT64: x = At<std::int64_t>(v->data, i); break;
        case MAT_C_UINT64: x = At<std::uint64_t>(v->data, i); break;
        default: break;
      }
      m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = x;
    }
  // A row vector of samples (1 × n) is stored as n × 1, as a time vector is.
  if (rows == 1 && cols > 1) m.transposeInPlace();
  return m;
}

std::string CharText(const matvar_t* v) {
  if (v == nullptr || v->class_type != MAT_C_CHAR || v->data == nullptr) return "";
  std::size_t n = 1;
  for (int i = 0; i < v->rank; ++i) n *= v->dims[i];
  std::string s;
  if (v->data_type == MAT_T_UINT8 || v->data_type == MAT_T_UTF8 || v->data_type == MAT_T_INT8) {
    s.assign(static_cast<const char*>(v->data), n);
  } else if (v->data_type == MAT_T_UINT16 || v->data_type == MAT_T_UTF16) {
    for (std::size_t i = 0; i < n; ++i) s += static_cast<char>(static_cast<const std::uint16_t*>(v->data)[i] & 0x7f);
  }
  return s;
}

// A cell holding one string (Simulink writes blockName and label as 1 × 1 cells or as strings).
std::string TextOf(matvar_t* v) {
  if (v == nullptr) return "";
  if (v->class_type == MAT_C_CELL) return TextOf(Mat_VarGetCell(v, 0));
  return CharText(v);
}

// Simulink's structure with time: time (n × 1) and signals (1 × k struct array).
bool ReadStructureWithTime(const std::string& path, const std::string& var, matvar_t* s, SignalTable& out) {
  matvar_t* time = Mat_VarGetStructFieldByName(s, "time", 0);
  matvar_t* sigs = Mat_VarGetStructFieldByName(s, "signals", 0);
  if (time == nullptr || sigs == nullptr || sigs->class_type != MAT_C_STRUCT) return false;
  out.signals.push_back({"time", Numeric(path, var + ".time", time)});
  std::size_t k = 1;
  for (int d = 0; d < sigs->rank; ++d) k *= sigs->dims[d];
  for (std::size_t i = 0; i < k; ++i) {
    matvar_t* values = Mat_VarGetStructFieldByName(sigs, "values", i);
    if (values == nullptr) Fail(path, var + ".signals(" + std::to_string(i + 1) + ") has no 'values'");
    std::string name = TextOf(Mat_VarGetStructFieldByName(sigs, "blockName", i));
    const std::size_t slash = name.rfind('/');
    if (slash != std::string::npos) name = name.substr(slash + 1);
    if (name.empty()) {
      name = TextOf(Mat_VarGetStructFieldByName(sigs, "label", i));
      if (name.size() > 2 && name.front() == '<' && name.back() == '>') name = name.substr(1, name.size() - 2);
    }
    if (name.empty()) name = var + ".signals" + std::to_string(i + 1);
    if (out.Find(name) != nullptr) Fail(path, "two signals named '" + name + "' in " + var);
    out.signals.push_back({name, Numeric(path, var + ".signals(" + std::to_string(i + 1) + ").values", values)});
  }
  return true;
}

// A struct (or any struct inside it) that declares fields but holds fewer field pointers than its
// elements need: a damaged file libmatio read without complaint. Its field accessors would read through
// a null or short pointer array, so such a variable is refused before any field is looked at.
bool DamagedStruct(const matvar_t* s, int depth = 0) {
  if (s == nullptr || s->class_type != MAT_C_STRUCT) return false;
  if (depth > 64) return true;
  const std::size_t fields = Mat_VarGetNumberOfFields(const_cast<matvar_t*>(s));
  if (fields == 0) return false;
  if (s->rank < 1 || s->dims == nullptr) return true;
  std::size_t elements = 1;
  for (int d = 0; d < s->rank; ++d)
    if (__builtin_mul_overflow(elements, s->dims[d], &elements)) return true;
  // libmatio's field accessors read element 0 even of an empty array (nmemb == 0), so even an
  // empty struct with fields must hold that row of pointers.
  elements = std::max<std::size_t>(elements, 1);
  std::size_t pointers = 0;
  if (__builtin_mul_overflow(fields, elements, &pointers)) return true;
  if (s->data == nullptr || s->nbytes / sizeof(matvar_t*) < pointers) return true;
  const auto* const* children = static_cast<const matvar_t* const*>(s->data);
  for (std::size_t i = 0; i < pointers; ++i)
    if (DamagedStruct(children[i], depth + 1)) return true;
  return false;
}

// libmatio read a struct array of `s` with no fields although it has elements: the fields it lost
// (see log/mat5_walker.h), to be read again with the walker.
bool LostFields(matvar_t* s) {
  for (unsigned f = 0; f < Mat_VarGetNumberOfFields(s); ++f) {
    matvar_t* field = Mat_VarGetStructFieldByIndex(s, f, 0);
    if (field && field->class_type == MAT_C_STRUCT && Mat_VarGetNumberOfFields(field) == 0 && field->rank >= 1 && field->dims[0] > 0)
      return true;
  }
  return false;
}

Eigen::MatrixXd FromWalker(const std::string& path, const std::string& name, const mat5::Array& a) {
  if (a.array_class < 6 || a.array_class > 15) Fail(path, "variable '" + name + "' is not numeric");
  if (a.dims.size() != 2) Fail(path, "variable '" + name + "' has " + std::to_string(a.dims.size()) + " dimensions (at most 2)");
  Eigen::MatrixXd m = Eigen::Map<const Eigen::MatrixXd>(a.real.data(), static_cast<Eigen::Index>(a.dims[0]),
                                                        static_cast<Eigen::Index>(a.dims[1]));
  if (m.rows() == 1 && m.cols() > 1) m.transposeInPlace();
  return m;
}

std::string WalkerText(const mat5::Array* a) {
  if (a == nullptr) return "";
  if (a->array_class == 1) return a->children.empty() ? "" : WalkerText(&a->children[0]);
  return a->text;
}

bool WalkStructureWithTime(const std::string& path, const std::string& var, const mat5::Array& s, SignalTable& out) {
  const mat5::Array* time = s.Field("time");
  const mat5::Array* sigs = s.Field("signals");
  if (time == nullptr || sigs == nullptr || sigs->array_class != 2) return false;
  out.signals.push_back({"time", FromWalker(path, var + ".time", *time)});
  for (std::size_t i = 0; i < sigs->Elements(); ++i) {
    const mat5::Array* values = sigs->Field("values", i);
    if (values == nullptr) Fail(path, var + ".signals(" + std::to_string(i + 1) + ") has no 'values'");
    std::string name = WalkerText(sigs->Field("blockName", i));
    const std::size_t slash = name.rfind('/');
    if (slash != std::string::npos) name = name.substr(slash + 1);
    if (name.empty()) {
      name = WalkerText(sigs->Field("label", i));
      if (name.size() > 2 && name.front() == '<' && name.back() == '>') name = name.substr(1, name.size() - 2);
    }
    if (name.empty()) name = var + ".signals" + std::to_string(i + 1);
    if (out.Find(name) != nullptr) Fail(path, "two signals named '" + name + "' in " + var);
    out.signals.push_back({name, FromWalker(path, var + ".signals(" + std::to_string(i + 1) + ").values", *values)});
  }
  return true;
}

}  // namespace

SignalTable ReadMatLog(const std::string& path) {
  const std::string bytes = CheckMatHeader(path);
  // The whole file is checked before libmatio reads any of it: libmatio allocates what the file
  // declares, and stops at what it cannot read without saying so (mat5_walker.h).
  std::vector<mat5::Variable> variables;
  try {
    variables = mat5::ListVariables(bytes);
  } catch (const std::runtime_error& e) {
    Fail(path, e.what());
  }
  for (std::size_t i = 0; i < variables.size(); ++i) {
    const mat5::Variable& v = variables[i];
    if (v.subsystem) continue;
    if (v.name.empty()) Fail(path, "the variable at byte " + std::to_string(v.offset) + " has no name");
    for (std::size_t j = 0; j < i; ++j)
      if (variables[j].name == v.name) Fail(path, "two variables named '" + v.name + "'");
  }
  MatPtr mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) Fail(path, "libmatio cannot open it as a MAT file");
  {
    std::size_t listed = 0;
    for (VarPtr info(Mat_VarReadNextInfo(mat.get())); info && listed < variables.size(); info.reset(Mat_VarReadNextInfo(mat.get()))) {
      if (variables[listed].name != (info->name != nullptr ? info->name : "")) break;  // it lost its place
      ++listed;
    }
    if (listed < variables.size())
      Fail(path, "libmatio cannot read variable '" + variables[listed].name + "' (variable " + std::to_string(listed + 1) +
                     " of " + std::to_string(variables.size()) + "): a damaged file");
  }
  SignalTable table;
  table.file = path;
  bool have_struct_time = false;
  for (const mat5::Variable& var : variables) {
    // Only structs and numeric arrays hold signals; nothing else is handed to libmatio to read.
    const bool numeric = var.array_class >= 6 && var.array_class <= 15;
    if (var.subsystem || (var.array_class != 2 && !numeric)) continue;
    const std::string& name = var.name;
    VarPtr v(Mat_VarRead(mat.get(), name.c_str()));
    if (!v) Fail(path, "libmatio cannot read variable '" + name + "' (a damaged or truncated file)");
    if (v->class_type == MAT_C_STRUCT) {
      if (have_struct_time) continue;
      if (DamagedStruct(v.get()))
        Fail(path, "variable '" + name + "': a structure whose fields hold no data (a damaged file)");
      if (LostFields(v.get())) {
        mat5::Array a;
        try {
          a = mat5::ReadVariable(bytes, name);
        } catch (const std::runtime_error& e) {
          Fail(path, "variable '" + name + "': " + e.what());
        }
        have_struct_time = WalkStructureWithTime(path, name, a, table);
      } else {
        have_struct_time = ReadStructureWithTime(path, name, v.get(), table);
      }
      continue;  // other structs hold no signals mambosim reads
    }
    if (!IsNumeric(v.get())) continue;
    if (table.Find(name) != nullptr) continue;  // the structure's time wins over a top-level rt_tout-like copy
    table.signals.push_back({name, Numeric(path, name, v.get())});
  }
  if (table.signals.empty()) Fail(path, "no numeric variable and no Simulink structure with time");
  return table;
}

SignalTable ReadCsvLog(const std::string& path) {
  std::istringstream in(ReadInputFile(path));
  SignalTable table;
  table.file = path;
  std::string line;
  if (!std::getline(in, line)) Fail(path, "empty: expected a header row of signal names");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  // Header: each name, or name[i] for column i of a multi-column signal.
  struct Column {
    std::size_t signal, column;
  };
  std::vector<Column> columns;
  std::vector<std::size_t> widths;
  {
    std::stringstream header(line);
    std::string cell;
    while (std::getline(header, cell, ',')) {
      std::string name = cell;
      std::size_t col = 0;
      const std::size_t open = cell.find('[');
      if (open != std::string::npos && cell.back() == ']') {
        name = cell.substr(0, open);
        char* end = nullptr;
        const std::string idx = cell.substr(open + 1, cell.size() - open - 2);
        col = std::strtoul(idx.c_str(), &end, 10);
        if (idx.empty() || *end != '\0') Fail(path, "header cell '" + cell + "': expected name or name[i]", 1);
      }
      if (name.empty()) Fail(path, "header cell " + std::to_string(columns.size() + 1) + " is empty", 1);
      std::size_t s = 0;
      while (s < table.signals.size() && table.signals[s].name != name) ++s;
      if (s == table.signals.size()) {
        table.signals.push_back({name, {}});
        widths.push_back(0);
      }
      if (col != widths[s]) Fail(path, "header cell '" + cell + "': expected column " + std::to_string(widths[s]) + " of '" + name + "' next", 1);
      ++widths[s];
      columns.push_back({s, col});
    }
  }
  std::vector<std::vector<double>> rows;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<double> row;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) {
      char* end = nullptr;
      errno = 0;
      const double x = std::strtod(cell.c_str(), &end);
      if (cell.empty() || *end != '\0')
        Fail(path, "cell '" + cell + "' (column " + std::to_string(row.size() + 1) + ") is not a number", line_no);
      row.push_back(x);
    }
    if (row.size() != columns.size())
      Fail(path, std::to_string(row.size()) + " cells where the header has " + std::to_string(columns.size()), line_no);
    rows.push_back(std::move(row));
  }
  for (std::size_t s = 0; s < table.signals.size(); ++s)
    table.signals[s].values.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(widths[s]));
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t c = 0; c < columns.size(); ++c)
      table.signals[columns[c].signal].values(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(columns[c].column)) = rows[r][c];
  return table;
}

SignalTable ReadLogSignals(const std::string& path) {
  auto ends = [&](const char* ext) {
    const std::size_t n = std::strlen(ext);
    return path.size() >= n && path.compare(path.size() - n, n, ext) == 0;
  };
  if (ends(".mat")) return ReadMatLog(path);
  if (ends(".csv")) return ReadCsvLog(path);
  Fail(path, "unknown log format: expected a .mat (MAT v5) or .csv file");
}

}  // namespace mambosim
