// Export -> import round trips of the public layouts (docs/formats.md): depth exact (whole mm),
// joints exact to the formats' float precision, and export(import(x)) == x byte for byte.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "generator/dataset/dataset_verify.h"
#include "generator/formats/joint_conversion.h"
#include "generator/formats/text_numbers.h"
#include "render/hand/joint_sets.h"
#include "render/hand/kinematics.h"
#include "render/image/image_io.h"
#include "tests/generator/formats_support.h"

namespace handforge::generator {
namespace {

using namespace handforge::generator::testing;

// Float32 label values: ~1e-7 relative, i.e. well below 0.01 mm at hand distances.
constexpr double kFloatTolerance_m = 1e-5;

struct RoundTrip {
  std::vector<DatasetFrame> generated, imported;
  render::CameraIntrinsics camera;
};

// generate -> export (e1) -> import (i1) -> export (e2); checks e1 == e2 byte for byte.
RoundTrip round_trip(const TempDir& tmp, const std::string& format, double left_fraction = 0.5) {
  const std::string g = tmp / "g", e1 = tmp / "e1", i1 = tmp / "i1", e2 = tmp / "e2";
  generate_small(g, format, 6, left_fraction);
  const ExportSummary s = export_to(g, format, e1);
  EXPECT_EQ(s.frames, 6u);
  EXPECT_TRUE(s.joints);
  EXPECT_EQ(s.depth, "noisy");
  const ImportSummary im = import_from(e1, format, i1);
  EXPECT_TRUE(im.complete && im.joints);
  EXPECT_EQ(im.imported, 6u);
  EXPECT_EQ(verify_dataset(i1).frames, 6u);
  const DatasetInfo info = read_dataset_info(i1 + "/dataset.json");
  EXPECT_EQ(info.source, "imported:" + format);
  EXPECT_FALSE(info.labels);
  EXPECT_EQ(info.counts.without_labels, 6u);
  EXPECT_EQ(info.counts.without_joints, 0u);
  export_to(i1, format, e2);
  EXPECT_TRUE(same_folders(e1, e2));
  RoundTrip r{read_frames(g), read_frames(i1), info.camera};
  EXPECT_EQ(r.generated.size(), 6u);
  EXPECT_EQ(r.imported.size(), 6u);
  return r;
}

void expect_joints(const RoundTrip& r, const std::vector<int>& approximate, double approximate_tolerance_m) {
  for (size_t i = 0; i < r.generated.size(); ++i) {
    ASSERT_TRUE(r.imported[i].joints);
    EXPECT_FALSE(r.imported[i].joints->visible);  // unknown for imported frames
    for (int j = 0; j < render::kJointCount; ++j) {
      const bool approx = std::find(approximate.begin(), approximate.end(), j) != approximate.end();
      const double error = (r.imported[i].joints->xyz_m[j] - r.generated[i].joints->xyz_m[j]).norm();
      EXPECT_LT(error, approx ? approximate_tolerance_m : kFloatTolerance_m) << "frame " << i << " joint " << j;
      // uvd is the projection of xyz, as in generated datasets.
      const Eigen::Vector2d uv = r.camera.project(r.imported[i].joints->xyz_m[j]);
      EXPECT_NEAR(r.imported[i].joints->uvd[j].x(), uv.x(), 1e-9);
    }
  }
}

TEST(FormatsRoundTrip, IcvlDepthAndJoints) {
  TempDir tmp;
  const RoundTrip r = round_trip(tmp, "icvl", 0.0);  // right hands, as ICVL's (and the import's default)
  for (size_t i = 0; i < r.generated.size(); ++i) {
    EXPECT_TRUE(same_image(depth_mm(tmp / "g", *r.generated[i].files.depth_noisy, r.camera),
                           depth_mm(tmp / "i1", r.imported[i].files.depth, r.camera)))
        << i;
    EXPECT_EQ(r.imported[i].source->file, "Depth/" + frame_id(i) + ".png");
    EXPECT_EQ(r.imported[i].source->uvd.size(), 16u);
  }
  // ICVL labels no DIPs and no thumb CMC: interpolated, within a few mm on real poses.
  const std::vector<int> interpolated = interpolated_joints(PublicFormat::kIcvl);
  EXPECT_EQ(interpolated, (std::vector<int>{render::kThumbCmc, render::kIndexDip, render::kMiddleDip,
                                            render::kRingDip, render::kLittleDip}));
  expect_joints(r, interpolated, 0.012);
}

TEST(FormatsRoundTrip, IcvlInterpolationIsExactOnTheReferenceHand) {
  // On the reference hand at rest the DIP ratio and the CMC palm-frame offset are exact.
  const auto rest = render::forward_kinematics(render::make_rest_skeleton(render::HandShape{}), render::HandPose{}).joints;
  CanonicalJoints moved;
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, 1, 0.3).normalized()).toRotationMatrix();
  for (int j = 0; j < render::kJointCount; ++j) moved[j] = rot * rest[j] + Eigen::Vector3d(0.01, -0.02, 0.4);
  const CanonicalJoints back = canonical_joints(PublicFormat::kIcvl, format_joints(PublicFormat::kIcvl, moved));
  for (int j = 0; j < render::kJointCount; ++j) EXPECT_LT((back[j] - moved[j]).norm(), 1e-9) << j;
  // A left hand is the mirror image: exact when told, the CMC on the wrong side of the palm when not.
  CanonicalJoints mirrored = moved;
  for (auto& p : mirrored) p.x() = -p.x();
  const auto labels = format_joints(PublicFormat::kIcvl, mirrored);
  const CanonicalJoints left = canonical_joints(PublicFormat::kIcvl, labels, render::Side::kLeft);
  for (int j = 0; j < render::kJointCount; ++j) EXPECT_LT((left[j] - mirrored[j]).norm(), 1e-9) << j;
  const CanonicalJoints wrong = canonical_joints(PublicFormat::kIcvl, labels, render::Side::kRight);
  EXPECT_GT((wrong[render::kThumbCmc] - mirrored[render::kThumbCmc]).norm(), 0.005);
}

