// Records whose joints are filled later start with every joint at zero, whatever the memory held
// (render/hand/joint_positions.h: an array of Eigen vectors written `x{}` is not zeroed).
#include <gtest/gtest.h>

#include <cstring>
#include <new>

#include "generator/dataset/dataset_frame.h"

namespace handforge::generator {
namespace {

TEST(JointRecords, FrameJointsStartAtZeroInDirtyMemory) {
  alignas(FrameJoints) unsigned char memory[sizeof(FrameJoints)];
  std::memset(memory, 0xff, sizeof memory);  // NaN in every double
  const FrameJoints* joints = new (memory) FrameJoints;  // default-initialised, as a local `FrameJoints j;`
  for (int j = 0; j < render::kJointCount; ++j) {
    EXPECT_EQ(joints->xyz_m[j], Eigen::Vector3d::Zero()) << "joint " << j;
    EXPECT_EQ(joints->uvd[j], Eigen::Vector3d::Zero()) << "joint " << j;
  }
  joints->~FrameJoints();
}

}  // namespace
}  // namespace handforge::generator
