// Image files: exact round trips, and one clear line for every bad file.
#include <gtest/gtest.h>

#include "tests/support/error_of.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <unistd.h>

#include "core/error.h"
#include "render/image/image_io.h"
#include "render/image/preview.h"

namespace handforge::render {
namespace {

namespace fs = std::filesystem;

class ImageIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("handforge_image_io_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

using handforge::testing::error_of;

cv::Mat1f random_depth(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> z(0.2f, 3.0f);
  cv::Mat1f d(h, w);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) d(v, u) = (u + v) % 7 == 0 ? 0.0f : z(rng);
  return d;
}

bool no_tmp_left(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".tmp") return false;
  return true;
}

TEST_F(ImageIo, DepthPngRoundTripsAtMillimetrePrecision) {
  cv::Mat1f depth = random_depth(37, 23, 1);
  depth(0, 1) = 70.0f;       // beyond 65.535 m: clamps
  depth(0, 2) = 0.0001f;     // positive but below 0.5 mm: stays a return (1 mm)
  depth(0, 3) = 1.2345f;     // exactly half a mm: rounds to nearest (1.2345 is 1.23449993 in float)
  write_depth_png(path("d.png"), depth);
  EXPECT_TRUE(no_tmp_left(dir_));
  const cv::Mat1f back = read_depth_png(path("d.png"));
  ASSERT_EQ(back.size(), depth.size());
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      const float d = depth(v, u);
      if (d == 0.0f) {
        ASSERT_EQ(back(v, u), 0.0f);
      } else if (d > 65.535f) {
        ASSERT_FLOAT_EQ(back(v, u), 65.535f);
      } else if (d < 0.0005f) {
        ASSERT_FLOAT_EQ(back(v, u), 0.001f);
      } else {
        ASSERT_NEAR(back(v, u), d, 0.0005f + 1e-6f);
        ASSERT_EQ(std::lround(back(v, u) * 1000.0), std::lround(d * 1000.0));
      }
    }
  // A second round trip is exact.
  write_depth_png(path("d2.png"), back);
  const cv::Mat1f again = read_depth_png(path("d2.png"));
  EXPECT_EQ(cv::norm(again, back, cv::NORM_INF), 0.0);
}

// The vectorised conversion against its definition: round(z * 1000) clamped to 1..65535, 0 = missing,
// on random depths and on the floats next to every half millimetre up to 2 m.
TEST_F(ImageIo, DepthToMillimetresEqualsRoundedMillimetres) {
  std::vector<float> zs = {0.0f, 1e-30f, 0.0004f, 0.0005f, 0.0015f, 65.535f, 65.5355f, 70.0f, 3e38f};
  for (int k = 0; k < 2000; ++k) {
    const float half = static_cast<float>((k + 0.5) / 1000.0);
    zs.insert(zs.end(), {std::nextafter(half, 0.0f), half, std::nextafter(half, 10.0f)});
  }
  std::mt19937 gen(4);
  std::uniform_real_distribution<float> any(0.0f, 80.0f);
  for (int i = 0; i < 20000; ++i) zs.push_back(any(gen));
  const cv::Mat1f depth(1, static_cast<int>(zs.size()), zs.data());
  const cv::Mat_<uint16_t> mm = depth_to_millimetres(depth, "test");
  for (size_t i = 0; i < zs.size(); ++i) {
    const double expected = zs[i] == 0.0f ? 0.0 : std::clamp(std::round(double(zs[i]) * 1000.0), 1.0, 65535.0);
    ASSERT_EQ(mm(0, static_cast<int>(i)), expected) << zs[i];
  }
  cv::Mat1f bad(2, 3, 1.0f);
  bad(1, 2) = INFINITY;
  EXPECT_NE(error_of([&] { depth_to_millimetres(bad, "x.png"); }).find("(2, 1)"), std::string::npos);
}

TEST_F(ImageIo, DepthPngRejectsNanAndNegative) {
  cv::Mat1f depth = random_depth(8, 8, 2);
  depth(3, 4) = NAN;
  std::string e = error_of([&] { write_depth_png(path("n.png"), depth); });
  EXPECT_NE(e.find("n.png"), std::string::npos);
  EXPECT_NE(e.find("(4, 3)"), std::string::npos);
  depth(3, 4) = -0.5f;
  EXPECT_THROW(write_depth_png(path("n.png"), depth), Error);
  EXPECT_FALSE(fs::exists(path("n.png")));
  EXPECT_TRUE(no_tmp_left(dir_));
}

