#include <mambosim/log/mat5_walker.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include <zlib.h>

namespace mambosim::mat5 {

namespace {

enum : std::uint32_t {
  kInt8 = 1, kUint8 = 2, kInt16 = 3, kUint16 = 4, kInt32 = 5, kUint32 = 6, kSingle = 7, kDouble = 9,
  kInt64 = 12, kUint64 = 13, kMatrix = 14, kCompressed = 15, kUtf8 = 16, kUtf16 = 17, kUtf32 = 18,
};
constexpr int kCellClass = 1, kStructClass = 2, kObjectClass = 3, kCharClass = 4, kSparseClass = 5,
              kFirstNumericClass = 6, kLastNumericClass = 15, kFunctionClass = 16, kOpaqueClass = 17;
constexpr std::uint32_t kComplexFlag = 0x800;
constexpr int kMaxDepth = 32;

[[noreturn]] void Bad(const std::string& what) { throw std::runtime_error("malformed MAT v5 data: " + what); }

struct Element {
  std::uint32_t type = 0;
  const unsigned char* data = nullptr;
  std::size_t size = 0;
  bool small = false;  // packed into its tag
};

std::uint32_t U32(const unsigned char* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

// The next data element at p (advanced past it and its padding); `what` names it in errors. With
// `stream`, an array (miMATRIX) longer than its container ends with it (see EachTopLevel).
Element Next(const unsigned char*& p, const unsigned char* end, const std::string& what, bool padded = true,
             bool stream = false) {
  if (end - p < 8) Bad(what + ": missing (the array ends first)");
  const std::uint32_t tag = U32(p);
  Element e;
  if ((tag >> 16) != 0) {  // small data element: type and size in the first 4 bytes, data in the next 4
    e.type = tag & 0xffff;
    e.size = tag >> 16;
    e.small = true;
    if (e.size > 4) Bad(what + ": a small element of " + std::to_string(e.size) + " bytes (at most 4)");
    e.data = p + 4;
    p += 8;
    return e;
  }
  e.type = tag;
  e.size = U32(p + 4);
  e.data = p + 8;
  if (stream && e.type == kMatrix) e.size = std::min<std::size_t>(e.size, static_cast<std::size_t>(end - e.data));
  if (static_cast<std::size_t>(end - e.data) < e.size)
    Bad(what + ": declares " + std::to_string(e.size) + " bytes where its container holds " +
        std::to_string(end - e.data));
  std::size_t step = 8 + e.size;
  if (padded && step % 8 != 0) step += 8 - step % 8;
  p = static_cast<std::size_t>(end - p) < step ? end : p + step;
  return e;
}

// Bytes per value of a numeric data type, 0 for another type.
std::size_t Width(std::uint32_t type) {
  switch (type) {
    case kInt8: case kUint8: case kUtf8: return 1;
    case kInt16: case kUint16: case kUtf16: return 2;
    case kInt32: case kUint32: case kSingle: case kUtf32: return 4;
    case kDouble: case kInt64: case kUint64: return 8;
    default: return 0;
  }
}

std::vector<double> Numbers(const Element& e, const std::string& what) {
  const std::size_t width = e.type == kUtf8 || e.type == kUtf16 || e.type == kUtf32 ? 0 : Width(e.type);
  if (width == 0) Bad(what + ": numeric data of type " + std::to_string(e.type));
  std::vector<double> out(e.size / width);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const unsigned char* q = e.data + i * width;
    switch (e.type) {
      case kInt8: out[i] = static_cast<std::int8_t>(*q); break;
      case kUint8: out[i] = *q; break;
      case kInt16: { std::int16_t v; std::memcpy(&v, q, 2); out[i] = v; break; }
      case kUint16: { std::uint16_t v; std::memcpy(&v, q, 2); out[i] = v; break; }
      case kInt32: { std::int32_t v; std::memcpy(&v, q, 4); out[i] = v; break; }
      case kUint32: { std::uint32_t v; std::memcpy(&v, q, 4); out[i] = v; break; }
      case kSingle: { float v; std::memcpy(&v, q, 4); out[i] = v; break; }
      case kDouble: { double v; std::memcpy(&v, q, 8); out[i] = v; break; }
      case kInt64: { std::int64_t v; std::memcpy(&v, q, 8); out[i] = static_cast<double>(v); break; }
      case kUint64: { std::uint64_t v; std::memcpy(&v, q, 8); out[i] = static_cast<double>(v); break; }
      default: break;
    }
  }
  return out;
}

// The array a compressed element holds, inflated up to the end of that array (libmatio reads no
// further); `what` names it in errors.
std::string Inflate(const Element& e, const std::string& what) {
  std::string out;
  z_stream z{};
  if (inflateInit(&z) != Z_OK) Bad("zlib");
  z.next_in = const_cast<unsigned char*>(e.data);
  z.avail_in = static_cast<uInt>(e.size);
  char buf[65536];
  int rc = Z_OK;
  std::size_t need = SIZE_MAX;
  while (rc == Z_OK && out.size() < need) {
    z.next_out = reinterpret_cast<unsigned char*>(buf);
    z.avail_out = sizeof buf;
    rc = inflate(&z, Z_NO_FLUSH);
    out.append(buf, sizeof buf - z.avail_out);
    if (need == SIZE_MAX && out.size() >= 8)
      need = (U32(reinterpret_cast<const unsigned char*>(out.data())) >> 16) != 0
                 ? 8 : 8 + static_cast<std::size_t>(U32(reinterpret_cast<const unsigned char*>(out.data()) + 4));
  }
  inflateEnd(&z);
  if (out.size() < need && rc != Z_STREAM_END) Bad(what + ": compressed data that does not inflate");
  if (out.size() > need) out.resize(need);
  return out;
}

// The data element of a numeric or char array: exactly `count` values of its type (libmatio
// allocates count values before it reads them). UTF-8 text takes 1 to 4 bytes a character.
void CheckCount(const Element& data, std::size_t count, const std::string& what) {
  const std::size_t width = Width(data.type);
  if (width == 0) Bad(what + ": data of type " + std::to_string(data.type));
  const bool fits = data.type == kUtf8 ? data.size >= count && data.size / 4 <= count
                                       : data.size % width == 0 && data.size / width == count;
  if (!fits)
    Bad(what + ": " + std::to_string(data.size) + " bytes of data for " + std::to_string(count) + " values of " +
        std::to_string(width) + " bytes");
}

// "'PATH': " for a nested array, "" for the top-level one (its errors are prefixed with its name).
std::string Label(const std::string& where) { return where.empty() ? "" : "'" + where + "': "; }

// The miMATRIX `m`, checked whole (see ListVariables). With keep, its values, text and children
// are kept; without, only its class, dimensions, name and field names. `where` is its path inside
// its variable ("" for the variable itself); `name_out`, if given, receives its name once read.
Array ParseMatrix(const Element& m, const std::string& where, int depth, bool keep, bool stream,
                  std::string* name_out = nullptr) {
  Array a;
  const std::string at = Label(where);
  if (m.type != kMatrix) Bad(at + "expected an array (miMATRIX), got type " + std::to_string(m.type));
  if (m.size == 0) return a;  // an empty field or cell
  if (depth > kMaxDepth) Bad(at + "arrays nested more than " + std::to_string(kMaxDepth) + " deep");
  const unsigned char *p = m.data, *end = m.data + m.size;
  // Array flags, dimensions and name as libmatio reads them: flags and dimensions in full tags.
  const Element flags = Next(p, end, at + "array flags");
  if ((flags.type != kUint32 && flags.type != kInt32) || flags.small || flags.size != 8)
    Bad(at + "array flags are not 8 bytes of uint32");
  const std::uint32_t flag_word = U32(flags.data);
  a.array_class = static_cast<int>(flag_word & 0xff);
  if (a.array_class == kFunctionClass || a.array_class == kOpaqueClass)
    Bad(at + "a MATLAB " + (a.array_class == kFunctionClass ? "function handle" : "object") + " (class " +
        std::to_string(a.array_class) + "), which cannot be read: save the log's signals as numeric arrays or structs");
  const Element dims = Next(p, end, at + "dimensions");
  if (dims.type != kInt32 || dims.small || dims.size % 4 != 0 || dims.size < 8)
    Bad(at + "dimensions are not two or more int32 values");
  std::size_t count = 1;
  for (std::size_t i = 0; i < dims.size / 4; ++i) {
    std::int32_t d;
    std::memcpy(&d, dims.data + 4 * i, 4);
    if (d < 0) Bad(at + "a negative dimension");
    a.dims.push_back(static_cast<std::size_t>(d));
    if (__builtin_mul_overflow(count, a.dims.back(), &count)) Bad(at + "dimensions overflow");
  }
  const Element name = Next(p, end, at + "name");
  if (name.type != kInt8) Bad(at + "the name is not int8 text");
  a.name.assign(reinterpret_cast<const char*>(name.data), strnlen(reinterpret_cast<const char*>(name.data), name.size));
  if (name_out != nullptr) *name_out = a.name;
  const std::string path = where.empty() ? a.name : where;
  // Each child takes at least an 8-byte tag: more children than that is a lie, refused before
  // anything allocates for them.
  auto children = [&](std::size_t n, const std::string& kind) {
    if (n > static_cast<std::size_t>(end - p) / 8)
      Bad(at + "declares " + std::to_string(n) + " " + kind + " in " + std::to_string(end - p) + " bytes");
  };
  if (a.array_class == kStructClass || a.array_class == kObjectClass) {
    if (a.array_class == kObjectClass) {
      const Element class_name = Next(p, end, at + "class name");
      if (class_name.type != kInt8) Bad(at + "the class name is not int8 text");
    }
    // libmatio reads the field-name length from a small element only.
    const Element len = Next(p, end, at + "field name length");
    if (len.type != kInt32 || !len.small || len.size != 4) Bad(at + "the field name length is not one small int32");
    const std::size_t n = U32(len.data);
    const Element names = Next(p, end, at + "field names");
    if (names.type != kInt8) Bad(at + "field names are not int8 text");
    if (n == 0 || names.size % n != 0)
      Bad(at + std::to_string(names.size) + " bytes of field names of length " + std::to_string(n));
    const std::size_t nfields = names.size / n;
    for (std::size_t f = 0; f < nfields; ++f)
      a.fields.emplace_back(reinterpret_cast<const char*>(names.data + f * n), strnlen(reinterpret_cast<const char*>(names.data + f * n), n));
    std::size_t total = 0;
    if (__builtin_mul_overflow(count, nfields, &total)) Bad(at + "dimensions overflow");
    children(total, "fields");
    for (std::size_t e = 0; e < count; ++e)
      for (std::size_t f = 0; f < nfields; ++f) {
        const std::string child = path + (count > 1 ? "(" + std::to_string(e + 1) + ")" : "") + "." + a.fields[f];
        Array c = ParseMatrix(Next(p, end, Label(child) + "the field", true, stream), child, depth + 1, keep, stream);
        if (keep) a.children.push_back(std::move(c));
      }
  } else if (a.array_class == kCellClass) {
    children(count, "cells");
    for (std::size_t i = 0; i < count; ++i) {
      const std::string child = path + "{" + std::to_string(i + 1) + "}";
      Array c = ParseMatrix(Next(p, end, Label(child) + "the cell", true, stream), child, depth + 1, keep, stream);
      if (keep) a.children.push_back(std::move(c));
    }
  } else if (a.array_class == kCharClass) {
    const Element text = Next(p, end, at + "text");
    CheckCount(text, count, at + "text");
    if (keep) {
      if (text.type == kUint16 || text.type == kUtf16) {
        for (std::size_t i = 0; i + 1 < text.size; i += 2) a.text += static_cast<char>(text.data[i] & 0x7f);
      } else {
        a.text.assign(reinterpret_cast<const char*>(text.data), text.size);
      }
    }
  } else if (a.array_class == kSparseClass) {
    // Row indices, column starts, values (and imaginary values): libmatio sizes each by its tag.
    Next(p, end, at + "row indices");
    const Element starts = Next(p, end, at + "column starts");
    if (a.dims.size() != 2 || (starts.type != kInt32 && starts.type != kUint32) || starts.size / 4 != a.dims[1] + 1)
      Bad(at + "a sparse matrix without one column start per column");
    Next(p, end, at + "values");
    if (flag_word & kComplexFlag) Next(p, end, at + "imaginary values");
  } else if (a.array_class >= kFirstNumericClass && a.array_class <= kLastNumericClass) {
    const Element real = Next(p, end, at + "data");
    if (real.type == kUtf8 || real.type == kUtf16 || real.type == kUtf32)
      Bad(at + "numeric data of type " + std::to_string(real.type));
    CheckCount(real, count, at + "data");
    if (flag_word & kComplexFlag) CheckCount(Next(p, end, at + "imaginary data"), count, at + "imaginary data");
    if (keep) a.real = Numbers(real, at + "data");  // the real part; an imaginary part is not read
  } else if (a.array_class != 0) {
    Bad(at + "unknown array class " + std::to_string(a.array_class));
  }
  return a;
}

// The top-level elements of `bytes`, each handed to `visit(variable, matrix element, where,
// stream)`, a compressed one inflated first (stream: true).
template <class Visit>
void EachTopLevel(const std::string& bytes, Visit&& visit) {
  if (bytes.size() < 128) Bad("no header");
  if (bytes[126] != 'I' || bytes[127] != 'M') Bad("a big-endian file (not supported)");
  const unsigned char* begin = reinterpret_cast<const unsigned char*>(bytes.data());
  const unsigned char* p = begin + 128;
  const unsigned char* end = begin + bytes.size();
  std::uint64_t subsystem = 0;
  std::memcpy(&subsystem, begin + 116, 8);
  while (end - p >= 8) {  // fewer trailing bytes hold no variable; libmatio stops there too
    Variable v;
    v.offset = static_cast<std::size_t>(p - begin);
    v.subsystem = subsystem != 0 && subsystem != 0x2020202020202020ull && subsystem == v.offset;
    const std::string at = "the variable at byte " + std::to_string(v.offset);
    // libmatio steps from one top-level element to the next by its size alone.
    const Element e = Next(p, end, at, /*padded=*/false);
    if (e.small) {
      Bad(at + ": a small element (a variable is an array or a compressed array)");
    } else if (e.type == kMatrix) {
      if (e.size % 8 != 0) Bad(at + ": an array of " + std::to_string(e.size) + " bytes (not a multiple of 8)");
      visit(v, e, at, false);
    } else if (e.type == kCompressed) {
      // libmatio reads a compressed array as a stream, bounded by what inflates rather than by
      // the sizes of its arrays, which libmatio's own writer overstates (a UTF-8 char array
      // counted as UTF-16): an array there ends with its container at the latest, and every
      // element inside is checked against the inflated bytes.
      const std::string inner = Inflate(e, at);
      const unsigned char* q = reinterpret_cast<const unsigned char*>(inner.data());
      visit(v, Next(q, q + inner.size(), at + " (compressed)", true, /*stream=*/true), at, true);
    } else {
      Bad(at + ": an element of type " + std::to_string(e.type) + " (a variable is an array or a compressed array)");
    }
  }
}

}  // namespace

std::size_t Array::Elements() const {
  std::size_t n = 1;
  for (std::size_t d : dims) n *= d;
  return dims.empty() ? 0 : n;
}

const Array* Array::Field(const std::string& field, std::size_t e) const {
  for (std::size_t f = 0; f < fields.size(); ++f)
    if (fields[f] == field && e * fields.size() + f < children.size()) return &children[e * fields.size() + f];
  return nullptr;
}

std::vector<Variable> ListVariables(const std::string& bytes) {
  std::vector<Variable> out;
  EachTopLevel(bytes, [&](Variable v, const Element& m, const std::string& at, bool stream) {
    std::string name;
    try {
      const Array head = ParseMatrix(m, "", 0, /*keep=*/false, stream, &name);
      v.name = head.name;
      v.array_class = head.array_class;
    } catch (const std::runtime_error& e) {
      // Reported against the variable's name when the damage lies past it.
      const std::string what = e.what(), prefix = "malformed MAT v5 data: ";
      throw std::runtime_error(prefix + (name.empty() ? at : "variable '" + name + "' (byte " + std::to_string(v.offset) + ")") +
                               ": " + what.substr(what.rfind(prefix, 0) == 0 ? prefix.size() : 0));
    }
    out.push_back(std::move(v));
  });
  return out;
}

Array ReadVariable(const std::string& bytes, const std::string& name) {
  Array found;
  bool have = false;
  EachTopLevel(bytes, [&](const Variable&, const Element& m, const std::string&, bool stream) {
    if (have) return;
    Array a = ParseMatrix(m, "", 0, /*keep=*/true, stream);
    if (a.name == name) {
      found = std::move(a);
      have = true;
    }
  });
  if (!have) Bad("no variable '" + name + "'");
  return found;
}

}  // namespace mambosim::mat5
