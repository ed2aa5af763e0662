// An annotation record starts with every joint at zero, whatever the memory held
// (render/hand/joint_positions.h: an array of Eigen vectors written `x{}` is not zeroed).
#include <gtest/gtest.h>

#include <cstring>
#include <new>

#include "annotator/track/annotation_record.h"

namespace handforge::annotator {
namespace {

TEST(AnnotationRecordDefaults, JointsStartAtZeroInDirtyMemory) {
  alignas(AnnotationRecord) unsigned char memory[sizeof(AnnotationRecord)];
  std::memset(memory, 0xff, sizeof memory);  // NaN in every double
  const AnnotationRecord* record = new (memory) AnnotationRecord;  // default-initialised, as a local `AnnotationRecord r;`
  for (int j = 0; j < render::kJointCount; ++j) {
    EXPECT_EQ(record->xyz_m[j], Eigen::Vector3d::Zero()) << "joint " << j;
    EXPECT_EQ(record->uvd[j], Eigen::Vector3d::Zero()) << "joint " << j;
  }
  record->~AnnotationRecord();
}

}  // namespace
}  // namespace handforge::annotator
