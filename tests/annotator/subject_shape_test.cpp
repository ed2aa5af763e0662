// The subject's shape read from annotations or a shape JSON (annotator/track/subject_shape.h), and a
// pose database posed with it (posedb build --shape): its joints are the subject's skeleton, not
// the reference hand's scaled.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "annotator/track/annotation_record.h"
#include "annotator/track/subject_shape.h"
#include "generator/posedb/pose_database_file.h"
#include "render/hand/kinematics.h"
#include "render/hand/pose_io.h"
#include "tests/support/cli.h"
#include "tests/support/error_of.h"

namespace handforge::annotator {
namespace {

using handforge::testing::error_of;
using handforge::testing::TempDir;

render::HandShape long_palm() {
  render::HandShape s;
  s.hand_length = 0.2;
  s.palm_height_delta = 0.008;
  s.finger_length_delta = {0.005, -0.004, -0.005, -0.003, -0.005};
  return s;
}

void write_annotations(const std::string& path, const std::vector<render::HandShape>& shapes) {
  std::ofstream out(path);
  for (size_t i = 0; i < shapes.size(); ++i) {
    AnnotationRecord r;
    r.xyz_m.fill(Eigen::Vector3d::Zero());  // Eigen leaves a default-constructed vector unset
    r.uvd.fill(Eigen::Vector3d::Zero());
    r.frame = "0000000" + std::to_string(i);
    r.index = i;
    r.shape = shapes[i];
    out << record_to_json(r).dump() << "\n";
  }
}

TEST(SubjectShape, ReadFromAnnotationsOrShapeJson) {
  TempDir dir;
  write_annotations(dir / "ann.jsonl", {long_palm(), long_palm(), long_palm()});
  EXPECT_TRUE(read_subject_shape(dir / "ann.jsonl") == long_palm());
  render::write_json_file(render::shape_to_json(long_palm()), dir / "shape.json");
  EXPECT_TRUE(read_subject_shape(dir / "shape.json") == long_palm());

  render::HandShape other = long_palm();
  other.palm_height_delta = 0.0;
  write_annotations(dir / "two.jsonl", {long_palm(), long_palm(), other});
  EXPECT_EQ(error_of([&] { read_subject_shape(dir / "two.jsonl"); }),
            (dir / "two.jsonl") + ": frame 00000002's shape differs from frame 00000000's: expected the frames of one "
                                  "subject (or give one shape JSON)");
  std::ofstream(dir / "empty.jsonl").flush();
  EXPECT_NE(error_of([&] { read_subject_shape(dir / "empty.jsonl"); }).find("holds no annotated frame"), std::string::npos);
}

TEST(SubjectShape, PoseDatabaseInTheSubjectsProportions) {
  TempDir dir;
  write_annotations(dir / "ann.jsonl", {long_palm(), long_palm()});
  const auto built = handforge::testing::run_cli("posedb build --count 50 --quiet --shape " + (dir / "ann.jsonl") +
                                                 " --out " + (dir / "subject.db"));
  ASSERT_EQ(built.exit_code, 0) << built.err;
  EXPECT_NE(built.out.find("subject's shape"), std::string::npos) << built.out;
  ASSERT_EQ(handforge::testing::run_cli("posedb build --count 50 --quiet --out " + (dir / "reference.db")).exit_code, 0);
  const generator::PoseDatabase subject = generator::read_pose_database(dir / "subject.db");
  const generator::PoseDatabase reference = generator::read_pose_database(dir / "reference.db");
  const render::RestSkeleton skeleton = render::make_rest_skeleton(long_palm());
  for (int i = 0; i < subject.size(); i += 7) {
    EXPECT_TRUE(subject.shape(i) == long_palm());
    const auto fk = render::forward_kinematics(skeleton, subject.articulation(i)).joints;
    for (int j = 0; j < render::kJointCount; ++j)
      EXPECT_LT((subject.model_to_canonical(i) * fk[j] - subject.joints(i)[j]).norm(), 1e-6) << i << " " << j;
  }
  // The palm is longer relative to the fingers than the reference's: no scale maps one onto the other.
  const auto palm_over_finger = [](const generator::PoseDatabase& db) {
    const auto j = db.joints(0);
    return (j[render::kMiddleMcp] - j[render::kWrist]).norm() / (j[render::kMiddleMcp + 1] - j[render::kMiddleMcp]).norm();
  };
  EXPECT_GT(palm_over_finger(subject), 1.05 * palm_over_finger(reference));

  const auto both = handforge::testing::run_cli("posedb build --count 5 --quiet --vary-shape --shape " + (dir / "ann.jsonl") +
                                                " --out " + (dir / "x.db"));
  EXPECT_NE(both.exit_code, 0);
  EXPECT_TRUE(both.error_is_one_line()) << both.err;
  const auto rig = handforge::testing::run_cli("posedb build --count 5 --quiet --model " +
                                               std::string(HANDFORGE_SOURCE_DIR) + "/assets/third_party/libhand/hand_right.dae --shape " +
                                               (dir / "ann.jsonl") + " --out " + (dir / "x.db"));
  EXPECT_EQ(rig.exit_code, 1);
  EXPECT_NE(rig.err.find("is a rig with its own skeleton"), std::string::npos) << rig.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.db"));
}

}  // namespace
}  // namespace handforge::annotator
