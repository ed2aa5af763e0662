#pragma once
// `handforge dataset verify DIR`: checks a finished dataset against its own description and throws
// one Error naming the first bad file (and line) found:
//   - dataset.json valid (format, version, fingerprint of the generator config);
//   - native: frames.jsonl has one valid record per frame of [first, end) in order, ids and file
//     names as the layout says, counts equal to dataset.json's; every PNG present, readable,
//     camera-sized, 16-bit (depth) or 8-bit (labels) with labels in 0..18; EXR files readable and
//     camera-sized; no leftover .parts work folder;
//   - webdataset: every tar shard present and valid ustar with exactly the members of its frames,
//     in order, each image decodable with the right size and bit depth, labels in 0..18.
#include <cstdint>
#include <string>

namespace handforge::generator {

struct VerifySummary {
  uint64_t frames = 0;
  uint64_t files = 0;   // image files (or tar members) checked
  uint64_t bytes = 0;   // their total size
};

VerifySummary verify_dataset(const std::string& dir);

// The chunk structure of a PNG file's `bytes` (signature, chunk lengths and CRCs, IHDR first, IEND
// last) and its IHDR: width x height pixels, `bit_depth` bits per sample, PNG `colour_type` (0
// greyscale, 2 RGB). Throws one Error naming `path` on truncation, corruption or another format:
// checked before a decoder sees the file, which would print its own messages to stderr.
void check_png_structure(const std::string& bytes, const std::string& path, int width, int height, int bit_depth,
                         int colour_type);

}  // namespace handforge::generator
