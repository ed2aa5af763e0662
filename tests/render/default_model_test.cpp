// The bundled default model loads as the parametric hand: its skeleton is the parametric one, so
// rendered joints agree with forward_kinematics for every finger, thumb included.
#include "render/hand/default_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "render/bench/render_benchmark.h"
#include "render/energy/depth_pyramid.h"
#include "render/hand/postures.h"
#include "render/hand/rig_loader.h"
#include "render/hand/skinning.h"
#include "render/raycast/hand_renderer.h"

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

// How the renders of two meshes of the same hand agree over 20 poses through `camera`: depth
// differences where both have depth, and the shares of pixels where only one has depth and of
// shared pixels whose part labels agree.
struct MeshAgreement {
  long both = 0;
  float median_m = 0, p95_m = 0;
  double silhouette_disagreement = 0, same_label = 0;
};

MeshAgreement agreement(const HandModel& reference, const HandModel& other, const CameraIntrinsics& camera) {
  HandRenderer a(reference), b(other);
  long one = 0, same_label = 0;
  std::vector<float> diff;
  for (int i = 0; i < 20; ++i) {
    const HandPose pose = benchmark_pose(i * 5, 0.3 + 0.01 * i);
    const HandRenderResult ra = a.render(pose, std::nullopt, camera), rb = b.render(pose, std::nullopt, camera);
    for (int k = 0; k < kJointCount; ++k) EXPECT_EQ(ra.joints[k], rb.joints[k]);
    for (int v = 0; v < camera.height; ++v)
      for (int u = 0; u < camera.width; ++u) {
        const float da = ra.image.depth(v, u), db = rb.image.depth(v, u);
        if ((da > 0) != (db > 0)) ++one;
        if (da > 0 && db > 0) {
          diff.push_back(std::abs(da - db));
          same_label += ra.image.labels(v, u) == rb.image.labels(v, u);
        }
      }
  }
  MeshAgreement m;
  m.both = static_cast<long>(diff.size());
  if (diff.empty()) return m;
  std::sort(diff.begin(), diff.end());
  m.median_m = diff[diff.size() / 2], m.p95_m = diff[diff.size() * 95 / 100];
  m.silhouette_disagreement = double(one) / double(m.both + one);
  m.same_label = double(same_label) / double(m.both);
  return m;
}

// The bundled fitting mesh is the default hand meshed coarser: the same parametric skeleton, a third
// of the triangles, and renders that agree with the default's to a fraction of a millimetre.
TEST(DefaultModel, FittingMeshRendersLikeTheDefaultWithFewerTriangles) {
  const HandModel full = load_model_or_default("", Side::kRight);
  const HandModel fit = load_fitting_model("", Side::kRight, false);
  ASSERT_TRUE(fit.shape.has_value());
  EXPECT_LT(fit.mesh.triangle_count(), full.mesh.triangle_count() / 2);
  EXPECT_EQ(load_fitting_model("", Side::kRight, true).mesh.triangle_count(), full.mesh.triangle_count());
  EXPECT_EQ(load_fitting_model("", Side::kLeft, false).skeleton.side, Side::kLeft);
  // A model given by path is used as it is.
  EXPECT_EQ(load_fitting_model(fitting_model_path(), Side::kRight, false).mesh.triangle_count(),
            fit.mesh.triangle_count());
  const MeshAgreement m = agreement(full, fit, CameraIntrinsics{});  // ICVL 320x240
  ASSERT_GT(m.both, 20 * 1000);
  EXPECT_LT(m.median_m, 0.0002f);
  EXPECT_LT(m.p95_m, 0.001f);
  EXPECT_LT(m.silhouette_disagreement, 0.03);
  EXPECT_GT(m.same_label, 0.95);  // part labels (boundaries move)
  std::printf("fitting mesh vs default: median %.3f mm, p95 %.3f mm, silhouette disagreement %.2f %%, labels %.2f %%\n",
              m.median_m * 1e3, m.p95_m * 1e3, 100.0 * m.silhouette_disagreement, 100.0 * m.same_label);
}

// The bundled coarse fitting mesh renders the coarse generations of a fit: at their resolution (the
// ICVL camera downscaled by 4, a pixel ~5-8 mm on these hands) its depth agrees with the default
// mesh's to a median of 0.3 mm (p95 1.4 mm). It is offered only for the bundled fitting mesh, on either side.
TEST(DefaultModel, CoarseFittingMeshRendersLikeTheDefaultAtTheCoarseResolution) {
  const HandModel full = load_model_or_default("", Side::kRight);
  const HandModel fit = load_fitting_model("", Side::kRight, false);
  const std::optional<HandModel> coarse = load_coarse_fitting_model(fit);
  ASSERT_TRUE(coarse.has_value());
  ASSERT_TRUE(coarse->shape.has_value());
  EXPECT_LT(coarse->mesh.triangle_count(), fit.mesh.triangle_count() / 2);
  EXPECT_EQ(load_coarse_fitting_model(load_fitting_model("", Side::kLeft, false))->skeleton.side, Side::kLeft);
  EXPECT_FALSE(load_coarse_fitting_model(full).has_value());
  const MeshAgreement m = agreement(full, *coarse, downscale_camera(CameraIntrinsics{}, 4));
  ASSERT_GT(m.both, 20 * 200);
  EXPECT_LT(m.median_m, 0.0005f);
  EXPECT_LT(m.p95_m, 0.0025f);
  EXPECT_LT(m.silhouette_disagreement, 0.03);
  EXPECT_GT(m.same_label, 0.93);
  const MeshAgreement f = agreement(full, fit, downscale_camera(CameraIntrinsics{}, 4));
  std::printf("at 80x60: coarse fitting mesh vs default: median %.3f mm, p95 %.3f mm, silhouette disagreement "
              "%.2f %%, labels %.2f %%; fitting mesh vs default: median %.3f mm, p95 %.3f mm, silhouette %.2f %%\n",
              m.median_m * 1e3, m.p95_m * 1e3, 100.0 * m.silhouette_disagreement, 100.0 * m.same_label,
              f.median_m * 1e3, f.p95_m * 1e3, 100.0 * f.silhouette_disagreement);
}

TEST(DefaultModel, ThirdPartyRigStaysNonParametric) {
  const std::string libhand = std::string(HANDFORGE_SOURCE_DIR) + "/assets/third_party/libhand/hand_right.dae";
  HandModel m = load_hand_model(libhand);
  EXPECT_FALSE(adopt_parametric_skeleton(m));
  EXPECT_FALSE(m.shape.has_value());
}

}  // namespace
}  // namespace handforge::render
