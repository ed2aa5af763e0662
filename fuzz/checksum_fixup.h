#pragma once
// Model files and pose databases carry an FNV-1a 64 checksum of their payload (docs/design.md §8),
// which a mutated input almost never matches: the harnesses rewrite it so that mutations reach the
// payload parsers behind it, as a file written by a buggy or hostile writer would.
#include <cstring>
#include <string>

#include "estimator/model_file/model_file.h"

namespace handforge::fuzz {

// Stores the checksum of bytes [payload, end) at offset `at` (8 bytes little endian), when the
// input is long enough to hold both.
inline void fix_checksum(std::string& file, size_t at, size_t payload) {
  if (file.size() < payload || payload < at + 8) return;
  const uint64_t sum =
      estimator::fnv1a64(reinterpret_cast<const uint8_t*>(file.data()) + payload, file.size() - payload);
  for (int i = 0; i < 8; ++i) file[at + i] = static_cast<char>(sum >> (8 * i));
}

}  // namespace handforge::fuzz
