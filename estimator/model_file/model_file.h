#pragma once
// Model file container (docs/design.md §8: versioned, checksummed, bounds-checked):
//
//   offset  size  field
//   0       8     magic "HFMODEL\n"
//   8       4     container version (u32, little endian) = 1
//   12      4     kind length K (u32), then K bytes: the estimator kind ("holistic", "patch", ...)
//   16+K    8     payload size P (u64)
//   24+K    8     FNV-1a 64 checksum of the payload
//   32+K    P     payload (the kind's own encoding, starting with its own version number)
//
// Readers refuse a wrong magic, an unknown version, a size that does not match the file, and a
// checksum mismatch, each with one line naming the file; payload parsers then check every count
// and index against the bytes and arrays they refer to. Writes are atomic (core/atomic_file.h).
#include <cstdint>
#include <string>
#include <vector>

namespace handforge::estimator {

inline constexpr uint32_t kModelContainerVersion = 1;

struct ModelFile {
  std::string kind;
  std::vector<uint8_t> payload;
};

// FNV-1a 64 over bytes.
uint64_t fnv1a64(const uint8_t* data, size_t size);

void write_model_file(const std::string& path, const std::string& kind, const std::vector<uint8_t>& payload);
// Throws Error "<path>: ..." on a missing, truncated or corrupt file.
ModelFile read_model_file(const std::string& path);
// Only the kind (reads the header, verifies the checksum too).
std::string model_kind(const std::string& path);

}  // namespace handforge::estimator
