// Records whose joints are filled later start with every joint at zero, whatever the memory held
// (render/hand/joint_positions.h: an array of Eigen vectors written `x{}` is not zeroed).
#include <gtest/gtest.h>

#include "generator/dataset/dataset_frame.h"
#include "tests/support/dirty_memory.h"

namespace handforge::generator {
namespace {

TEST(JointRecords, FrameJointsStartAtZeroInDirtyMemory) {
  handforge::testing::check_in_dirty_memory<FrameJoints>([](const FrameJoints& joints) {
    for (int j = 0; j < render::kJointCount; ++j) {
      EXPECT_EQ(joints.xyz_m[j], Eigen::Vector3d::Zero()) << "joint " << j;
      EXPECT_EQ(joints.uvd[j], Eigen::Vector3d::Zero()) << "joint " << j;
    }
  });
}

}  // namespace
}  // namespace handforge::generator
