// The HANDS 2017 / BigHand2.2M layout (docs/formats.md "HANDS 2017"): export -> import -> export is
// byte-exact, a folder laid out as the challenge distributes it imports with its joint order and
// camera, and bad input is one line naming the file and line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "generator/dataset/dataset_verify.h"
#include "generator/formats/text_numbers.h"
#include "render/hand/joint_sets.h"
#include "render/sensor/camera_presets.h"
#include "tests/generator/formats_support.h"

namespace handforge::generator {
namespace {

namespace fs = std::filesystem;
using namespace handforge::generator::testing;

// hands21 file position -> canonical joint (the challenge's order: wrist, five MCPs, then PIP, DIP,
// TIP per finger; the thumb's MCP / PIP / DIP are its CMC / MCP / IP).
constexpr int kHandsToCanonical[21] = {0, 1, 5, 9, 13, 17, 2, 3, 4, 6, 7, 8, 10, 11, 12, 14, 15, 16, 18, 19, 20};

void write_text(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

TEST(FormatsHands2017, ExportImportExportIsByteExact) {
  TempDir tmp;
  const std::string g = tmp / "g", e1 = tmp / "e1", i1 = tmp / "i1", e2 = tmp / "e2";
  generate_small(g, "hands2017", 6);
  const ExportSummary s = export_to(g, "hands2017", e1);
  EXPECT_EQ(s.frames, 6u);
  ASSERT_TRUE(s.joints);
  EXPECT_EQ(s.label_files, std::vector<std::string>{"Training_Annotation.txt"});
  const auto generated = read_frames(g);
  const render::CameraIntrinsics& k = render::camera_preset("hands2017").intrinsics;

  // The annotation: image name, then 21 x "x y z" mm in the camera frame, in hands21 order.
  const auto lines = lines_of(e1 + "/Training_Annotation.txt");
  ASSERT_EQ(lines.size(), 6u);
  for (size_t i = 0; i < lines.size(); ++i) {
    const auto fields = split_fields(lines[i]);
    ASSERT_EQ(fields.size(), 64u);
    EXPECT_EQ(std::string(fields[0]), "image_D0000000" + std::to_string(i + 1) + ".png");
    EXPECT_EQ(lines[i].find(' '), std::string::npos) << "fields are tab-separated";
    for (int j = 0; j < 21; ++j)
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(parse_number(fields[1 + 3 * j + c], "test"), 1000 * generated[i].joints->xyz_m[kHandsToCanonical[j]][c], 1e-3);
    EXPECT_TRUE(same_image(depth_mm(g, *generated[i].files.depth_noisy, k),
                           depth_mm(e1, "images/" + std::string(fields[0]), k)));
  }

  const ImportSummary im = import_from(e1, "hands2017", i1);
  EXPECT_TRUE(im.complete && im.joints);
  EXPECT_EQ(verify_dataset(i1).frames, 6u);
  const DatasetInfo info = read_dataset_info(i1 + "/dataset.json");
  EXPECT_EQ(info.source, "imported:hands2017");
  EXPECT_EQ(info.camera, k);
  const auto imported = read_frames(i1);
  for (size_t i = 0; i < imported.size(); ++i) {
    EXPECT_EQ(imported[i].source->file, "images/image_D0000000" + std::to_string(i + 1) + ".png");
    EXPECT_EQ(imported[i].source->joint_set, "hands21");
    for (int j = 0; j < render::kJointCount; ++j)
      EXPECT_LT((imported[i].joints->xyz_m[j] - generated[i].joints->xyz_m[j]).norm(), 1e-5) << i << " " << j;
  }
  export_to(i1, "hands2017", e2);
  EXPECT_TRUE(same_folders(e1, e2));
}

// Two frames as the challenge's training folder has them: images/image_D%08d.png from 1, and an
// annotation whose numbers are separated by tabs and padding spaces.
void write_distributed_folder(const std::string& dir, std::vector<std::vector<double>>& joints_mm) {
  const render::CameraIntrinsics& k = render::camera_preset("hands2017").intrinsics;
  fs::create_directories(dir + "/images");
  std::ofstream annotation(dir + "/Training_Annotation.txt", std::ios::binary);
  for (int n = 1; n <= 2; ++n) {
    cv::Mat_<uint16_t> depth(k.height, k.width, uint16_t(0));
    depth(cv::Rect(300, 200, 40, 60)).setTo(400 + n);
    const std::string name = "image_D0000000" + std::to_string(n) + ".png";
    write_depth_png_mm(dir + "/images/" + name, depth);
    std::vector<double> xyz;
    annotation << name;
    for (int j = 0; j < 21; ++j)
      for (int c = 0; c < 3; ++c) {
        const double v = c == 2 ? 400.0 + j + 0.25 * n : (c == 0 ? -30.5 : 12.75) + 3 * j;
        xyz.push_back(v);
        annotation << "\t " << v;
      }
    annotation << "\n";
    joints_mm.push_back(xyz);
  }
}

TEST(FormatsHands2017, ImportsTheFolderAsTheChallengeDistributesIt) {
  TempDir tmp;
  std::vector<std::vector<double>> joints_mm;
  write_distributed_folder(tmp / "training", joints_mm);
  const ImportSummary s = import_from(tmp / "training", "hands2017", tmp / "i");
  EXPECT_TRUE(s.complete && s.joints);
  EXPECT_EQ(verify_dataset(tmp / "i").frames, 2u);
  const render::CameraIntrinsics& k = render::camera_preset("hands2017").intrinsics;
  EXPECT_EQ(k, (render::CameraIntrinsics{640, 480, 475.065948, 475.065857, 315.944855, 245.287079}));
  const auto frames = read_frames(tmp / "i");
  ASSERT_EQ(frames.size(), 2u);
  for (int n = 0; n < 2; ++n) {
    const DatasetFrame& f = frames[n];
    EXPECT_EQ(f.source->file, "images/image_D0000000" + std::to_string(n + 1) + ".png");
    EXPECT_EQ(depth_mm(tmp / "i", f.files.depth, k)(210, 310), 401 + n);
    for (int j = 0; j < 21; ++j) {
      const Eigen::Vector3d want(joints_mm[n][3 * j], joints_mm[n][3 * j + 1], joints_mm[n][3 * j + 2]);
      EXPECT_LT((f.joints->xyz_m[kHandsToCanonical[j]] - want / 1000).norm(), 1e-9) << "file joint " << j;
      const Eigen::Vector2d uv = k.project(want / 1000);
      EXPECT_NEAR(f.joints->uvd[kHandsToCanonical[j]].x(), uv.x(), 1e-9);
    }
  }
  // Without the annotation: every PNG in images/, in name order, without joints.
  fs::remove(tmp / "training/Training_Annotation.txt");
  const ImportSummary bare = import_from(tmp / "training", "hands2017", tmp / "bare");
  EXPECT_FALSE(bare.joints);
  EXPECT_EQ(verify_dataset(tmp / "bare").frames, 2u);
}

TEST(FormatsHands2017, MissingImageAndWrongLengthLineNameTheFileAndLine) {
  TempDir tmp;
  generate_small(tmp / "g", "hands2017", 3);
  export_to(tmp / "g", "hands2017", tmp / "e");
  const std::string annotation = tmp / "e/Training_Annotation.txt", out = tmp / "i";
  const std::string bytes = slurp(annotation);
  const std::string cmd = "dataset import " + std::string(tmp / "e") + " --format hands2017 --out " + out + " --quiet";

  const std::string png = tmp / "e/images/image_D00000002.png";
  fs::rename(png, png + ".away");
  expect_error(run_cli(cmd), "Training_Annotation.txt:2: " + png + ": no such file");
  EXPECT_FALSE(fs::exists(out));
  fs::rename(png + ".away", png);

  const size_t third = bytes.find('\n', bytes.find('\n') + 1) + 1, end = bytes.find('\n', third);
  write_text(annotation, bytes.substr(0, bytes.rfind('\t', end)) + bytes.substr(end));
  expect_error(run_cli(cmd), "Training_Annotation.txt:3: 62 values after the file name, expected 63 (21 joints x y z)");
  EXPECT_FALSE(fs::exists(out));

  write_text(annotation, bytes);
  EXPECT_EQ(run_cli(cmd).exit_code, 0);
  EXPECT_EQ(verify_dataset(out).frames, 3u);
}

}  // namespace
}  // namespace handforge::generator
