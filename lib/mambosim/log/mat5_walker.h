#pragma once
/// A small reader and checker of MAT v5 data elements (docs/design.md §13.1), for what libmatio 1.5
/// cannot be trusted with:
/// - struct arrays whose fields carry array names. Simulink's MAT-file logging (rt_logging) writes
///   the fields of its "structure with time" (`signals`, and inside it `values`, `blockName`, ...)
///   with names; libmatio's reader of an uncompressed struct field takes the field's name tag to be
///   always empty (8 bytes) and loses every field from there on.
/// - sizes. libmatio allocates what a file's dimensions, names and field lists declare before it
///   reads them (a 1.3 KB file can ask for 5 GB) and stops without an error at what it cannot
///   read. `ListVariables` checks every element of the file against its parent and the file first.
/// The format is MATLAB's "MAT-File Format" (version 5): 8-byte-aligned data elements, small ones
/// packed into their tag, miCOMPRESSED ones deflated.

#include <string>
#include <vector>

namespace mambosim::mat5 {

/// One miMATRIX: its class (mxSTRUCT_CLASS = 2, mxCHAR_CLASS = 4, numeric 6…15, mxCELL = 1), its
/// dimensions, and for numeric arrays the real values as doubles (column-major), for char arrays
/// the text, for cells the elements, for structs the field names and the fields of every element
/// (element-major: element e's field f is children[e · fields.size() + f]).
struct Array {
  int array_class = 0;
  std::vector<std::size_t> dims;
  std::string name;
  std::vector<double> real;
  std::string text;
  std::vector<std::string> fields;
  std::vector<Array> children;
  std::size_t Elements() const;
  /// Field `name` of element `e`, else nullptr.
  const Array* Field(const std::string& field, std::size_t e = 0) const;
};

/// A top-level variable of a MAT v5 file as the file declares it.
struct Variable {
  std::string name;        // up to its first NUL, as libmatio reads it
  int array_class = 0;     // 0 for an empty element
  std::size_t offset = 0;  // of its tag in the file
  bool subsystem = false;  // the header's subsystem data (MATLAB's object store), not a variable
};

/// Every top-level variable of the MAT v5 file held in `bytes` (header included), in file order,
/// after checking the whole file: each element lies inside its parent and the file; every array's
/// flags, dimensions and name are well formed; a numeric or char array's data holds exactly the
/// values its dimensions declare; a struct holds its field names and one field per element and
/// name, a cell one array per element; a compressed variable inflates to one array; no nesting
/// deeper than 32. MATLAB objects and function handles (classes 16, 17), which libmatio cannot
/// read, are refused. Throws std::runtime_error naming the variable (or its byte offset) and what
/// is malformed.
std::vector<Variable> ListVariables(const std::string& bytes);

/// The top-level variable `name` of the MAT v5 file held in `bytes` (header included). Throws
/// std::runtime_error saying what is malformed.
Array ReadVariable(const std::string& bytes, const std::string& name);

}  // namespace mambosim::mat5
