// The depth rasterizer against the ray caster it stands in for, and against analytic truth.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.h"
#include "render/hand/default_model.h"
#include "render/raster/depth_rasterizer.h"
#include "render/raycast/hand_renderer.h"
#include "render/raycast/primitive_meshes.h"
#include "render/raycast/renderer.h"

namespace handforge::render {
namespace {

// One mesh drawn alone into fresh images of the camera's size.
RenderOutput draw_alone(const VerticesF& v, const TrianglesI& f, const std::vector<uint8_t>& parts,
                        const CameraIntrinsics& camera) {
  RenderOutput out;
  reset_render_output(camera, RenderOptions{}, out);
  out.region = DepthRasterizer().draw(v, f, parts, MeshWinding::kUnknown, camera, {out.depth, out.labels, out.mask}).region;
  return out;
}

std::vector<HandPose> varied_poses() {
  std::vector<HandPose> poses;
  for (int i = 0; i < 6; ++i) {
    HandPose p;
    p.translation = {0.02 * (i - 3), 0.01 * i - 0.02, 0.35 + 0.04 * i};
    p.rotation = Eigen::AngleAxisd(0.9 * i, Eigen::Vector3d(0.3, 1.0, 0.2 * i).normalized());
    for (int f = 0; f < kFingerCount; ++f) {
      p.angles[finger_angle(f, 0)] = 0.3 * ((i + f) % 4);
      p.angles[finger_angle(f, 2)] = 0.35 * ((i * f) % 4);
    }
    poses.push_back(p);
  }
  return poses;
}

struct Agreement {
  int hits = 0;          // pixels with a return in both images
  int one_sided = 0;     // pixels with a return in exactly one
  int label_differs = 0; // pixels where both have a return of another part
  int depth_differs = 0;  // pixels where both have a return > 2 um apart
  double max_depth_m = 0;
  int outside_region = 0;  // returns of the raster outside its own region
};

Agreement compare(const RenderOutput& raster, const RenderOutput& rays) {
  Agreement a;
  for (int v = 0; v < rays.depth.rows; ++v)
    for (int u = 0; u < rays.depth.cols; ++u) {
      const float r = raster.depth(v, u), c = rays.depth(v, u);
      if ((r > 0) != (c > 0)) ++a.one_sided;
      if (r > 0 && !raster.region.contains({u, v})) ++a.outside_region;
      if (!(r > 0 && c > 0)) continue;
      ++a.hits;
      a.max_depth_m = std::max(a.max_depth_m, double(std::abs(r - c)));
      a.depth_differs += std::abs(r - c) > 2e-6f;
      a.label_differs += raster.labels(v, u) != rays.labels(v, u);
      EXPECT_EQ(raster.mask(v, u), rays.mask(v, u)) << u << "," << v;
    }
  return a;
}

// The image the camera rays see, pixel for pixel: same depth to rounding, same parts, the same
// silhouette but for pixel centres on an edge within rounding. A wrong plane, a swapped edge test,
// culling the wrong side or a z-test keeping the farther triangle breaks the depth; a missed border
// case the silhouette.
void expect_same_images_as_the_ray_caster(const HandModel& model, const CameraIntrinsics& camera) {
  HandRenderer renderer(model);
  HandRenderOptions rasterized;
  rasterized.rasterize = true;
  for (const HandPose& pose : varied_poses()) {
    const HandRenderResult rays = renderer.render(pose, std::nullopt, camera);
    const HandRenderResult raster = renderer.render(pose, std::nullopt, camera, rasterized);
    const Agreement a = compare(raster.image, rays.image);
    EXPECT_GT(a.hits, camera.width * camera.height / 100);  // the hand in view
    EXPECT_LE(a.one_sided, 2) << "of " << a.hits;
    EXPECT_LE(a.label_differs, 2) << "of " << a.hits;
    // Rounding apart, a few pixels where skinning folds the surface through itself at a flexed
    // joint: the rays meet the fold's inverted triangles, which the rasterizer skips as turned away.
    EXPECT_LE(a.depth_differs, a.hits / 1000) << "of " << a.hits;
    EXPECT_LT(a.max_depth_m, 2e-4);
    EXPECT_EQ(a.outside_region, 0);
    EXPECT_EQ(raster.visible, rays.visible);
    EXPECT_EQ(raster.uvd, rays.uvd);
  }
}

TEST(DepthRasterizer, SeesWhatTheCameraRaysSeeOnTheDefaultHand) {
  expect_same_images_as_the_ray_caster(load_model_or_default("", Side::kRight), CameraIntrinsics{});
}

TEST(DepthRasterizer, SeesWhatTheCameraRaysSeeOnTheFittingMeshesAtTheFitsResolutions) {
  const HandModel fitting = load_fitting_model("", Side::kRight, false);
  expect_same_images_as_the_ray_caster(fitting, CameraIntrinsics{160, 120, 120.5, 120.5, 80.0, 60.0});
  expect_same_images_as_the_ray_caster(*load_coarse_fitting_model(fitting),
                                       CameraIntrinsics{80, 60, 60.25, 60.25, 40.0, 30.0});
}

// A square plane facing the camera at 0.5 m tilted about the y axis, as two triangles: every pixel
// centre inside its projection has the ray-plane depth, the shared diagonal leaves no crack.
TEST(DepthRasterizer, TiltedSquareHasTheRayPlaneDepthAndNoCrack) {
  VerticesF v(4, 3);
  v << -0.1f, -0.1f, 0.45f, 0.1f, -0.1f, 0.55f, 0.1f, 0.1f, 0.55f, -0.1f, 0.1f, 0.45f;
  TrianglesI f(2, 3);
  f << 0, 1, 2, 0, 2, 3;
  const CameraIntrinsics camera{160, 120, 120.0, 120.0, 80.0, 60.0};
  const RenderOutput out = draw_alone(v, f, {3, 5}, camera);
  int inside = 0;
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x) {
      const Eigen::Vector3d r = camera.ray(x, y);
      // Plane z = 0.5 + 0.5 X: along r (z = 1), t = 0.5 / (1 - 0.5 r.x).
      const double t = 0.5 / (1.0 - 0.5 * r.x());
      const Eigen::Vector3d p = r * t;
      const bool in = std::abs(p.x()) < 0.0999 && std::abs(p.y()) < 0.0999;
      const bool out_of = std::abs(p.x()) > 0.1001 || std::abs(p.y()) > 0.1001;
      if (in) {
        ++inside;
        ASSERT_NEAR(out.depth(y, x), t, 1e-6) << x << "," << y;
        ASSERT_TRUE(out.labels(y, x) == 3 || out.labels(y, x) == 5);
        ASSERT_EQ(out.mask(y, x), 255);
      } else if (out_of) {
        ASSERT_EQ(out.depth(y, x), 0.0f) << x << "," << y;
        ASSERT_EQ(out.labels(y, x), 0);
      }
    }
  EXPECT_GT(inside, 1500);
}

// The nearer of two overlapping triangles wins wherever both cover a pixel, whichever comes first.
TEST(DepthRasterizer, KeepsTheNearestOfOverlappingTriangles) {
  VerticesF v(6, 3);
  v << -0.1f, -0.1f, 0.6f, 0.1f, -0.1f, 0.6f, 0.0f, 0.1f, 0.6f,  // far, part 1
      -0.1f, 0.1f, 0.4f, 0.1f, 0.1f, 0.4f, 0.0f, -0.1f, 0.4f;    // near, part 2
  const CameraIntrinsics camera{64, 64, 60.0, 60.0, 32.0, 32.0};
  for (const bool near_first : {false, true}) {
    TrianglesI f(2, 3);
    if (near_first)
      f << 3, 4, 5, 0, 1, 2;
    else
      f << 0, 1, 2, 3, 4, 5;
    const RenderOutput out = draw_alone(v, f, near_first ? std::vector<uint8_t>{2, 1} : std::vector<uint8_t>{1, 2}, camera);
    EXPECT_NEAR(out.depth(32, 32), 0.4f, 1e-6f);
    EXPECT_EQ(out.labels(32, 32), 2);
  }
}

// A triangle reaching behind the camera: what lies beyond the near plane is drawn with its plane's
// depth, as the rays see it; nothing is drawn for a triangle wholly behind.
TEST(DepthRasterizer, ClipsATriangleCrossingTheCameraPlane) {
  VerticesF v(3, 3);
  v << -0.2f, 0.05f, -0.1f, 0.2f, 0.05f, -0.1f, 0.0f, 0.05f, 0.8f;  // the plane y = 0.05 m
  TrianglesI f(1, 3);
  f << 0, 1, 2;
  const CameraIntrinsics camera{64, 64, 60.0, 60.0, 32.0, 32.0};
  RenderOutput out = draw_alone(v, f, {4}, camera);
  int drawn = 0;
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x) {
      if (out.depth(y, x) == 0.0f) continue;
      ++drawn;
      const Eigen::Vector3d r = camera.ray(x, y);
      ASSERT_GT(r.y(), 0.0);
      ASSERT_NEAR(out.depth(y, x), 0.05 / r.y(), 1e-5 * (0.05 / r.y())) << x << "," << y;
    }
  EXPECT_GT(drawn, 100);
  v.col(2).setConstant(-0.3f);
  out = draw_alone(v, f, {4}, camera);
  EXPECT_EQ(cv::countNonZero(out.depth), 0);
  EXPECT_TRUE(out.region.empty());
}

