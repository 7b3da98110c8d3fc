#include <mambosim/log/mat5_walker.h>

#include <cstdint>
#include <cstring>
#include <stdexcept>

#include <zlib.h>

namespace mambosim::mat5 {

namespace {

enum : std::uint32_t {
  kInt8 = 1, kUint8 = 2, kInt16 = 3, kUint16 = 4, kInt32 = 5, kUint32 = 6, kSingle = 7, kDouble = 9,
  kInt64 = 12, kUint64 = 13, kMatrix = 14, kCompressed = 15, kUtf8 = 16, kUtf16 = 17,
};
constexpr int kCellClass = 1, kStructClass = 2, kCharClass = 4, kFirstNumericClass = 6, kLastNumericClass = 15;

[[noreturn]] void Bad(const std::string& what) { throw std::runtime_error("malformed MAT v5 data: " + what); }

struct Element {
  std::uint32_t type = 0;
  const unsigned char* data = nullptr;
  std::size_t size = 0;
};

std::uint32_t U32(const unsigned char* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

// The next data element at p (advanced past it and its padding).
Element Next(const unsigned char*& p, const unsigned char* end, bool padded = true) {
  if (end - p < 8) Bad("a truncated element tag");
  const std::uint32_t tag = U32(p);
  Element e;
  if ((tag >> 16) != 0) {  // small data element: type and size in the first 4 bytes, data in the next 4
    e.type = tag & 0xffff;
    e.size = tag >> 16;
    if (e.size > 4) Bad("a small element of more than 4 bytes");
    e.data = p + 4;
    p += 8;
    return e;
  }
  e.type = tag;
  e.size = U32(p + 4);
  e.data = p + 8;
  if (static_cast<std::size_t>(end - e.data) < e.size) Bad("an element longer than its container");
  std::size_t step = 8 + e.size;
  if (padded && step % 8 != 0) step += 8 - step % 8;
  p = static_cast<std::size_t>(end - p) < step ? end : p + step;
  return e;
}

std::vector<double> Numbers(const Element& e) {
  std::size_t width = 0;
  switch (e.type) {
    case kInt8: case kUint8: width = 1; break;
    case kInt16: case kUint16: width = 2; break;
    case kInt32: case kUint32: case kSingle: width = 4; break;
    case kDouble: case kInt64: case kUint64: width = 8; break;
    default: Bad("numeric data of type " + std::to_string(e.type));
  }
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

std::string Inflate(const Element& e) {
  std::string out;
  z_stream z{};
  if (inflateInit(&z) != Z_OK) Bad("zlib");
  z.next_in = const_cast<unsigned char*>(e.data);
  z.avail_in = static_cast<uInt>(e.size);
  char buf[65536];
  int rc = Z_OK;
  while (rc == Z_OK) {
    z.next_out = reinterpret_cast<unsigned char*>(buf);
    z.avail_out = sizeof buf;
    rc = inflate(&z, Z_NO_FLUSH);
    out.append(buf, sizeof buf - z.avail_out);
  }
  inflateEnd(&z);
  if (rc != Z_STREAM_END) Bad("a compressed element that does not inflate");
  return out;
}

Array ParseMatrix(const Element& m) {
  Array a;
  if (m.type != kMatrix) Bad("expected an array (miMATRIX), got type " + std::to_string(m.type));
  if (m.size == 0) return a;  // an empty field
  const unsigned char *p = m.data, *end = m.data + m.size;
  const Element flags = Next(p, end);
  if (flags.type != kUint32 || flags.size < 8) Bad("array flags");
  a.array_class = static_cast<int>(U32(flags.data) & 0xff);
  const Element dims = Next(p, end);
  for (double d : Numbers(dims)) a.dims.push_back(static_cast<std::size_t>(d));
  const Element name = Next(p, end);
  a.name.assign(reinterpret_cast<const char*>(name.data), name.size);
  if (a.array_class == kStructClass) {
    const Element len = Next(p, end);
    const Element names = Next(p, end);
    const std::size_t n = static_cast<std::size_t>(Numbers(len).at(0));
    if (n == 0 || names.size % n != 0) Bad("struct field names");
    for (std::size_t f = 0; f < names.size / n; ++f)
      a.fields.emplace_back(reinterpret_cast<const char*>(names.data + f * n), strnlen(reinterpret_cast<const char*>(names.data + f * n), n));
    const std::size_t count = a.Elements() * a.fields.size();
    for (std::size_t i = 0; i < count; ++i) a.children.push_back(ParseMatrix(Next(p, end)));
  } else if (a.array_class == kCellClass) {
    for (std::size_t i = 0; i < a.Elements(); ++i) a.children.push_back(ParseMatrix(Next(p, end)));
  } else if (a.array_class == kCharClass) {
    const Element text = Next(p, end);
    if (text.type == kUint16 || text.type == kUtf16) {
      for (std::size_t i = 0; i + 1 < text.size; i += 2) a.text += static_cast<char>(text.data[i] & 0x7f);
    } else {
      a.text.assign(reinterpret_cast<const char*>(text.data), text.size);
    }
  } else if (a.array_class >= kFirstNumericClass && a.array_class <= kLastNumericClass) {
    a.real = Numbers(Next(p, end));  // the real part; an imaginary part, if any, is not read
    if (a.real.size() != a.Elements()) Bad("array '" + a.name + "' holds " + std::to_string(a.real.size()) + " values for its dimensions");
  }
  return a;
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

Array ReadVariable(const std::string& bytes, const std::string& name) {
  if (bytes.size() < 128) Bad("no header");
  if (bytes[126] != 'I' || bytes[127] != 'M') Bad("a big-endian file (not supported)");
  const unsigned char* p = reinterpret_cast<const unsigned char*>(bytes.data()) + 128;
  const unsigned char* end = reinterpret_cast<const unsigned char*>(bytes.data()) + bytes.size();
  while (p < end) {
    const Element e = Next(p, end, /*padded=*/false);
    // Top-level elements: an miMATRIX (padded) or an miCOMPRESSED one holding an miMATRIX.
    if (e.type == kMatrix) {
      const std::size_t step = 8 + e.size;
      if (step % 8 != 0) p += 8 - step % 8;
      Array a = ParseMatrix(e);
      if (a.name == name) return a;
    } else if (e.type == kCompressed) {
      const std::string inner = Inflate(e);
      const unsigned char* q = reinterpret_cast<const unsigned char*>(inner.data());
      Array a = ParseMatrix(Next(q, q + inner.size()));
      if (a.name == name) return a;
    }
  }
  Bad("no variable '" + name + "'");
}

}  // namespace mambosim::mat5
