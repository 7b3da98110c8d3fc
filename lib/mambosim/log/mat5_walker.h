#pragma once
/// A small reader of MAT v5 data elements for what libmatio 1.5 cannot read (docs/design.md §13.1):
/// struct arrays whose fields carry array names. Simulink's MAT-file logging (rt_logging) writes
/// the fields of its "structure with time" (`signals`, and inside it `values`, `blockName`, ...)
/// with names; libmatio's reader of an uncompressed struct field takes the field's name tag to be
/// always empty (8 bytes) and loses every field from there on. The format is MATLAB's "MAT-File
/// Format" (version 5): 8-byte-aligned data elements, small ones packed into their tag,
/// miCOMPRESSED ones deflated.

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

/// The top-level variable `name` of the MAT v5 file held in `bytes` (header included). Throws
/// std::runtime_error saying what is malformed.
Array ReadVariable(const std::string& bytes, const std::string& name);

}  // namespace mambosim::mat5
