// An annotation record starts with every joint at zero, whatever the memory held
// (render/hand/joint_positions.h: an array of Eigen vectors written `x{}` is not zeroed).
#include <gtest/gtest.h>

#include "annotator/track/annotation_record.h"
#include "tests/support/dirty_memory.h"

namespace handforge::annotator {
namespace {

TEST(AnnotationRecordDefaults, JointsStartAtZeroInDirtyMemory) {
  handforge::testing::check_in_dirty_memory<AnnotationRecord>([](const AnnotationRecord& record) {
    for (int j = 0; j < render::kJointCount; ++j) {
      EXPECT_EQ(record.xyz_m[j], Eigen::Vector3d::Zero()) << "joint " << j;
      EXPECT_EQ(record.uvd[j], Eigen::Vector3d::Zero()) << "joint " << j;
    }
  });
}

}  // namespace
}  // namespace handforge::annotator