TEST(FormatsRoundTrip, NyuDepthJointsAndFourteenJointText) {
  TempDir tmp;
  const RoundTrip r = round_trip(tmp, "nyu");
  for (size_t i = 0; i < r.generated.size(); ++i) {
    EXPECT_TRUE(same_image(depth_mm(tmp / "g", *r.generated[i].files.depth_noisy, r.camera),
                           depth_mm(tmp / "i1", r.imported[i].files.depth, r.camera)))
        << i;
    char name[48];  // "depth_1_" + up to 20 digits of a size_t + ".png"
    std::snprintf(name, sizeof name, "depth_1_%07zu.png", i + 1);
    EXPECT_EQ(r.imported[i].source->file, name);
    // joint_xyz is mm with y up; joint_uvd the projection with d = z mm.
    const auto& src = *r.imported[i].source;
    ASSERT_EQ(src.xyz.size(), 36u);
    const auto nyu = format_joints(PublicFormat::kNyu, r.generated[i].joints->xyz_m);
    for (int j = 0; j < 36; ++j) {
      EXPECT_NEAR(src.xyz[j].x(), 1000 * nyu[j].x(), 1e-6);
      EXPECT_NEAR(src.xyz[j].y(), -1000 * nyu[j].y(), 1e-6);
      EXPECT_NEAR(src.uvd[j].z(), 1000 * nyu[j].z(), 1e-6);
      EXPECT_NEAR(src.uvd[j].x(), r.camera.project(nyu[j]).x(), 1e-9);
    }
  }
  expect_joints(r, {}, 0.0);  // every canonical joint is one of NYU's 36
  // The 14-joint text: one line per frame, u v d of nyu36 joints 0 3 6 ... 32 at float precision.
  std::ifstream text(tmp / "e1/nyu14_uvd.txt");
  std::string line;
  const int picks[14] = {0, 3, 6, 9, 12, 15, 18, 21, 24, 25, 27, 30, 31, 32};
  for (size_t i = 0; i < r.imported.size(); ++i) {
    ASSERT_TRUE(std::getline(text, line));
    const auto fields = split_fields(line);
    ASSERT_EQ(fields.size(), 42u);
    for (int k = 0; k < 14; ++k)
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(std::string(fields[3 * k + c]), float_text(r.imported[i].source->uvd[picks[k]][c]));
  }
  EXPECT_FALSE(std::getline(text, line));
}

