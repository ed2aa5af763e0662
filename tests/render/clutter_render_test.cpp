// Clutter objects (render/raycast/clutter.h) as the HandRenderer draws them: exact distance
// functions, meshes on their surfaces, label 18 and mask 0, in front of the background plane and
// behind or in front of the hand, the same image with every culling path.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "render/raycast/clutter.h"
#include "render/raycast/hand_renderer.h"
#include "render/raycast/primitive_meshes.h"

namespace handforge::render {
namespace {

ClutterObject object(ClutterShape shape, const Eigen::Vector3d& centre, const Eigen::Vector3d& half_size,
                     const Eigen::Quaterniond& rotation = Eigen::Quaterniond::Identity()) {
  ClutterObject o;
  o.shape = shape;
  o.centre = centre;
  o.half_size = half_size;
  o.rotation = rotation;
  return o;
}

const Eigen::Quaterniond kTilted(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));

TEST(Clutter, SignedDistanceIsExactForEachShape) {
  const ClutterObject box = object(ClutterShape::kBox, {0, 0, 1}, {0.1, 0.2, 0.3});
  EXPECT_NEAR(signed_distance(box, {0.3, 0, 1}), 0.2, 1e-12);
  EXPECT_NEAR(signed_distance(box, {0, 0, 1}), -0.1, 1e-12);
  EXPECT_NEAR(signed_distance(box, {0.4, 0.6, 1}), std::hypot(0.3, 0.4), 1e-12);
  const ClutterObject sphere = object(ClutterShape::kSphere, {0, 0, 1}, {0.1, 0.1, 0.1});
  EXPECT_NEAR(signed_distance(sphere, {0, 0.3, 1}), 0.2, 1e-12);
  const ClutterObject cylinder = object(ClutterShape::kCylinder, {0, 0, 1}, {0.1, 0.1, 0.2});
  EXPECT_NEAR(signed_distance(cylinder, {0.3, 0, 1}), 0.2, 1e-12);    // beside the side
  EXPECT_NEAR(signed_distance(cylinder, {0, 0, 1.5}), 0.3, 1e-12);    // above a cap
  EXPECT_NEAR(signed_distance(cylinder, {0, 0, 1.15}), -0.05, 1e-12);  // inside, nearest the cap
  // A rotated object is the same object in its own frame.
  const ClutterObject turned = object(ClutterShape::kBox, {0, 0, 1}, {0.1, 0.2, 0.3}, kTilted);
  EXPECT_NEAR(signed_distance(turned, Eigen::Vector3d(0, 0, 1) + kTilted * Eigen::Vector3d(0.3, 0, 0)), 0.2, 1e-12);
}

TEST(Clutter, MeshVerticesLieOnTheSurfaceAndFaceOutwards) {
  for (ClutterShape shape : {ClutterShape::kBox, ClutterShape::kSphere, ClutterShape::kCylinder}) {
    const Eigen::Vector3d h = shape == ClutterShape::kBox      ? Eigen::Vector3d(0.03, 0.05, 0.08)
                              : shape == ClutterShape::kSphere ? Eigen::Vector3d(0.05, 0.05, 0.05)
                                                               : Eigen::Vector3d(0.04, 0.04, 0.07);
    const ClutterObject o = object(shape, {0.02, -0.01, 0.6}, h, kTilted);
    const ClutterObject objects[] = {o};
    VerticesF v;
    TrianglesI f;
    clutter_mesh(objects, v, f);
    ASSERT_GT(f.rows(), 0) << clutter_shape_name(shape);
    for (Eigen::Index i = 0; i < v.rows(); ++i)
      ASSERT_NEAR(signed_distance(o, v.row(i).transpose().cast<double>()), 0.0, 1e-6) << clutter_shape_name(shape);
    for (Eigen::Index t = 0; t < f.rows(); ++t) {
      const Eigen::Vector3d a = v.row(f(t, 0)).transpose().cast<double>(), b = v.row(f(t, 1)).transpose().cast<double>(),
                            c = v.row(f(t, 2)).transpose().cast<double>();
      ASSERT_GT((b - a).cross(c - a).dot((a + b + c) / 3.0 - o.centre), 0.0) << clutter_shape_name(shape) << " " << t;
    }
  }
}

TEST(Clutter, InvalidObjectsAreRefusedNamingTheField) {
  ClutterObject o = object(ClutterShape::kBox, {0, 0, 1}, {0.1, -0.1, 0.1});
  EXPECT_THROW(o.validate(), Error);
  o.half_size = {0.1, 0.1, 0.1};
  o.centre.x() = NAN;
  try {
    o.validate();
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("clutter.centre", 0), 0u) << e.what();
  }
  o = object(ClutterShape::kSphere, {0, 0, 1}, {0.1, 0.2, 0.1});
  EXPECT_THROW(o.validate(), Error);
  EXPECT_EQ(clutter_shape_from_name("cylinder"), ClutterShape::kCylinder);
  EXPECT_FALSE(clutter_shape_from_name("cone"));
}

// A capsule hand at 0.5 m; a sphere beside it (left of the image centre, behind the hand's depth)
// and a box in front of the fingers.
struct Scene {
  HandPose pose;
  HandRenderOptions options;
  Scene() {
    pose.translation = {0.0, 0.0, 0.5};
    options.clutter = {object(ClutterShape::kSphere, {-0.15, 0.0, 0.6}, {0.05, 0.05, 0.05}),
                       object(ClutterShape::kBox, {0.0, -0.12, 0.4}, {0.02, 0.02, 0.02}, kTilted)};
  }
};

