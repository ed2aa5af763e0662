// The bundled default model loads as the parametric hand: its skeleton is the parametric one, so
// rendered joints agree with forward_kinematics for every finger, thumb included.
#include "render/hand/default_model.h"

#include <gtest/gtest.h>

#include <fstream>

#include "render/bench/render_benchmark.h"
#include "render/hand/postures.h"
#include "render/raycast/hand_renderer.h"
#include "render/hand/rig_loader.h"
#include "render/hand/skinning.h"

namespace handforge::render {
namespace {

TEST(DefaultModel, LoadsAsTheParametricHandOnBothSides) {
  for (Side side : {Side::kRight, Side::kLeft}) {
    const HandModel m = load_model_or_default("", side);
    ASSERT_TRUE(m.shape.has_value());
    EXPECT_EQ(m.skeleton.side, side);
    HandShape shape;
    shape.side = side;
    const auto a = forward_kinematics(m.skeleton_for(std::nullopt), posture("pinch")).joints;
    const auto b = forward_kinematics(make_rest_skeleton(shape), posture("pinch")).joints;
    for (int j = 0; j < kJointCount; ++j) EXPECT_LT((a[j] - b[j]).norm(), 1e-12) << joint_name(j);
    // Shapes apply: a longer hand reaches further.
    shape.hand_length = kHandLengthRange.max;
    const VerticesF big = pose_mesh(m, HandPose{}, shape);
    EXPECT_LT(big.col(1).minCoeff(), pose_mesh(m, HandPose{}).col(1).minCoeff() - 0.01f);
  }
}

// Per-part culling boxes cast a fraction of the single box's rays and give the same image.
TEST(DefaultModel, PerPartCullingEqualsCastingEveryPixel) {
  HandRenderer renderer(load_model_or_default("", Side::kRight));
  const CameraIntrinsics camera;  // ICVL 320x240
  HandRenderOptions full;
  full.render.cull_to_bounds = false;
  for (int i = 0; i < 40; ++i) {
    const HandPose pose = benchmark_pose(i * 7, 0.3 + 0.01 * i);
    const HandRenderResult a = renderer.render(pose, std::nullopt, camera);
    const HandRenderResult b = renderer.render(pose, std::nullopt, camera, full);
    ASSERT_EQ(cv::norm(a.image.depth, b.image.depth, cv::NORM_INF), 0.0) << i;
    ASSERT_EQ(cv::norm(a.image.labels, b.image.labels, cv::NORM_INF), 0.0) << i;
  }
}

TEST(DefaultModel, ThirdPartyRigStaysNonParametric) {
  const std::string libhand = std::string(HANDFORGE_SHARED_ASSETS) + "/libhand_modelfit/hand_right.dae";
  if (!std::ifstream(libhand)) GTEST_SKIP() << "third-party asset absent: " << libhand;
  HandModel m = load_hand_model(libhand);
  EXPECT_FALSE(adopt_parametric_skeleton(m));
  EXPECT_FALSE(m.shape.has_value());
}

}  // namespace
}  // namespace handforge::render
