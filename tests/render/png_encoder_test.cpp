// The libdeflate PNG encoder (render/image/png_encoder.h): its files are PNGs that OpenImageIO (the
// project's reader), OpenCV and Pillow decode to the written pixels, for 8 and 16 bit, odd sizes,
// all-zero and random images, every row filter and compression levels 0-2.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <fstream>
#include <random>

#include "core/atomic_file.h"
#include "render/image/image_io.h"
#include "render/image/png_encoder.h"
#include "tests/support/cli.h"
#include "tests/support/error_of.h"

namespace handforge::render {
namespace {

using handforge::testing::TempDir;

struct Case {
  std::string name;
  cv::Mat image;
  PngEncoding encoding;
};

// Random samples over the whole range (both bytes of a 16-bit sample vary, so a byte-order or
// filter error changes pixels), zeros, and a generator-like image: zero background, a smooth blob.
cv::Mat make_image(int depth, cv::Size size, const std::string& content, uint32_t seed) {
  cv::Mat m = cv::Mat::zeros(size, CV_MAKETYPE(depth, 1));
  std::mt19937 rng(seed);
  const int top = depth == CV_16U ? 65535 : 255;
  std::uniform_int_distribution<int> any(0, top);
  for (int v = 0; v < m.rows; ++v)
    for (int u = 0; u < m.cols; ++u) {
      int value = 0;
      if (content == "random") value = any(rng);
      if (content == "blob" && std::hypot(u - m.cols / 2.0, v - m.rows / 2.0) < m.rows / 3.0)
        value = std::min(top, 300 + u + 2 * v);
      if (depth == CV_16U)
        m.at<uint16_t>(v, u) = static_cast<uint16_t>(value);
      else
        m.at<uint8_t>(v, u) = static_cast<uint8_t>(value);
    }
  return m;
}

std::vector<Case> cases() {
  std::vector<Case> out;
  uint32_t seed = 1;
  for (int depth : {CV_8U, CV_16U})
    for (cv::Size size : {cv::Size(1, 1), cv::Size(7, 3), cv::Size(321, 241), cv::Size(320, 240)})
      for (const char* content : {"zero", "random", "blob"})
        for (PngFilter filter : {PngFilter::kNone, PngFilter::kUp, PngFilter::kPaeth})
          for (int level : {0, 1, 2}) {  // 0: stored blocks, more than one above 64 KB
            const std::string name = std::to_string(depth == CV_16U ? 16 : 8) + "bit_" + std::to_string(size.width) +
                                     "x" + std::to_string(size.height) + "_" + content + "_filter" +
                                     std::to_string(static_cast<int>(filter)) + "_level" + std::to_string(level);
            out.push_back({name, make_image(depth, size, content, seed++), {filter, level}});
          }
  return out;
}

bool same_pixels(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a != b) == 0;
}

TEST(PngEncoder, OpenImageIoAndOpenCvReadTheWrittenPixels) {
  TempDir tmp;
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const std::string path = tmp / (c.name + ".png");
    write_file_atomic(path, encode_grey_png(c.image, path, c.encoding));
    // The project's reader (OpenImageIO): labels as they are, depth in m from mm.
    if (c.image.depth() == CV_8U) {
      EXPECT_TRUE(same_pixels(read_label_png(path), c.image));
    } else {
      cv::Mat mm;
      read_depth_png(path).convertTo(mm, CV_16U, 1000.0);  // mm / 1000 in float, rounded back
      EXPECT_TRUE(same_pixels(mm, c.image));
    }
    EXPECT_TRUE(same_pixels(cv::imread(path, cv::IMREAD_UNCHANGED), c.image));
  }
}

TEST(PngEncoder, PillowReadsTheWrittenPixels) {
  TempDir tmp;
  for (const Case& c : cases()) {
    write_file_atomic(tmp / (c.name + ".png"), encode_grey_png(c.image, c.name, c.encoding));
    const cv::Mat flat = c.image.clone();
    write_file_atomic(tmp / (c.name + ".raw"),
                      std::string_view(reinterpret_cast<const char*>(flat.data), flat.total() * flat.elemSize()));
    write_file_atomic(tmp / (c.name + ".txt"), std::to_string(8 * c.image.elemSize1()) + " " +
                                                   std::to_string(c.image.cols) + " " + std::to_string(c.image.rows));
  }
  // Debian's interpreter by name, as the Python package's tests (tests/CMakeLists.txt).
  const std::string command = "/usr/bin/python3 " HANDFORGE_SOURCE_DIR "/tests/render/png_pixels_pil.py " + tmp.path.string();
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
}

TEST(PngEncoder, FiltersChangeTheBytesNotThePixels) {
  const cv::Mat image = make_image(CV_16U, {320, 240}, "blob", 7);
  const std::string none = encode_grey_png(image, "x", {PngFilter::kNone});
  const std::string up = encode_grey_png(image, "x", {PngFilter::kUp});
  const std::string paeth = encode_grey_png(image, "x", {PngFilter::kPaeth});
  EXPECT_NE(none, up);
  EXPECT_NE(none, paeth);
  // The same input gives the same bytes (thread-local buffers carry nothing over).
  EXPECT_EQ(encode_grey_png(image, "x", {PngFilter::kPaeth}), paeth);
  const std::vector<uint8_t> bytes(none.begin(), none.end());
  EXPECT_TRUE(same_pixels(cv::imdecode(bytes, cv::IMREAD_UNCHANGED), image));
}

TEST(PngEncoder, RefusesOtherImageTypesNamingTheFile) {
  const std::string e = handforge::testing::error_of(
      [] { encode_grey_png(cv::Mat1f(2, 2, 0.5f), "depth/000001.png"); });
  EXPECT_NE(e.find("depth/000001.png: 2x2 image"), std::string::npos) << e;
  EXPECT_NE(e.find("expected a non-empty 8- or 16-bit single-channel image"), std::string::npos) << e;
  EXPECT_NE(handforge::testing::error_of([] { encode_grey_png(cv::Mat(), "label.png"); }), "");
  EXPECT_EQ(handforge::testing::error_of([] { encode_grey_png(cv::Mat1b(2, 2), "label.png", {PngFilter::kNone, 13}); }),
            "label.png: PNG compression level 13, expected 0 .. 12");
  EXPECT_NE(handforge::testing::error_of([] { encode_grey_png(cv::Mat3b(2, 2), "rgb.png"); }), "");
}

}  // namespace
}  // namespace handforge::render
