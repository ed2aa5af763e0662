#include "generator/formats/mat_file_structure.h"

#include <array>
#include <cstdint>
#include <cstdio>
#include <fstream>

#include "core/checked_file.h"
#include "core/error.h"

namespace handforge::generator {

namespace {

constexpr uint64_t kHeaderBytes = 128;  // MAT-File Format (MathWorks), "Level 5 MAT-File Format"
constexpr uint64_t kTagBytes = 8;
constexpr uint16_t kVersion5 = 0x0100;
constexpr uint16_t kVersion73 = 0x0200;  // HDF5 inside

uint32_t u32(const unsigned char* p, bool little) {
  return little ? uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24
                : uint32_t(p[3]) | uint32_t(p[2]) << 8 | uint32_t(p[1]) << 16 | uint32_t(p[0]) << 24;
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
  for (uint64_t at = kHeaderBytes; at < size;) {
    std::array<unsigned char, kTagBytes> tag{};
    if (size - at < kTagBytes || !in.seekg(static_cast<std::streamoff>(at)) ||
        !in.read(reinterpret_cast<char*>(tag.data()), kTagBytes))
      fail(path, "truncated MAT-file: " + std::to_string(size - at) + " bytes at byte " + std::to_string(at) +
                     ", expected an 8-byte element tag");
    const uint32_t type = u32(tag.data(), little);
    // A small element (byte count in the tag's upper half) holds its <= 4 bytes inside the tag.
    const uint64_t bytes = (type >> 16) != 0 ? 0 : u32(tag.data() + 4, little);
    if (bytes > size - at - kTagBytes)
      fail(path, "truncated MAT-file: the element at byte " + std::to_string(at) + " holds " + std::to_string(bytes) +
                     " bytes, but the file ends " + std::to_string(size - at - kTagBytes) + " bytes after its tag");
    at += kTagBytes + bytes;
  }
}

}  // namespace handforge::generator
