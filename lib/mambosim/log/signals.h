#pragma once
/// A flight log's raw signals as the file holds them (docs/design.md §13): named numeric matrices,
/// one row per sample, in the file's own units. Read from MAT v5 (Debian's libmatio) or CSV; the
/// mapping file (log/mapping.h) says what each one means.

#include <string>
#include <vector>

#include <Eigen/Core>

namespace mambosim {

/// One named signal: samples × columns, as stored.
struct LogSignal {
  std::string name;
  Eigen::MatrixXd values;
};

/// Every signal a log file holds.
struct SignalTable {
  std::string file;
  std::vector<LogSignal> signals;
  /// The signal called `name`, else nullptr.
  const LogSignal* Find(const std::string& name) const;
  /// The names, in file order, for messages.
  std::string Names() const;
};

/// A MAT v5 file: every numeric top-level variable (any real class, matrices of up to two
/// dimensions) is a signal of its name; a Simulink "structure with time" (a struct with the fields
/// `time` and `signals`, each signal with `values` and `blockName`, as the Simulink logging of
/// root outports writes) gives `time` and one signal per entry, named by the last part of its
/// blockName (its label if that is empty). Throws ConfigError naming the file: not a MAT file, a
/// MAT v7.3 (HDF5) file, a variable libmatio cannot read.
SignalTable ReadMatLog(const std::string& path);

/// A CSV file: a header row of names, then one row of numbers per sample; each column is a
/// one-column signal. "name[i]" columns (i = 0, 1, ...) join into one signal `name` of as many
/// columns. Throws ConfigError with the line: a row of the wrong width, a cell that is no number.
SignalTable ReadCsvLog(const std::string& path);

/// ReadMatLog for a name ending in .mat, ReadCsvLog for .csv; else a ConfigError.
SignalTable ReadLogSignals(const std::string& path);

}  // namespace mambosim