TEST(FormatsRoundTrip, MsraSegmentedHandAndJoints) {
  TempDir tmp;
  const RoundTrip r = round_trip(tmp, "msra");
  for (size_t i = 0; i < r.generated.size(); ++i) {
    // The .bin holds the hand (part labels 1..16) inside its box; everything else is 0.
    const cv::Mat_<uint16_t> noisy = depth_mm(tmp / "g", *r.generated[i].files.depth_noisy, r.camera);
    const cv::Mat1b labels = render::read_label_png(tmp / "g/" + *r.generated[i].files.label);
    cv::Mat_<uint16_t> hand = cv::Mat_<uint16_t>::zeros(noisy.size());
    noisy.copyTo(hand, (labels >= 1) & (labels <= 16));
    EXPECT_TRUE(same_image(hand, depth_mm(tmp / "i1", r.imported[i].files.depth, r.camera))) << i;
    EXPECT_GT(cv::countNonZero(hand), 100);
    const auto box = *r.imported[i].source->box;
    cv::Mat1b nonzero = hand > 0;
    const cv::Rect bounds = cv::boundingRect(nonzero);
    EXPECT_EQ(box[0], uint32_t(bounds.x));
    EXPECT_EQ(box[1], uint32_t(bounds.y));
    EXPECT_EQ(box[2], uint32_t(bounds.x + bounds.width));
    EXPECT_EQ(box[3], uint32_t(bounds.y + bounds.height));
    // joint.txt: mm, y up, z negated.
    const auto& q = r.imported[i].source->xyz[0];
    const auto& w = r.generated[i].joints->xyz_m[render::kWrist];
    EXPECT_NEAR(q.z(), -1000 * w.z(), 1e-3);
    EXPECT_NEAR(q.y(), -1000 * w.y(), 1e-3);
    EXPECT_EQ(r.imported[i].source->file, "P0/1/" + std::string(6 - std::to_string(i).size(), '0') + std::to_string(i) + "_depth.bin");
  }
  expect_joints(r, {}, 0.0);
}

TEST(FormatsRoundTrip, ImportWithoutLabelsGivesDepthOnlyFrames) {
  TempDir tmp;
  generate_small(tmp / "g", "icvl", 4);
  export_to(tmp / "g", "icvl", tmp / "e", "clean");
  std::filesystem::remove(tmp / "e/labels.txt");
  const ImportSummary s = import_from(tmp / "e", "icvl", tmp / "i");
  EXPECT_FALSE(s.joints);
  EXPECT_EQ(verify_dataset(tmp / "i").frames, 4u);
  const auto frames = read_frames(tmp / "i"), generated = read_frames(tmp / "g");
  const DatasetInfo info = read_dataset_info(tmp / "i/dataset.json");
  EXPECT_EQ(info.counts.without_joints, 4u);
  EXPECT_EQ(info.counts.without_shape, 4u);
  for (size_t i = 0; i < frames.size(); ++i) {
    EXPECT_FALSE(frames[i].joints || frames[i].pose || frames[i].shape || frames[i].view || frames[i].files.label);
    EXPECT_TRUE(same_image(depth_mm(tmp / "g", generated[i].files.depth, info.camera),
                           depth_mm(tmp / "i", frames[i].files.depth, info.camera)));
  }
  // Exported again: depth only, no labels.txt; the same depth files.
  const ExportSummary again = export_to(tmp / "i", "icvl", tmp / "e2");
  EXPECT_FALSE(again.joints);
  EXPECT_TRUE(same_folders(tmp / "e", tmp / "e2"));
  // Importing the same source into the finished folder is a no-op.
  EXPECT_TRUE(import_from(tmp / "e", "icvl", tmp / "i").already_complete);
}

}  // namespace
}  // namespace handforge::generator
