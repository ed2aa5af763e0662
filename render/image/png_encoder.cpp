#include "render/image/png_encoder.h"

#include <libdeflate.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <memory>
#include <string_view>
#include <vector>

#include "core/error.h"

namespace handforge::render {

namespace {

struct CompressorFree {
  void operator()(libdeflate_compressor* c) const { libdeflate_free_compressor(c); }
};
using Compressor = std::unique_ptr<libdeflate_compressor, CompressorFree>;
constexpr int kMaxLevel = 12;  // libdeflate.h

// One per thread, reused: allocating a compressor costs more than compressing a label image, and
// buffers above glibc's mmap threshold (a 320x240 depth image's 154 KB) would be mapped and
// unmapped, page faults included, on every image.
struct Encoder {
  std::array<Compressor, kMaxLevel + 1> compressors;
  std::vector<uint8_t> scanlines;
  std::string stream;

  libdeflate_compressor& compressor(int level) {
    Compressor& c = compressors[level];
    if (!c) c.reset(libdeflate_alloc_compressor(level));
    if (!c) throw Error("libdeflate: cannot allocate a level-" + std::to_string(level) + " compressor (out of memory)");
    return *c;
  }
};

Encoder& thread_encoder() {
  thread_local Encoder encoder;
  return encoder;
}

void put_u32(std::string& out, uint32_t v) {
  const std::array<char, 4> b = {static_cast<char>(v >> 24), static_cast<char>(v >> 16),
                                 static_cast<char>(v >> 8), static_cast<char>(v)};
  out.append(b.data(), b.size());
}

// length, type, data, CRC-32 of type and data (PNG specification §5.3).
void put_chunk(std::string& out, const char (&type)[5], std::string_view data) {
  put_u32(out, static_cast<uint32_t>(data.size()));
  const size_t type_at = out.size();
  out.append(type, 4);
  out.append(data);
  put_u32(out, libdeflate_crc32(0, out.data() + type_at, 4 + data.size()));
}

std::string header_data(int width, int height, int bit_depth) {
  std::string ihdr;
  put_u32(ihdr, static_cast<uint32_t>(width));
  put_u32(ihdr, static_cast<uint32_t>(height));
  // bit depth, colour type 0 (grey), compression 0, filter method 0, no interlace
  ihdr += {static_cast<char>(bit_depth), 0, 0, 0, 0};
  return ihdr;
}

// The Paeth predictor (PNG specification §9.4).
uint8_t paeth(uint8_t a, uint8_t b, uint8_t c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}

// One scanline's filter byte and filtered bytes; `above` is the previous row's raw bytes (zeros
// for the first row), `bpp` the bytes per pixel.
void filter_row(PngFilter filter, const uint8_t* row, const uint8_t* above, size_t n, size_t bpp, uint8_t* out) {
  *out++ = static_cast<uint8_t>(filter);
  switch (filter) {
    case PngFilter::kNone:
      std::copy(row, row + n, out);
      break;
    case PngFilter::kUp:
      for (size_t i = 0; i < n; ++i) out[i] = static_cast<uint8_t>(row[i] - above[i]);
      break;
    case PngFilter::kPaeth:
      for (size_t i = 0; i < n; ++i) {
        const uint8_t a = i >= bpp ? row[i - bpp] : 0, c = i >= bpp ? above[i - bpp] : 0;
        out[i] = static_cast<uint8_t>(row[i] - paeth(a, above[i], c));
      }
      break;
  }
}

// Every scanline as PNG stores it into `out`: big-endian samples, each row led by its filter byte.
void filter_scanlines(const cv::Mat& image, PngFilter filter, std::vector<uint8_t>& out) {
  const size_t bpp = image.elemSize1(), n = static_cast<size_t>(image.cols) * bpp;
  std::vector<uint8_t> raw(2 * n, 0);  // this row and the one above (zeros above the first)
  out.resize((n + 1) * static_cast<size_t>(image.rows));
  for (int v = 0; v < image.rows; ++v) {
    uint8_t* row = raw.data() + (v % 2) * n;
    const uint8_t* above = raw.data() + ((v + 1) % 2) * n;
    if (bpp == 1) {
      const uint8_t* p = image.ptr<uint8_t>(v);
      std::copy(p, p + n, row);
    } else {
      const uint16_t* p = image.ptr<uint16_t>(v);
      for (int u = 0; u < image.cols; ++u) {
        row[2 * u] = static_cast<uint8_t>(p[u] >> 8);
        row[2 * u + 1] = static_cast<uint8_t>(p[u]);
      }
    }
    filter_row(filter, row, above, n, bpp, out.data() + static_cast<size_t>(v) * (n + 1));
  }
}

// The zlib stream of `data` (RFC 1950), in the encoder's buffer.
std::string_view zlib_stream(Encoder& e, int level, const std::vector<uint8_t>& data) {
  libdeflate_compressor& c = e.compressor(level);
  e.stream.resize(libdeflate_zlib_compress_bound(&c, data.size()));
  const size_t size = libdeflate_zlib_compress(&c, data.data(), data.size(), e.stream.data(), e.stream.size());
  if (size == 0) throw Error("libdeflate: zlib stream larger than its own bound, expected it to fit");
  return std::string_view(e.stream.data(), size);
}

}  // namespace

std::string encode_grey_png(const cv::Mat& image, const std::string& what, const PngEncoding& encoding) {
  if (image.empty() || image.channels() != 1 || (image.depth() != CV_8U && image.depth() != CV_16U))
    throw Error(what + ": " + std::to_string(image.cols) + "x" + std::to_string(image.rows) + " image of type " +
                std::to_string(image.type()) + ", expected a non-empty 8- or 16-bit single-channel image");
  if (encoding.level < 0 || encoding.level > kMaxLevel)
    throw Error(what + ": PNG compression level " + std::to_string(encoding.level) + ", expected 0 .. 12");
  Encoder& encoder = thread_encoder();
  filter_scanlines(image, encoding.filter, encoder.scanlines);
  const std::string_view idat = zlib_stream(encoder, encoding.level, encoder.scanlines);
  std::string png("\x89PNG\r\n\x1a\n", 8);
  png.reserve(8 + 25 + idat.size() + 12 + 12);
  put_chunk(png, "IHDR", header_data(image.cols, image.rows, static_cast<int>(8 * image.elemSize1())));
  put_chunk(png, "IDAT", idat);
  put_chunk(png, "IEND", {});
  return png;
}

}  // namespace handforge::render
