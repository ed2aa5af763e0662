// A rig instead of the parametric default hand in `handforge generate` (generator_config.h,
// "model"; generate.h): the rig is what is rendered and what the joints are of, the sampling is the
// default run's, the bytes do not depend on the thread count, and bad models are refused before
// anything is written.
#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "generator/dataset/dataset_reader.h"
#include "generator/dataset/dataset_verify.h"
#include "render/hand/default_model.h"
#include "render/hand/kinematics.h"
#include "tests/generator/batch_support.h"

namespace handforge::generator {
namespace {

using handforge::testing::expect_error;
using handforge::testing::run_cli;
using handforge::testing::slurp;
using handforge::testing::TempDir;
namespace fs = std::filesystem;

const std::string kRig = std::string(HANDFORGE_SOURCE_DIR) + "/assets/third_party/libhand/hand_right.dae";

// The small run with one shape (a rig keeps its own proportions), both sides, and `model`.
GenerateOptions rig_run(const std::string& out, const std::string& model, int threads = 2) {
  GenerateOptions o = testing::small_run(out, 6, threads);
  o.config->sampling.shape.vary = false;
  o.config->sampling.shape.left_fraction = 0.5;
  o.config->model = model;
  return o;
}

std::vector<DatasetFrame> frames_of(const std::string& dir) {
  std::vector<DatasetFrame> frames;
  DatasetReader reader(dir);
  for (DatasetFrame f; reader.next(f);) frames.push_back(f);
  return frames;
}

TEST(BatchRig, RendersTheRigWithItsJointsOnTheDefaultRunsSampling) {
  TempDir tmp;
  generate(rig_run(tmp / "default", ""));
  generate(rig_run(tmp / "rig", kRig));
  EXPECT_EQ(verify_dataset(tmp / "rig").frames, 6u);
  EXPECT_EQ(read_dataset_info(tmp / "rig/dataset.json").generator["model"], kRig);  // which hand

  const render::HandModel right = render::load_model_or_default(kRig, render::Side::kRight);
  const render::HandModel left = render::mirrored(right);
  const std::vector<DatasetFrame> d = frames_of(tmp / "default"), r = frames_of(tmp / "rig");
  ASSERT_EQ(d.size(), r.size());
  int lefts = 0;
  for (size_t i = 0; i < r.size(); ++i) {
    // The same sampled frame: pose, view, placement, side, scene.
    EXPECT_EQ(r[i].pose, d[i].pose) << i;
    EXPECT_EQ(r[i].shape->side, d[i].shape->side) << i;
    EXPECT_EQ(r[i].background_depth_m, d[i].background_depth_m) << i;
    // Another hand in the depth, posed on the rig's skeleton (its mirror for a left hand).
    EXPECT_NE(slurp(tmp.path / "rig" / r[i].files.depth), slurp(tmp.path / "default" / d[i].files.depth)) << i;
    const bool is_left = r[i].shape->side == render::Side::kLeft;
    lefts += is_left;
    const render::HandModel& rig = is_left ? left : right;
    const auto expected = render::forward_kinematics(rig.skeleton, *r[i].pose).joints;
    double max_gap_to_default = 0.0;
    for (int j = 0; j < render::kJointCount; ++j) {
      EXPECT_LT((r[i].joints->xyz_m[j] - expected[j]).norm(), 1e-6) << i << " joint " << j;
      max_gap_to_default = std::max(max_gap_to_default, (r[i].joints->xyz_m[j] - d[i].joints->xyz_m[j]).norm());
    }
    EXPECT_GT(max_gap_to_default, 0.005) << i;  // the rig's proportions and bind pose, not the default's
  }
  EXPECT_GT(lefts, 0);
  EXPECT_LT(lefts, 6);
}

TEST(BatchRig, SameBytesAtOneAndTwoThreads) {
  TempDir tmp;
  generate(rig_run(tmp / "one", kRig, 1));
  generate(rig_run(tmp / "two", kRig, 2));
  EXPECT_TRUE(testing::same_folders(tmp.path / "one", tmp.path / "two"));
}

TEST(BatchRig, UnreadableModelAndVariedShapesAreRefusedWithNothingWritten) {
  TempDir tmp;
  {
    std::ofstream(tmp / "missing.json") << R"({"model": ")" << tmp / "none.dae" << R"(", "sampling": {"shape": {"vary": false}}})";
    std::ofstream(tmp / "garbage.dae") << "not a mesh";
    std::ofstream(tmp / "garbage.json") << R"({"model": ")" << tmp / "garbage.dae" << R"(", "sampling": {"shape": {"vary": false}}})";
    std::ofstream(tmp / "shapes.json") << R"({"model": ")" << kRig << R"(", "sampling": {"shape": {"vary": true}}})";
    std::ofstream(tmp / "shapes-default.json") << R"({"model": ")" << kRig << R"("})";  // vary defaults to true
  }
  for (const char* name : {"missing", "garbage"}) {
    expect_error(run_cli("generate --count 2 --config " + tmp / (std::string(name) + ".json") + " --out " + tmp / name),
                 std::string(name) + ".json: model: ");
    EXPECT_FALSE(fs::exists(tmp.path / name)) << name;
  }
  for (const char* name : {"shapes", "shapes-default"}) {
    expect_error(run_cli("generate --count 2 --config " + tmp / (std::string(name) + ".json") + " --out " + tmp / name),
                 std::string(name) + ".json: sampling.shape.vary: true with model '" + kRig + "'");
    EXPECT_FALSE(fs::exists(tmp.path / name)) << name;
  }
  // The same through the library: Error, no folder.
  GenerateOptions o = rig_run(tmp / "lib", kRig);
  o.config->sampling.shape.vary = true;
  EXPECT_THROW(generate(o), Error);
  EXPECT_FALSE(fs::exists(tmp.path / "lib"));
}

}  // namespace
}  // namespace handforge::generator
