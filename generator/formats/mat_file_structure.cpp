#include "generator/formats/mat_file_structure.h"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "core/checked_file.h"
#include "core/error.h"

namespace handforge::generator {

namespace {

// MAT-File Format (MathWorks), "Level 5 MAT-File Format": data types and array classes.
constexpr uint64_t kHeaderBytes = 128;
constexpr uint64_t kTagBytes = 8;
constexpr uint16_t kVersion5 = 0x0100;
constexpr uint16_t kVersion73 = 0x0200;  // HDF5 inside
constexpr uint32_t kMiInt8 = 1, kMiInt32 = 5, kMiUint32 = 6, kMiMatrix = 14, kMiCompressed = 15;
constexpr uint32_t kMiUtf8 = 16, kMiUtf16 = 17, kMiUtf32 = 18;
constexpr uint8_t kCellClass = 1, kStructClass = 2, kObjectClass = 3, kCharClass = 4, kSparseClass = 5,
                  kLastNumericClass = 15;  // 6-15: double, single, int8 ... uint64
constexpr int kMaxNesting = 32;
// Deflate expands at most ~1032:1 (zlib's technical details), so a compressed array of B bytes
// holds at most this many bytes once inflated: a bound on what its header may claim.
constexpr uint64_t kMaxDeflateRatio = 1032;
constexpr uint64_t kCompressedHeaderBytes = 4096;  // inflated for the array header's check

// Random access to the bytes of the file, or of an inflated compressed array's first bytes.
class ByteSource {
 public:
  ByteSource(std::string path, bool little) : path_(std::move(path)), little_(little) {}
  virtual ~ByteSource() = default;
  const std::string& path() const { return path_; }
  bool little() const { return little_; }
  // The `n` bytes at `at`, or false when they are not there.
  virtual bool read(uint64_t at, unsigned char* out, uint64_t n) = 0;
  uint32_t u32(const unsigned char* p) const {
    return little_ ? uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24
                   : uint32_t(p[3]) | uint32_t(p[2]) << 8 | uint32_t(p[1]) << 16 | uint32_t(p[0]) << 24;
  }

 private:
  std::string path_;
  bool little_;
};

class FileBytes final : public ByteSource {
 public:
  FileBytes(const std::string& path, bool little, std::ifstream& in) : ByteSource(path, little), in_(in) {}
  bool read(uint64_t at, unsigned char* out, uint64_t n) override {
    in_.clear();
    return in_.seekg(static_cast<std::streamoff>(at)) && in_.read(reinterpret_cast<char*>(out), static_cast<std::streamsize>(n));
  }

 private:
  std::ifstream& in_;
};

class MemoryBytes final : public ByteSource {
 public:
  MemoryBytes(const std::string& path, bool little, std::vector<unsigned char> bytes)
      : ByteSource(path, little), bytes_(std::move(bytes)) {}
  bool read(uint64_t at, unsigned char* out, uint64_t n) override {
    if (at > bytes_.size() || n > bytes_.size() - at) return false;
    std::copy_n(bytes_.begin() + static_cast<std::ptrdiff_t>(at), n, out);
    return true;
  }
  uint64_t size() const { return bytes_.size(); }