TEST(DepthRasterizer, RefusesWhatItDoesNotDrawWithOneLine) {
  HandRenderer renderer(make_capsule_hand_model({}, 8));
  HandPose pose;
  pose.translation = {0.0, 0.0, 0.4};
  HandRenderOptions o;
  o.rasterize = true;
  o.render.normals = true;
  try {
    renderer.render(pose, std::nullopt, CameraIntrinsics{}, o);
    FAIL() << "normals rasterized";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("render.normals"), std::string::npos) << e.what();
  }
  VerticesF v(3, 3);
  v.setConstant(0.5f);
  TrianglesI f(1, 3);
  f << 0, 1, 2;
  EXPECT_THROW(draw_alone(v, f, {}, CameraIntrinsics{}), Error);
  VerticesF bad = v;
  bad(1, 0) = std::numeric_limits<float>::quiet_NaN();
  try {
    draw_alone(bad, f, {1}, CameraIntrinsics{});
    FAIL() << "a NaN vertex drawn";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 1 is not finite"), std::string::npos) << e.what();
  }
  RenderOutput small;
  reset_render_output(CameraIntrinsics{64, 48, 60.0, 60.0, 32.0, 24.0}, RenderOptions{}, small);
  EXPECT_THROW(DepthRasterizer().draw(v, f, {1}, MeshWinding::kUnknown, CameraIntrinsics{},
                                      {small.depth, small.labels, small.mask}),
               Error);
}

}  // namespace
}  // namespace handforge::render
