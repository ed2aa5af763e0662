// Clutter in the batch engine (generator/batch/generate.h): off, with or without the config
// section, a run writes exactly the bytes it wrote before clutter existed; on, the bytes do not
// depend on the thread count, and the objects show in the depth maps as non-hand pixels.
#include <gtest/gtest.h>

#include "generator/dataset/dataset_reader.h"
#include "generator/dataset/dataset_verify.h"
#include "render/image/image_io.h"
#include "render/raycast/ray_caster.h"
#include "tests/generator/batch_support.h"

namespace handforge::generator {
namespace {

using handforge::testing::TempDir;
using testing::same_folders;
using testing::small_run;

GenerateOptions clutter_run(const std::string& out, int threads, double probability = 1.0) {
  GenerateOptions o = small_run(out, 12, threads);
  o.config->sampling.clutter.probability = probability;
  o.config->sampling.clutter.count = {2, 4};
  return o;
}

TEST(BatchClutter, ProbabilityZeroWritesTheBytesOfARunWithoutClutter) {
  TempDir tmp;
  generate(small_run(tmp / "plain", 12));
  GenerateOptions zero = clutter_run(tmp / "zero", 2, 0.0);
  zero.config->sampling.clutter.size_m = {0.1, 0.3};  // ignored while off
  generate(zero);
  EXPECT_TRUE(same_folders(tmp.path / "plain", tmp.path / "zero"));
}

TEST(BatchClutter, OneAndTwoThreadsWriteIdenticalFolders) {
  TempDir tmp;
  const GenerateSummary a = generate(clutter_run(tmp / "t1", 1));
  const GenerateSummary b = generate(clutter_run(tmp / "t2", 2));
  ASSERT_TRUE(a.complete && b.complete);
  EXPECT_EQ(a.fingerprint, b.fingerprint);
  EXPECT_TRUE(same_folders(tmp.path / "t1", tmp.path / "t2"));
  EXPECT_EQ(verify_dataset(tmp / "t1").frames, 12u);
}

TEST(BatchClutter, ObjectsAppearInTheDepthMapsAsSceneObjects) {
  TempDir tmp;
  generate(small_run(tmp / "plain", 12));
  generate(clutter_run(tmp / "clutter", 2));
  DatasetReader plain(tmp / "plain"), cluttered(tmp / "clutter");
  DatasetFrame p, c;
  int64_t added = 0;
  while (plain.next(p) && cluttered.next(c)) {
    const cv::Mat1b lp = render::read_label_png(plain.path(*p.files.label));
    const cv::Mat1b lc = render::read_label_png(cluttered.path(*c.files.label));
    const cv::Mat1f dp = render::read_depth_png(plain.path(p.files.depth));
    const cv::Mat1f dc = render::read_depth_png(cluttered.path(c.files.depth));
    for (int r = 0; r < lc.rows; ++r)
      for (int u = 0; u < lc.cols; ++u) {
        if (lc(r, u) == lp(r, u)) continue;
        // Every changed label is an object seen in front of what was there.
        ASSERT_EQ(lc(r, u), render::kLabelSceneObject);
        ASSERT_GT(dc(r, u), 0.0f);
        if (dp(r, u) > 0.0f) {
          ASSERT_LT(dc(r, u), dp(r, u));
        }
        ++added;
      }
    EXPECT_EQ(c.joints->xyz_m, p.joints->xyz_m);  // the same hands
  }
  EXPECT_GT(added, 12 * 200);
}

}  // namespace
}  // namespace handforge::generator