TEST(ClutterRender, ObjectsAreSceneLabelledNonHandPixelsAtTheirDepth) {
  HandRenderer renderer(make_capsule_hand_model({}, 12));
  const CameraIntrinsics camera;
  Scene s;
  const HandRenderResult with = renderer.render(s.pose, std::nullopt, camera, s.options);
  // The sphere's centre pixel shows its near pole.
  const Eigen::Vector2d uv = camera.project(s.options.clutter[0].centre);
  const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
  EXPECT_EQ(with.image.labels(v, u), kLabelSceneObject);
  EXPECT_EQ(with.image.mask(v, u), 0);
  EXPECT_NEAR(with.image.depth(v, u), 0.55, 2e-3);
  // Every scene-labelled pixel is a clutter surface point, and no pixel is masked but the hand's.
  int clutter_pixels = 0;
  for (int r = 0; r < camera.height; ++r)
    for (int c = 0; c < camera.width; ++c) {
      if (with.image.labels(r, c) != kLabelSceneObject) continue;
      ++clutter_pixels;
      ASSERT_EQ(with.image.mask(r, c), 0);
      const Eigen::Vector3d p = camera.unproject(c, r, with.image.depth(r, c));
      double nearest = INFINITY;
      for (const ClutterObject& o : s.options.clutter) nearest = std::min(nearest, std::abs(signed_distance(o, p)));
      ASSERT_LT(nearest, 2e-3) << c << "," << r;
    }
  EXPECT_GT(clutter_pixels, 500);
  // Without clutter the same hand: clutter only adds pixels or hides hand pixels behind nearer ones.
  HandRenderOptions bare = s.options;
  bare.clutter.clear();
  const HandRenderResult without = renderer.render(s.pose, std::nullopt, camera, bare);
  for (int r = 0; r < camera.height; ++r)
    for (int c = 0; c < camera.width; ++c) {
      if (with.image.labels(r, c) == kLabelSceneObject) {
        if (without.image.depth(r, c) > 0.0f) {
          ASSERT_LT(with.image.depth(r, c), without.image.depth(r, c));
        }
        continue;
      }
      ASSERT_EQ(with.image.labels(r, c), without.image.labels(r, c)) << c << "," << r;
      ASSERT_EQ(with.image.depth(r, c), without.image.depth(r, c)) << c << "," << r;
    }
}

TEST(ClutterRender, EveryCullingPathAndTheBackgroundFillGiveTheSameImage) {
  HandRenderer renderer(make_capsule_hand_model({}, 12));
  const CameraIntrinsics camera;
  Scene s;
  s.options.background_depth_m = 0.8;
  s.options.render.cull_to_bounds = false;  // every pixel cast, the plane hit by the rays
  const HandRenderResult full = renderer.render(s.pose, std::nullopt, camera, s.options);
  s.options.render.cull_to_bounds = true;  // the coverage of hand and clutter, the plane filled in
  const HandRenderResult fill = renderer.render(s.pose, std::nullopt, camera, s.options);
  s.options.noise_queries = true;
  const HandRenderResult queried = renderer.render(s.pose, std::nullopt, camera, s.options);
  int clutter_pixels = 0;
  for (int r = 0; r < camera.height; ++r)
    for (int c = 0; c < camera.width; ++c) {
      ASSERT_EQ(full.image.labels(r, c), fill.image.labels(r, c)) << c << "," << r;
      ASSERT_NEAR(full.image.depth(r, c), fill.image.depth(r, c), 1e-5) << c << "," << r;
      ASSERT_EQ(fill.image.depth(r, c), queried.image.depth(r, c));
      ASSERT_EQ(fill.image.labels(r, c), queried.image.labels(r, c));
      // Label 18 is the plane (at exactly its depth) or clutter (well in front of it).
      if (fill.image.labels(r, c) == kLabelSceneObject && fill.image.depth(r, c) != 0.8f) {
        ++clutter_pixels;
        ASSERT_LT(fill.image.depth(r, c), 0.66f);
      }
    }
  EXPECT_GT(clutter_pixels, 500);
  // The clutter casts a structured-light shadow only if the scene knows it: its rows are covered.
  const Eigen::Vector2d uv = camera.project(s.options.clutter[0].centre);
  float lo = 0, hi = 0, z_min = 0;
  ASSERT_TRUE(renderer.scene().occluder_row_extent(static_cast<int>(uv.y()), lo, hi, z_min));
  EXPECT_LE(lo, uv.x());
  EXPECT_GE(hi, uv.x());
}

TEST(ClutterRender, ClutterComesAndGoesBetweenRenders) {
  HandRenderer renderer(make_capsule_hand_model({}, 12));
  const CameraIntrinsics camera;
  Scene s;
  HandRenderOptions bare;
  const HandRenderResult before = renderer.render(s.pose, std::nullopt, camera, bare);
  renderer.render(s.pose, std::nullopt, camera, s.options);
  const HandRenderResult after = renderer.render(s.pose, std::nullopt, camera, bare);
  EXPECT_EQ(cv::norm(before.image.depth, after.image.depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(before.image.labels, after.image.labels, cv::NORM_INF), 0.0);
  HandRenderOptions raster = s.options;
  raster.rasterize = true;
  EXPECT_THROW(renderer.render(s.pose, std::nullopt, camera, raster), Error);
}

}  // namespace
}  // namespace handforge::render