TEST_F(ImageIo, LabelPngRoundTripsExactly) {
  cv::Mat1b labels(31, 17);
  for (int v = 0; v < labels.rows; ++v)
    for (int u = 0; u < labels.cols; ++u) labels(v, u) = static_cast<uint8_t>((u * 7 + v * 3) % 19);
  write_label_png(path("l.png"), labels);
  const cv::Mat1b back = read_label_png(path("l.png"));
  EXPECT_EQ(cv::norm(back, labels, cv::NORM_INF), 0.0);
}

TEST_F(ImageIo, ReadersRejectWrongBitDepthAndChannels) {
  write_label_png(path("depth.png"), cv::Mat1b(4, 4, uint8_t{3}));
  EXPECT_EQ(error_of([&] { read_depth_png(path("depth.png")); }),
            path("depth.png") + ": 8-bit image, expected 16-bit millimetres");
  write_depth_png(path("labels.png"), random_depth(4, 4, 3));
  EXPECT_EQ(error_of([&] { read_label_png(path("labels.png")); }),
            path("labels.png") + ": 16-bit image, expected 8-bit labels");
  write_rgb_png(path("rgb.png"), cv::Mat3b(4, 4, cv::Vec3b(1, 2, 3)));
  EXPECT_NE(error_of([&] { read_label_png(path("rgb.png")); }).find("3 channels"), std::string::npos);
  EXPECT_NE(error_of([&] { read_exr(path("rgb.png")); }).find("expected openexr"), std::string::npos);
  EXPECT_NE(error_of([&] { read_depth_png(path("missing.png")); }).find("no such file"), std::string::npos);
}

TEST_F(ImageIo, TruncatedAndCorruptFilesAreErrors) {
  write_depth_png(path("t.png"), random_depth(64, 48, 4));
  const auto size = fs::file_size(path("t.png"));
  fs::resize_file(path("t.png"), size / 2);
  std::string e = error_of([&] { read_depth_png(path("t.png")); });
  EXPECT_NE(e.find(path("t.png")), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);
  {
    std::ofstream junk(path("junk.png"), std::ios::binary);
    junk << "this is not a png at all";
  }
  e = error_of([&] { read_depth_png(path("junk.png")); });
  EXPECT_NE(e.find(path("junk.png")), std::string::npos) << e;

  ExrFrame frame;
  frame.camera = {32, 24, 30.0, 30.0, 16.0, 12.0};
  frame.depth = random_depth(32, 24, 5);
  frame.labels = cv::Mat1b(24, 32, uint8_t{4});
  frame.mask = cv::Mat1b(24, 32, uint8_t{255});
  write_exr(path("t.exr"), frame);
  fs::resize_file(path("t.exr"), fs::file_size(path("t.exr")) * 2 / 3);
  e = error_of([&] { read_exr(path("t.exr")); });
  EXPECT_NE(e.find(path("t.exr")), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);
}

TEST_F(ImageIo, UnwritablePathIsAnError) {
  const std::string bad = path("no_such_dir/sub/d.png");
  const std::string e = error_of([&] { write_depth_png(bad, random_depth(4, 4, 6)); });
  EXPECT_EQ(e.rfind(bad + ":", 0), 0u) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);
  EXPECT_THROW(write_label_png(bad, cv::Mat1b(4, 4, uint8_t{1})), Error);
}

