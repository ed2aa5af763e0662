// Bad input to `handforge dataset import / export` (docs/design.md §3 "Errors"): one line naming the file
// (and line), a non-zero exit, and no partial output.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "generator/dataset/dataset_verify.h"
#include "render/image/image_io.h"
#include "tests/generator/formats_support.h"

namespace handforge::generator {
namespace {

namespace fs = std::filesystem;
using namespace handforge::generator::testing;


void write(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

std::string import_cmd(const std::string& src, const std::string& format, const std::string& out) {
  return "dataset import " + src + " --format " + format + " --out " + out + " --quiet";
}

TEST(FormatsErrors, IcvlBadFilesAndLabelLines) {
  TempDir tmp;
  generate_small(tmp / "g", "icvl", 4);
  export_to(tmp / "g", "icvl", tmp / "e");
  const std::string out = tmp / "i";
  const std::string png = tmp / "e/Depth/00000002.png", labels = tmp / "e/labels.txt";
  const std::string png_bytes = slurp(png), label_bytes = slurp(labels);

  // A truncated PNG: named, and no dataset left behind (the first frames were already written).
  write(png, png_bytes.substr(0, png_bytes.size() / 2));
  expect_error(run_cli(import_cmd(tmp / "e", "icvl", out)), "Depth/00000002.png: truncated PNG");
  EXPECT_FALSE(fs::exists(out));
  write(png, png_bytes);

  // An 8-bit PNG where ICVL has 16-bit millimetres.
  render::write_label_png(png, cv::Mat1b(240, 320, uint8_t(7)));
  expect_error(run_cli(import_cmd(tmp / "e", "icvl", out)), "00000002.png: 8-bit image of PNG colour type 0, expected 16-bit");
  EXPECT_FALSE(fs::exists(out));
  write(png, png_bytes);

  // A labels line that lost a value, and one with a word in it.
  std::string lines = label_bytes;
  size_t third = 0;
  for (int n = 0; n < 2; ++n) third = lines.find('\n', third) + 1;
  const size_t last_space = lines.find('\n', third);
  write(labels, lines.substr(0, lines.rfind(' ', last_space)) + lines.substr(last_space));
  expect_error(run_cli(import_cmd(tmp / "e", "icvl", out)), "labels.txt:3: 47 values after the file name, expected 48");
  EXPECT_FALSE(fs::exists(out));
  const size_t space = lines.find(' ', third);
  write(labels, lines.substr(0, space + 1) + "abc" + lines.substr(lines.find(' ', space + 1)));
  expect_error(run_cli(import_cmd(tmp / "e", "icvl", out)), "labels.txt:3: joint 1 u: 'abc' is not a number");
  write(labels, label_bytes);

  // Repaired: imports, and an existing empty --out is fine.
  fs::create_directories(out);
  EXPECT_EQ(run_cli(import_cmd(tmp / "e", "icvl", out)).exit_code, 0);
  EXPECT_EQ(verify_dataset(out).frames, 4u);
}

TEST(FormatsErrors, MsraTruncatedBinAndJointLines) {
  TempDir tmp;
  generate_small(tmp / "g", "msra", 3);
  export_to(tmp / "g", "msra", tmp / "e");
  const std::string out = tmp / "i", bin = tmp / "e/P0/1/000001_depth.bin", joint = tmp / "e/P0/1/joint.txt";
  const std::string bin_bytes = slurp(bin), joint_bytes = slurp(joint);
  write(bin, bin_bytes.substr(0, bin_bytes.size() - 10));
  expect_error(run_cli(import_cmd(tmp / "e", "msra", out)), "P0/1/000001_depth.bin: " + std::to_string(bin_bytes.size() - 10) + " bytes, expected 24 + 4 x");
  EXPECT_FALSE(fs::exists(out));
  write(bin, bin_bytes.substr(0, 10));
  expect_error(run_cli(import_cmd(tmp / "e", "msra", out)), "000001_depth.bin: 10 bytes, expected a 24-byte header");
  write(bin, bin_bytes);
  write(joint, joint_bytes.substr(0, joint_bytes.size() - 1) + " 1.5\n");
  expect_error(run_cli(import_cmd(tmp / "e", "msra", out)), "joint.txt:4: 64 values, expected 63");
  write(joint, "4\n" + joint_bytes.substr(2));
  expect_error(run_cli(import_cmd(tmp / "e", "msra", out)), "joint.txt:1: frame count 4, but the folder has 3");
  write(joint, "1e30\n" + joint_bytes.substr(2));  // a float, but no size_t holds it (a fuzz finding under UBSan)
  expect_error(run_cli(import_cmd(tmp / "e", "msra", out)), "joint.txt:1: frame count 1e30, but the folder has 3");
  EXPECT_FALSE(fs::exists(out));
  write(joint, joint_bytes);
  EXPECT_EQ(run_cli(import_cmd(tmp / "e", "msra", out)).exit_code, 0);
}

TEST(FormatsErrors, NyuWrongPixelFormatAndUnknownFormat) {
  TempDir tmp;
  fs::create_directories(tmp / "n");
  // A 16-bit greyscale PNG where NYU has 8-bit RGB.
  write_depth_png_mm(tmp / "n/depth_1_0000001.png", cv::Mat_<uint16_t>(480, 640, uint16_t(500)));
  expect_error(run_cli(import_cmd(tmp / "n", "nyu", tmp / "i")), "depth_1_0000001.png: 16-bit image of PNG colour type 0, expected 8-bit RGB");
  EXPECT_FALSE(fs::exists(tmp / "i"));
  expect_error(run_cli(import_cmd(tmp / "n", "kinect", tmp / "i")), "--format 'kinect': unknown, expected icvl, nyu, msra or hands2017");
  expect_error(run_cli(import_cmd(tmp / "missing", "icvl", tmp / "i")), "missing/Depth: no such folder");
}

TEST(FormatsErrors, ExportRefusesAnotherCameraAndExistingOutput) {
  TempDir tmp;
  generate_small(tmp / "g", "icvl", 2);
  expect_error(run_cli("dataset export " + tmp / "g" + " --format msra --out " + tmp / "m"),
               "camera 320x240 fx 240.99 fy 240.96 cx 160 cy 120, but the msra layout is 320x240 fx 241.42");
  EXPECT_FALSE(fs::exists(tmp / "m") || fs::exists(tmp / "m.partial"));
  expect_error(run_cli("dataset export " + tmp / "g" + " --format nyu --out " + tmp / "m"), "but the nyu layout is 640x480");
  fs::create_directories(tmp / "full");
  write(tmp / "full/keep.txt", "mine");
  expect_error(run_cli("dataset export " + tmp / "g" + " --format icvl --out " + tmp / "full"), "exists and is not an empty folder");
  EXPECT_EQ(slurp(tmp / "full/keep.txt"), "mine");
  expect_error(run_cli("dataset export " + tmp / "g" + " --format icvl --depth blurry --out " + tmp / "x"), "--depth 'blurry'");
  const CliResult ok = run_cli("dataset export " + tmp / "g" + " --format icvl --depth clean --out " + tmp / "x");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("exported 2 frames"), std::string::npos) << ok.out;
}

}  // namespace
}  // namespace handforge::generator
