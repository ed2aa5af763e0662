// Amodal part masks (render/raycast/amodal_mask.h) against an independent reference: the visible
// labels of a scene holding one part's triangles only.
#include <gtest/gtest.h>

#include <numbers>

#include "core/error.h"
#include "render/hand/gltf_writer.h"
#include "render/hand/kinematics.h"
#include "render/image/image_io.h"
#include "render/raycast/amodal_mask.h"
#include "render/raycast/hand_renderer.h"
#include "render/raycast/primitive_meshes.h"
#include "render/raycast/ray_caster.h"
#include "render/raycast/renderer.h"
#include "tests/support/cli.h"

namespace handforge::render {
namespace {

constexpr int kMiddleDistal = 10;  // part of the middle finger's last bone (skeleton.h)

// Back of the hand to the camera, the long fingers curled: their tips lie behind the palm.
HandPose fist_from_behind() {
  HandPose fist;
  fist.translation = {0.0, 0.08, 0.45};
  fist.rotation = Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitY());
  for (int f = 1; f < kFingerCount; ++f) {
    fist.angles[finger_angle(f, 0)] = 1.4;
    fist.angles[finger_angle(f, 2)] = 1.5;
    fist.angles[finger_angle(f, 3)] = 1.0;
  }
  return fist;
}

HandRenderOptions amodal_options() {
  HandRenderOptions options;
  options.render.amodal = true;
  return options;
}

// Where the triangles of `part` alone are hit, every pixel cast: the reference for bit part - 1.
cv::Mat1b part_alone(const VerticesF& posed, const HandMesh& mesh, int part, const CameraIntrinsics& camera) {
  std::vector<int> rows;
  for (int t = 0; t < mesh.triangle_count(); ++t)
    if (mesh.triangle_part[t] == part) rows.push_back(t);
  cv::Mat1b hit = cv::Mat1b::zeros(camera.height, camera.width);
  if (rows.empty()) return hit;
  TrianglesI triangles(static_cast<Eigen::Index>(rows.size()), 3);
  for (size_t i = 0; i < rows.size(); ++i) triangles.row(static_cast<Eigen::Index>(i)) = mesh.triangles.row(rows[i]);
  RayCaster caster;
  caster.set_mesh(GeometryRole::kHand, posed, triangles, std::vector<uint8_t>(rows.size(), static_cast<uint8_t>(part)));
  RenderOptions every_pixel;
  every_pixel.cull_to_bounds = false;
  return render(caster, camera, every_pixel).labels != 0;
}

TEST(AmodalMask, EachBitIsWhereItsPartAloneProjects) {
  HandRenderer renderer(make_capsule_hand_model({}, 12));
  const CameraIntrinsics camera;
  const HandRenderResult r = renderer.render(fist_from_behind(), std::nullopt, camera, amodal_options());
  ASSERT_EQ(r.image.amodal.size(), r.image.labels.size());
  int hidden_pixels = 0;
  for (int part = 1; part <= kAmodalPartCount; ++part) {
    const cv::Mat1b reference = part_alone(renderer.posed_vertices(), renderer.model().mesh, part, camera);
    const cv::Mat1b bit = (r.image.amodal & amodal_bit(part)) != 0;
    ASSERT_EQ(cv::norm(bit, reference, cv::NORM_INF), 0.0) << "part " << part;
    const int hidden = cv::countNonZero(bit & (r.image.labels != part));
    if (part == kMiddleDistal) {
      // The middle tip is behind the palm (HandRenderer.JointsUvdAndVisibility): hidden, yet in the mask.
      EXPECT_GT(hidden, 20);
      EXPECT_LT(cv::countNonZero(r.image.labels == part), hidden);
    }
    hidden_pixels += hidden;
  }
  EXPECT_GT(hidden_pixels, 500);
}

TEST(AmodalMask, HoldsTheVisibleLabelsBitAndNothingWhereNoRayHits) {
  HandRenderer renderer(make_capsule_hand_model({}, 12));
  HandPose open;
  open.translation = {0.0, 0.08, 0.45};
  for (const HandPose& pose : {open, fist_from_behind()}) {
    const HandRenderResult r = renderer.render(pose, std::nullopt, CameraIntrinsics{}, amodal_options());
    int visible = 0;
    for (int v = 0; v < r.image.labels.rows; ++v)
      for (int u = 0; u < r.image.labels.cols; ++u) {
        const int label = r.image.labels(v, u);
        const uint16_t bits = r.image.amodal(v, u);
        if (label == 0) {
          ASSERT_EQ(bits, 0) << u << "," << v;
        }
        if (label >= 1 && label <= kAmodalPartCount) {
          ASSERT_NE(bits & amodal_bit(label), 0) << u << "," << v << " label " << label;
          ++visible;
        }
      }
    EXPECT_GT(visible, 1000);
  }
}

TEST(AmodalMask, SameInEveryTraceModeThreadCountAndCulling) {
  HandRenderer renderer(make_capsule_hand_model({}, 12));
  const HandPose pose = fist_from_behind();
  HandRenderOptions tiles = amodal_options();
  tiles.forearm = ForearmParams{0.2, 20.0, -10.0};
  tiles.background_depth_m = 0.7;  // casts the exact coverage, not the box
  const cv::Mat_<uint16_t> a = renderer.render(pose, std::nullopt, CameraIntrinsics{}, tiles).image.amodal;
  EXPECT_GT(cv::countNonZero(a), 1000);
  std::vector<HandRenderOptions> others(4, tiles);
  others[0].render.threads = 2;
  others[1].render.cull_to_bounds = false;
  others[2].render.row_mode = RowMode::kPacket8;
  others[3].background_depth_m.reset();  // the projected box
  for (const HandRenderOptions& o : others) {
    const cv::Mat_<uint16_t> b = renderer.render(pose, std::nullopt, CameraIntrinsics{}, o).image.amodal;
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  }
  // Off by default: no mask, and the other images are those of an amodal render.
  const HandRenderResult plain = renderer.render(pose, std::nullopt, CameraIntrinsics{}, HandRenderOptions{});
  const HandRenderResult with = renderer.render(pose, std::nullopt, CameraIntrinsics{}, amodal_options());
  EXPECT_TRUE(plain.image.amodal.empty());
  EXPECT_EQ(cv::norm(plain.image.labels, with.image.labels, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(plain.image.depth, with.image.depth, cv::NORM_INF), 0.0);
}

TEST(AmodalMask, StackedPlanesSetBothLabelsAndLabelsAbove32AreNotRecorded) {
  RayCaster caster;
  VerticesF near_v, far_v;
  TrianglesI near_f, far_f;
  make_depth_plane(0.4, 1.0, near_v, near_f);
  make_depth_plane(0.6, 1.0, far_v, far_f);
  caster.set_mesh(GeometryRole::kHand, near_v, near_f, {3, 3});
  caster.set_mesh(GeometryRole::kForearm, far_v, far_f, {33, 33});
  caster.set_mesh(GeometryRole::kScene, far_v, far_f, {32, 32});
  const CameraIntrinsics camera{16, 8, 10.0, 10.0, 8.0, 4.0};
  const PixelRays rays(camera, kTileSize);
  std::array<uint32_t, kTileLanes> labels;
  // The amodal scene, turned on after the geometry, holds all of it (ray_caster.h).
  caster.set_amodal_queries(true);
  caster.trace_tile_labels(rays, 4, 4, 0x00ff, labels);
  for (int k = 0; k < kTileLanes; ++k)
    EXPECT_EQ(labels[k], k < 8 ? (1u << 2) | (1u << 31) : 0u) << "lane " << k;
  caster.set_amodal_queries(false);
  EXPECT_THROW(caster.trace_tile_labels(rays, 4, 4, 0x00ff, labels), Error);
}

// The amodal queries have a scene of their own (RayCaster::set_amodal_queries): it must follow each
// new pose, and be rebuilt over the current geometry when a render asks for masks again.
TEST(AmodalMask, FollowsEveryPoseAlsoAfterRendersWithoutIt) {
  HandPose open;
  open.translation = {0.0, 0.08, 0.45};
  const HandPose fist = fist_from_behind();
  HandRenderer fresh(make_capsule_hand_model({}, 12));
  const cv::Mat_<uint16_t> want = fresh.render(fist, std::nullopt, CameraIntrinsics{}, amodal_options()).image.amodal;
  HandRenderer renderer(make_capsule_hand_model({}, 12));
  const cv::Mat_<uint16_t> first = renderer.render(open, std::nullopt, CameraIntrinsics{}, amodal_options()).image.amodal;
  EXPECT_GT(cv::countNonZero(first != want), 1000);
  const cv::Mat_<uint16_t> next = renderer.render(fist, std::nullopt, CameraIntrinsics{}, amodal_options()).image.amodal;
  EXPECT_EQ(cv::norm(next, want, cv::NORM_INF), 0.0);
  renderer.render(open, std::nullopt, CameraIntrinsics{}, HandRenderOptions{});
  EXPECT_FALSE(renderer.ray_caster().amodal_queries());
  const cv::Mat_<uint16_t> again = renderer.render(fist, std::nullopt, CameraIntrinsics{}, amodal_options()).image.amodal;
  EXPECT_EQ(cv::norm(again, want, cv::NORM_INF), 0.0);
}

TEST(AmodalMask, RefusesAMeshWithMorePartsThanBits) {
  HandModel model = make_capsule_hand_model({}, 8);
  model.mesh.triangle_part[5] = kPartForearm + 3;
  HandRenderer renderer(model);
  try {
    renderer.render(fist_from_behind(), std::nullopt, CameraIntrinsics{}, amodal_options());
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("triangle 5 has part label 20, expected 1..17"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(renderer.render(fist_from_behind(), std::nullopt, CameraIntrinsics{}, HandRenderOptions{}));
}

TEST(AmodalMask, RenderVerbWritesItNextToTheOtherFilesOnlyWhenAsked) {
  handforge::testing::TempDir tmp;
  write_glb(make_capsule_hand_model({}, 12), tmp / "capsules.glb");
  const std::string args = "render --posture fist --view 0,180,0 --distance 0.45 --model " + tmp / "capsules.glb" +
                           " --out ";
  const handforge::testing::CliResult with = handforge::testing::run_cli(args + tmp / "a/frame --amodal");
  ASSERT_EQ(with.exit_code, 0) << with.err;
  EXPECT_NE(with.out.find(tmp / "a/frame.amodal.png"), std::string::npos) << with.out;
  const cv::Mat1b labels = read_label_png(tmp / "a/frame.label.png");
  const cv::Mat_<uint16_t> amodal = read_amodal_png(tmp / "a/frame.amodal.png", labels.size());
  int hidden = 0;
  for (int v = 0; v < labels.rows; ++v)
    for (int u = 0; u < labels.cols; ++u) {
      const int label = labels(v, u);
      if (label >= 1 && label <= kAmodalPartCount) {
        ASSERT_NE(amodal(v, u) & amodal_bit(label), 0);
      }
      hidden += label != kMiddleDistal && (amodal(v, u) & amodal_bit(kMiddleDistal)) != 0;
    }
  EXPECT_GT(hidden, 20);  // the curled middle finger behind the back of the hand
  const handforge::testing::CliResult without = handforge::testing::run_cli(args + tmp / "b/frame");
  ASSERT_EQ(without.exit_code, 0) << without.err;
  EXPECT_FALSE(std::filesystem::exists(tmp / "b/frame.amodal.png"));
  EXPECT_EQ(handforge::testing::slurp(tmp / "a/frame.label.png"), handforge::testing::slurp(tmp / "b/frame.label.png"));
}

}  // namespace
}  // namespace handforge::render