TEST_F(ImageIo, ExrRoundTripIsBitExactWithIntrinsicsAndMetadata) {
  ExrFrame frame;
  frame.camera = {40, 30, 240.99, 240.96, 19.5, 14.25};
  frame.depth = random_depth(40, 30, 7);
  frame.depth(2, 2) = 0.123456789f;
  frame.labels.create(30, 40);
  frame.mask.create(30, 40);
  for (int v = 0; v < 30; ++v)
    for (int u = 0; u < 40; ++u) {
      frame.labels(v, u) = static_cast<uint8_t>((u + 2 * v) % 19);
      frame.mask(v, u) = frame.labels(v, u) >= 1 && frame.labels(v, u) <= 16 ? 255 : 0;
    }
  frame.frame_json = R"({"pose":{"translation_m":[0,0,0.5]},"note":"ü"})";
  write_exr(path("f.exr"), frame);
  EXPECT_TRUE(no_tmp_left(dir_));
  const ExrFrame back = read_exr(path("f.exr"));
  EXPECT_EQ(back.camera, frame.camera);
  EXPECT_EQ(back.frame_json, frame.frame_json);
  ASSERT_EQ(back.depth.size(), frame.depth.size());
  EXPECT_EQ(std::memcmp(back.depth.ptr(), frame.depth.ptr(), 40 * 30 * sizeof(float)), 0);
  EXPECT_EQ(cv::norm(back.labels, frame.labels, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(back.mask, frame.mask, cv::NORM_INF), 0.0);
}

TEST_F(ImageIo, ExrRejectsMismatchedSizes) {
  ExrFrame frame;
  frame.camera = {40, 30, 30.0, 30.0, 20.0, 15.0};
  frame.depth = random_depth(40, 30, 8);
  frame.labels = cv::Mat1b(29, 40, uint8_t{0});
  frame.mask = cv::Mat1b(30, 40, uint8_t{0});
  EXPECT_NE(error_of([&] { write_exr(path("s.exr"), frame); }).find("labels is 40x29"), std::string::npos);
}

TEST_F(ImageIo, PreviewHasThreePanelsWithPaletteLabels) {
  cv::Mat1f depth = cv::Mat1f::zeros(20, 30);
  cv::Mat1b labels = cv::Mat1b::zeros(20, 30);
  depth(cv::Rect(5, 5, 10, 10)) = 0.5f;
  labels(cv::Rect(5, 5, 10, 10)) = 7;
  std::array<Eigen::Vector2d, kJointCount> uv;
  std::array<bool, kJointCount> visible{};
  for (int j = 0; j < kJointCount; ++j) uv[j] = {10.0 + 0.5 * j, 10.0};
  uv[20] = {NAN, NAN};  // not drawn
  const cv::Mat3b p = make_preview(depth, labels, uv, visible);
  ASSERT_EQ(p.cols, 90);
  ASSERT_EQ(p.rows, 20);
  EXPECT_EQ(p(0, 0), cv::Vec3b(0, 0, 0));  // missing depth is black
  EXPECT_NE(p(7, 7), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(p(7, 30 + 7), cv::Vec3b(255, 210, 90));  // part 7 (I3) in kPartPalette
  write_preview_png(path("p.png"), depth, labels, uv, visible);
  EXPECT_TRUE(fs::exists(path("p.png")));
}

// A PNG whose header claims `width` x `height` pixels: a real 4x4 depth PNG with its IHDR rewritten
// (and its CRC-32 recomputed), so only the header lies.
void write_png_claiming(const std::string& path, uint32_t width, uint32_t height) {
  write_depth_png(path, cv::Mat1f(4, 4, 0.5f));
  std::ifstream in(path, std::ios::binary);
  std::string png((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  for (int k = 0; k < 4; ++k) {
    png[16 + k] = static_cast<char>(width >> (24 - 8 * k));
    png[20 + k] = static_cast<char>(height >> (24 - 8 * k));
  }
  uint32_t c = 0xffffffffu;
  for (size_t i = 12; i < 12 + 4 + 13; ++i) {  // chunk type and data of IHDR
    c ^= static_cast<unsigned char>(png[i]);
    for (int b = 0; b < 8; ++b) c = c & 1 ? 0xedb88320u ^ (c >> 1) : c >> 1;
  }
  c ^= 0xffffffffu;
  for (int k = 0; k < 4; ++k) png[29 + k] = static_cast<char>(c >> (24 - 8 * k));
  std::ofstream(path, std::ios::binary | std::ios::trunc) << png;
}

TEST_F(ImageIo, HeaderSizesAreCheckedBeforeDecoding) {
  const std::string huge = path("huge.png");
  write_png_claiming(huge, 20000, 20000);
  EXPECT_EQ(error_of([&] { read_depth_png(huge, cv::Size(320, 240)); }),
            huge + ": 20000x20000 image, expected the camera size 320x240");
  EXPECT_EQ(error_of([&] { read_depth_png(huge); }),
            huge + ": header says 20000x20000 pixels of 1 channels, expected at most 268435456 pixels of 1..4 channels");
  const std::string small = path("small.png");
  write_depth_png(small, cv::Mat1f(4, 4, 0.5f));
  EXPECT_EQ(error_of([&] { read_label_png(small, cv::Size(4, 3)); }), small + ": 4x4 image, expected the camera size 4x3");
  EXPECT_EQ(read_depth_png(small, cv::Size(4, 4)).rows, 4);
  // Not a regular file: refused before the decoder opens it.
  fs::create_symlink("/dev/zero", path("zero.png"));
  EXPECT_EQ(error_of([&] { read_depth_png(path("zero.png")); }), path("zero.png") + ": a character device, expected a regular file");
}

}  // namespace
}  // namespace handforge::render
