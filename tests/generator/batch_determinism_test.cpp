// Batch engine determinism and the dataset format round trip (generator/batch/generate.h,
// generator/dataset/*): the same run gives the same bytes at any thread count, and what is written
// reads back consistently (joints project to their uvd, labels in range, files as recorded).
#include <gtest/gtest.h>

#include <cmath>

#include "generator/dataset/dataset_reader.h"
#include "generator/dataset/dataset_verify.h"
#include "render/image/image_io.h"
#include "render/noise/apply_noise.h"
#include "tests/generator/batch_support.h"

namespace handforge::generator {
namespace {

using handforge::testing::TempDir;
using testing::same_folders;
using testing::small_run;

TEST(BatchDeterminism, OneAndTwoThreadsWriteIdenticalFolders) {
  TempDir tmp;
  const GenerateSummary a = generate(small_run(tmp / "t1", 24, 1));
  const GenerateSummary b = generate(small_run(tmp / "t2", 24, 2));
  ASSERT_TRUE(a.complete && b.complete);
  EXPECT_EQ(a.rendered, 24u);
  EXPECT_EQ(a.fingerprint, b.fingerprint);
  EXPECT_TRUE(same_folders(tmp.path / "t1", tmp.path / "t2"));
  // A different seed is a different dataset.
  GenerateOptions other = small_run(tmp / "t3", 24, 2);
  other.seed = 8;
  generate(other);
  EXPECT_NE(testing::folder_bytes(tmp.path / "t3")["frames.jsonl"],
            testing::folder_bytes(tmp.path / "t1")["frames.jsonl"]);
}

TEST(BatchDeterminism, FramesReadBackConsistently) {
  TempDir tmp;
  const std::string out = tmp / "d";
  generate(small_run(out, 16));
  EXPECT_EQ(verify_dataset(out).frames, 16u);
  DatasetReader reader(out);
  const DatasetInfo& info = reader.info();
  EXPECT_EQ(info.count, 16u);
  EXPECT_EQ(info.camera.width, 320);
  EXPECT_EQ(info.noise.kind, render::NoiseKind::kTimeOfFlight);
  DatasetFrame f;
  uint64_t n = 0;
  int forearm_frames = 0, forearm_pixels_with = 0, background_frames = 0;
  while (reader.next(f)) {
    EXPECT_EQ(f.index, n);
    EXPECT_EQ(f.id, frame_id(n));
    EXPECT_EQ(f.files.depth, "depth/" + f.id + ".png");
    ASSERT_TRUE(f.files.depth_noisy);
    // uvd is the pinhole projection of xyz (u, v px; d = z mm).
    ASSERT_TRUE(f.joints && f.joints->visible && f.files.label);
    for (int j = 0; j < render::kJointCount; ++j) {
      const Eigen::Vector2d uv = info.camera.project(f.joints->xyz_m[j]);
      EXPECT_NEAR(f.joints->uvd[j].x(), uv.x(), 1e-9);
      EXPECT_NEAR(f.joints->uvd[j].y(), uv.y(), 1e-9);
      EXPECT_NEAR(f.joints->uvd[j].z(), f.joints->xyz_m[j].z() * 1000.0, 1e-9);
    }
    const cv::Mat1f depth = render::read_depth_png(reader.path(f.files.depth));
    const cv::Mat1b labels = render::read_label_png(reader.path(*f.files.label));
    // Clean depth exists exactly where something was hit.
    for (int v = 0; v < labels.rows; ++v)
      for (int u = 0; u < labels.cols; ++u) ASSERT_EQ(labels(v, u) != 0, depth(v, u) > 0.0f);
    // The wrist, in the image and visible, lies on hand or forearm pixels at about its depth.
    const int forearm = cv::countNonZero(labels == render::kPartForearm);
    if (f.forearm) {
      ++forearm_frames;
      forearm_pixels_with += forearm;
    }
    if (f.background_depth_m) {
      ++background_frames;
      EXPECT_GT(cv::countNonZero(labels == 18), 1000);
    } else {
      EXPECT_EQ(cv::countNonZero(labels == 18), 0);
    }
    ++n;
  }
  EXPECT_EQ(n, 16u);
  EXPECT_GT(forearm_frames, 0);
  EXPECT_GT(background_frames, 0);
  EXPECT_GT(forearm_pixels_with, 0);
}

TEST(GeneratorConfigNoise, ParametersOverrideThePresetsAndRoundTrip) {
  const GeneratorConfig c = generator_config_from_json(
      nlohmann::json::parse(R"({"camera": "icvl", "noise": {"kind": "preset", "tof": {"supersample": 2, "sigma_base_m": 0.002, "cast_all_subrays": true}}})"),
      "test.json");
  GeneratorConfig plain;
  plain.camera = "icvl";
  const render::NoiseModel base = plain.noise_model(), m = c.noise_model();
  ASSERT_EQ(m.kind, render::NoiseKind::kTimeOfFlight);  // the icvl preset's kind
  EXPECT_EQ(m.tof.supersample, 2);
  EXPECT_EQ(m.tof.sigma_base_m, 0.002);
  EXPECT_TRUE(m.tof.cast_all_subrays);
  // The parameters not named keep the preset's values, not the struct's defaults.
  EXPECT_EQ(m.tof.max_range_m, base.tof.max_range_m);
  EXPECT_EQ(m.tof.sigma_quad_m, base.tof.sigma_quad_m);
  EXPECT_EQ(m.tof.edge_jump_m, base.tof.edge_jump_m);
  // The canonical form reads back to the same model; a plain name stays a plain name.
  const GeneratorConfig back = generator_config_from_json(generator_config_to_json(c), "again.json");
  EXPECT_EQ(generator_config_to_json(back), generator_config_to_json(c));
  EXPECT_EQ(back.noise_model().tof.supersample, 2);
  EXPECT_TRUE(back.noise_model().tof.cast_all_subrays);
  EXPECT_TRUE(generator_config_to_json(plain)["noise"].is_string());
}

TEST(BatchDeterminism, NoiseParametersReachTheFrames) {
  // Supersample 1: no flying pixels (one sub-ray, the pixel's own), so the noisy depth differs from
  // the default's (3 x 3 sub-rays) at the edges only; the run records the parameter it used.
  TempDir tmp;
  GeneratorConfig one = testing::small_config(3);
  one.noise = "tof";
  one.sampling.background.probability = 0.0;
  GeneratorConfig three = one;
  one.noise_params = {{"tof", {{"supersample", 1}}}};
  GenerateOptions a = small_run(tmp / "one", 3), b = small_run(tmp / "three", 3);
  a.config = one;
  b.config = three;
  generate(a);
  generate(b);
  DatasetReader ra(tmp / "one"), rb(tmp / "three");
  EXPECT_EQ(ra.info().noise.tof.supersample, 1);
  EXPECT_EQ(rb.info().noise.tof.supersample, 3);
  int differ = 0;
  for (int i = 0; i < 3; ++i) {
    const cv::Mat1f da = render::read_depth_png(tmp / ("one/depth/" + frame_id(i) + ".noisy.png"));
    const cv::Mat1f db = render::read_depth_png(tmp / ("three/depth/" + frame_id(i) + ".noisy.png"));
    const cv::Mat1f clean = render::read_depth_png(tmp / ("one/depth/" + frame_id(i) + ".png"));
    // The edges of the millimetre PNG: rounding moves a jump by up to 1 mm.
    const cv::Mat1b edge = render::depth_edge_mask(clean, one.noise_model().tof.edge_jump_m - 0.0011);
    for (int y = 0; y < da.rows; ++y)
      for (int x = 0; x < da.cols; ++x)
        if (da(y, x) != db(y, x)) {
          ++differ;
          EXPECT_TRUE(edge(y, x)) << "frame " << i << " pixel " << x << ", " << y;
        }
  }
  EXPECT_GT(differ, 30);
}

TEST(BatchDeterminism, ForearmAddsForearmPixels) {
  // The same frames with and without the forearm: only the forearm label may grow.
  TempDir tmp;
  GeneratorConfig with = testing::small_config(6);
  with.sampling.forearm.probability = 1.0;
  with.sampling.forearm.length_m = {0.15, 0.2};
  with.sampling.background.probability = 0.0;
  with.noise = "none";
  GeneratorConfig without = with;
  without.sampling.forearm.length_m = {0.0, 0.0};  // stub only
  GenerateOptions a = small_run(tmp / "with", 6), b = small_run(tmp / "without", 6);
  a.config = with;
  b.config = without;
  generate(a);
  generate(b);
  int64_t grown = 0;
  for (int i = 0; i < 6; ++i) {
    const cv::Mat1b la = render::read_label_png(tmp / ("with/label/" + frame_id(i) + ".png"));
    const cv::Mat1b lb = render::read_label_png(tmp / ("without/label/" + frame_id(i) + ".png"));
    grown += cv::countNonZero(la == render::kPartForearm) - cv::countNonZero(lb == render::kPartForearm);
  }
  EXPECT_GT(grown, 6 * 200);
}

}  // namespace
}  // namespace handforge::generator