 private:
  std::vector<unsigned char> bytes_;
};

// One data element: its type, where its data starts, its byte count, and where the next element
// starts (sub-elements are padded to 8 bytes; a small element keeps <= 4 bytes inside its tag).
struct Element {
  uint32_t type = 0;
  uint64_t data = 0, bytes = 0, next = 0;
};

std::string at_byte(uint64_t at) { return " at byte " + std::to_string(at); }

// The sub-element at `at`, which must lie within [at, end) of its enclosing array.
Element sub_element(ByteSource& src, uint64_t at, uint64_t end, const std::string& what) {
  std::array<unsigned char, kTagBytes> tag{};
  if (end - at < kTagBytes || !src.read(at, tag.data(), kTagBytes))
    fail(src.path(), "truncated MAT-file: the array ends" + at_byte(at) + ", expected its " + what);
  const uint32_t first = src.u32(tag.data());
  Element e;
  if ((first >> 16) != 0) {  // small element
    e = {first & 0xffff, at + 4, first >> 16, at + kTagBytes};
    if (e.bytes > 4) fail(src.path(), "MAT-file small element" + at_byte(at) + " claims " + std::to_string(e.bytes) + " bytes, expected 4 at most");
    return e;
  }
  e = {first, at + kTagBytes, src.u32(tag.data() + 4), 0};
  const uint64_t padded = (e.bytes + 7) / 8 * 8;
  if (padded > end - e.data)
    fail(src.path(), "truncated MAT-file: the " + what + at_byte(at) + " holds " + std::to_string(e.bytes) +
                         " bytes, but its array ends " + std::to_string(end - e.data) + " bytes after its tag");
  e.next = e.data + padded;
  return e;
}

Element expect_type(ByteSource& src, uint64_t at, uint64_t end, uint32_t type, const std::string& what) {
  const Element e = sub_element(src, at, end, what);
  if (e.type != type)
    fail(src.path(), "MAT-file " + what + at_byte(at) + " has data type " + std::to_string(e.type) + ", expected " + std::to_string(type));
  return e;
}

uint32_t read_u32(ByteSource& src, uint64_t at) {
  std::array<unsigned char, 4> b{};
  if (!src.read(at, b.data(), 4)) fail(src.path(), "truncated MAT-file" + at_byte(at));
  return src.u32(b.data());
}

// Bytes per stored value of a numeric or character data type (0: not such a type).
uint64_t value_bytes(uint32_t type) {
  switch (type) {
    case 1: case 2: case kMiUtf8: return 1;           // int8, uint8, utf8
    case 3: case 4: case kMiUtf16: return 2;          // int16, uint16, utf16
    case 5: case 6: case 7: case kMiUtf32: return 4;  // int32, uint32, single, utf32
    case 9: case 12: case 13: return 8;               // double, int64, uint64
    default: return 0;
  }
}

struct ArrayHeader {
  uint8_t array_class = 0;
  bool complex = false;
  uint64_t values = 0;  // the product of the dimensions
  uint64_t after = 0;   // where the class-specific contents start
};

// Array flags, dimensions and name (the first three sub-elements of every array); the number of
// values the dimensions claim must fit the array's bytes at one byte each.
ArrayHeader array_header(ByteSource& src, uint64_t at, uint64_t end) {
  const Element flags = expect_type(src, at, end, kMiUint32, "array flags");
  if (flags.bytes != 8) fail(src.path(), "MAT-file array flags" + at_byte(at) + ": " + std::to_string(flags.bytes) + " bytes, expected 8");
  const uint32_t word = read_u32(src, flags.data);
  ArrayHeader h{uint8_t(word & 0xff), (word & 0x0800) != 0, 1, 0};
  const Element dims = expect_type(src, flags.next, end, kMiInt32, "dimensions");
  if (dims.bytes < 8 || dims.bytes % 4 != 0)
    fail(src.path(), "MAT-file dimensions" + at_byte(flags.next) + ": " + std::to_string(dims.bytes) + " bytes, expected 2 or more int32");
  const uint64_t room = end - at;
  for (uint64_t d = 0; d < dims.bytes; d += 4) {
    const int32_t n = static_cast<int32_t>(read_u32(src, dims.data + d));
    if (n < 0) fail(src.path(), "MAT-file dimension " + std::to_string(n) + at_byte(dims.data + d) + ", expected >= 0");
    if (n != 0 && h.values > room / uint64_t(n) && h.array_class != kSparseClass)
      fail(src.path(), "MAT-file array" + at_byte(at) + " claims more values than its " + std::to_string(room) + " bytes can hold");
    h.values *= uint64_t(n);
  }
  h.after = expect_type(src, dims.next, end, kMiInt8, "array name").next;
  return h;
}

void check_array(ByteSource& src, uint64_t at, uint64_t end, int depth);

// `count` child arrays from `at`: cells, or struct fields (each an 8-byte miMATRIX tag at least).
void check_children(ByteSource& src, uint64_t at, uint64_t end, uint64_t count, int depth) {
  if (count > (end - at) / kTagBytes)
    fail(src.path(), "MAT-file array" + at_byte(at) + " claims " + std::to_string(count) + " cells or fields, but holds " +
                         std::to_string(end - at) + " bytes (8 a cell at least)");
  for (uint64_t i = 0; i < count; ++i) {
    const Element child = expect_type(src, at, end, kMiMatrix, "cell or field");
    if (child.bytes != 0) check_array(src, child.data, child.data + child.bytes, depth + 1);  // 0: an empty value
    at = child.next;
  }
}

// Struct and object contents: the field name length, the names, then values x fields arrays.
void check_fields(ByteSource& src, const ArrayHeader& h, uint64_t end, int depth) {
  uint64_t at = h.after;
  if (h.array_class == kObjectClass) at = expect_type(src, at, end, kMiInt8, "class name").next;
  const Element length = expect_type(src, at, end, kMiInt32, "field name length");
  const uint64_t name_bytes = length.bytes == 4 ? read_u32(src, length.data) : 0;
  const Element names = expect_type(src, length.next, end, kMiInt8, "field names");
  if (name_bytes == 0 || names.bytes % name_bytes != 0)
    fail(src.path(), "MAT-file field names" + at_byte(length.next) + ": " + std::to_string(names.bytes) +
                         " bytes, expected a multiple of the field name length " + std::to_string(name_bytes));
  const uint64_t fields = names.bytes / name_bytes;
  if (fields != 0 && h.values > (end - names.next) / kTagBytes / fields)
    fail(src.path(), "MAT-file struct" + at_byte(at) + " claims " + std::to_string(h.values) + " x " + std::to_string(fields) +
                         " fields, more than its bytes can hold");
  check_children(src, names.next, end, h.values * fields, depth);
}

// Numeric and character data: the real (and imaginary) part holds exactly one stored value per
// element; UTF-8 and UTF-16 text may take more than one unit per character.
void check_values(ByteSource& src, const ArrayHeader& h, uint64_t end) {
  uint64_t at = h.after;
  for (int part = 0; part < (h.complex ? 2 : 1); ++part) {
    const Element data = sub_element(src, at, end, part == 0 ? "real part" : "imaginary part");
    const uint64_t unit = value_bytes(data.type);
    const bool text = data.type == kMiUtf8 || data.type == kMiUtf16;
    if (unit == 0 || (text ? data.bytes < h.values * unit : data.bytes != h.values * unit))
      fail(src.path(), "MAT-file array data" + at_byte(at) + ": " + std::to_string(data.bytes) + " bytes of type " +
                           std::to_string(data.type) + ", expected " + std::to_string(h.values) + " values");
    at = data.next;
  }
}

void check_array(ByteSource& src, uint64_t at, uint64_t end, int depth) {
  if (depth > kMaxNesting) fail(src.path(), "MAT-file arrays nested deeper than " + std::to_string(kMaxNesting) + at_byte(at));
  const ArrayHeader h = array_header(src, at, end);
  if (h.array_class == kCellClass) return check_children(src, h.after, end, h.values, depth);
  if (h.array_class == kStructClass || h.array_class == kObjectClass) return check_fields(src, h, end, depth);
  if (h.array_class == kSparseClass) return;  // its dimensions do not count its stored values
  if (h.array_class >= kCharClass && h.array_class <= kLastNumericClass) return check_values(src, h, end);
  fail(src.path(), "MAT-file array class " + std::to_string(h.array_class) + at_byte(at) + ", expected a cell, struct, object, char, sparse or numeric array");
}

// A compressed array: its first bytes inflated, the array's tag and header checked against what
// `compressed` bytes can inflate to.
void check_compressed(ByteSource& file, uint64_t at, uint64_t compressed) {
  const std::string& path = file.path();
  std::vector<unsigned char> input(std::min<uint64_t>(compressed, kCompressedHeaderBytes));
  if (!file.read(at, input.data(), input.size())) fail(path, "truncated MAT-file" + at_byte(at));
  std::vector<unsigned char> out(kCompressedHeaderBytes);
  z_stream z{};
  if (inflateInit(&z) != Z_OK) fail(path, "cannot start zlib to read the compressed array" + at_byte(at));
  z.next_in = input.data();
  z.avail_in = static_cast<uInt>(input.size());
  z.next_out = out.data();
  z.avail_out = static_cast<uInt>(out.size());
  const int status = inflate(&z, Z_SYNC_FLUSH);
  const std::string message = z.msg ? z.msg : "corrupt";
  out.resize(z.total_out);
  inflateEnd(&z);
  if (status != Z_OK && status != Z_STREAM_END && status != Z_BUF_ERROR)
    fail(path, "MAT-file compressed array" + at_byte(at) + " is not a zlib stream (" + message + ")");
  MemoryBytes src(path, file.little(), std::move(out));
  // The inflated array's tag; the prefix holds its header, not all of its bytes.
  const uint32_t type = src.size() >= kTagBytes ? read_u32(src, 0) : 0;
  if (type != kMiMatrix)
    fail(path, "MAT-file compressed element" + at_byte(at) + " inflates to data type " + std::to_string(type) + ", expected an array (14)");
  const uint64_t bytes = read_u32(src, 4);
  if (bytes > compressed * kMaxDeflateRatio)
    fail(path, "MAT-file compressed array" + at_byte(at) + " claims " + std::to_string(bytes) + " bytes inflated from " +
                   std::to_string(compressed) + ", more than deflate can expand");
  const ArrayHeader h = array_header(src, kTagBytes, kTagBytes + bytes);
  const bool containers = h.array_class == kCellClass || h.array_class == kStructClass || h.array_class == kObjectClass;
  if (containers && h.values > bytes / kTagBytes)
    fail(path, "MAT-file compressed array" + at_byte(at) + " claims " + std::to_string(h.values) + " cells or fields in " +
                   std::to_string(bytes) + " bytes (8 a cell at least)");
}

}  // namespace

void check_mat_structure(const std::string& path) {
  const uint64_t size = checked_file_size(path, "a MAT file", kMaxModelFileBytes);
  std::ifstream in(path, std::ios::binary);
  std::array<unsigned char, kHeaderBytes> header{};
  if (size < kHeaderBytes || !in.read(reinterpret_cast<char*>(header.data()), kHeaderBytes))
    fail(path, std::to_string(size) + " bytes, expected a MAT-file header of 128 bytes at least: truncated");
  // The endian indicator "MI" as the writer stored it: "IM" little-endian, "MI" big-endian.
  const bool little = header[126] == 'I' && header[127] == 'M';
  if (!little && !(header[126] == 'M' && header[127] == 'I'))
    fail(path, "no MAT-file endian indicator at byte 126, expected a MATLAB 5 MAT-file");
  const uint16_t version = little ? uint16_t(header[124] | header[125] << 8) : uint16_t(header[125] | header[124] << 8);
  if (version == kVersion73) return;  // HDF5, checked by its own library
  // matio reads a file of any other version as MAT v4 and allocates what those bytes claim (a
  // 35-byte file made it allocate 1.2 GB: fuzz/findings/README.md).
  if (version != kVersion5) {
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%04x", version);
    fail(path, std::string("MAT-file version ") + hex + " at byte 124, expected 0x0100 (MATLAB 5) or 0x0200 (MATLAB 7.3)");
  }
  FileBytes file(path, little, in);
  for (uint64_t at = kHeaderBytes; at < size;) {
    std::array<unsigned char, kTagBytes> tag{};
    if (size - at < kTagBytes || !file.read(at, tag.data(), kTagBytes))
      fail(path, "truncated MAT-file: " + std::to_string(size - at) + " bytes at byte " + std::to_string(at) +
                     ", expected an 8-byte element tag");
    const uint32_t type = file.u32(tag.data());
    const uint64_t bytes = (type >> 16) != 0 ? 0 : file.u32(tag.data() + 4);
    if (bytes > size - at - kTagBytes)
      fail(path, "truncated MAT-file: the element at byte " + std::to_string(at) + " holds " + std::to_string(bytes) +
                     " bytes, but the file ends " + std::to_string(size - at - kTagBytes) + " bytes after its tag");
    if (type == kMiMatrix) check_array(file, at + kTagBytes, at + kTagBytes + bytes, 0);
    if (type == kMiCompressed) check_compressed(file, at + kTagBytes, bytes);
    at += kTagBytes + bytes;
  }
}

}  // namespace handforge::generator
