#pragma once
// A grey-scale PNG encoder over libdeflate (docs/PERFORMANCE.md "Generation"): the generator's 16-bit
// depth and 8-bit label images, one channel, no interlace: one whole-buffer libdeflate zlib stream
// and three chunks around it (PNG specification: IHDR, one IDAT, IEND), without OpenImageIO's and
// libpng's per-file and per-row overhead. OpenImageIO stays the reader and
// writes every other image (RGB previews, EXR).
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

namespace handforge::render {

// The row filter in front of every scanline (PNG specification §6: 0 none, 2 up, 4 Paeth).
enum class PngFilter : uint8_t { kNone = 0, kUp = 2, kPaeth = 4 };

// How the scanlines are compressed. The defaults are the generator's, the fastest measured on
// default-config frames (docs/PERFORMANCE.md "Generation", bench/bench_png.cpp): no filter (up and
// Paeth make no smaller files) and libdeflate's level 2, whose greedy match finder skips the long
// zero runs of a hand image faster than level 1's hash table, for files as small.
struct PngEncoding {
  PngFilter filter = PngFilter::kNone;
  int level = 2;  // libdeflate compression level, 0 (stored) .. 12
};

// The PNG file of `image` (CV_8UC1 or CV_16UC1, at least 1 x 1), 16-bit samples big-endian as PNG
// requires. Throws Error naming `what` on another type or an empty image.
std::string encode_grey_png(const cv::Mat& image, const std::string& what, const PngEncoding& encoding = {});

}  // namespace handforge::render
