// The bundled default model loads as the parametric hand: its skeleton is the parametric one, so
// rendered joints agree with forward_kinematics for every finger, thumb included.
#include "render/hand/default_model.h"

#include <gtest/gtest.h>

#include <fstream>

#include "render/hand/postures.h"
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

TEST(DefaultModel, ThirdPartyRigStaysNonParametric) {
  const std::string libhand = std::string(HANDFORGE_SHARED_ASSETS) + "/libhand_modelfit/hand_right.dae";
  if (!std::ifstream(libhand)) GTEST_SKIP() << "third-party asset absent: " << libhand;
  HandModel m = load_hand_model(libhand);
  EXPECT_FALSE(adopt_parametric_skeleton(m));
  EXPECT_FALSE(m.shape.has_value());
}

}  // namespace
}  // namespace handforge::render
