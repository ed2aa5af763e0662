// Ray caster and renderer against analytic truth and brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <cstring>
#include <limits>
#include <optional>
#include <unistd.h>
#include <set>

#include "core/error.h"
#include "render/hand/gltf_writer.h"
#include "render/hand/skinning.h"
#include "render/image/image_io.h"
#include "render/raycast/hand_renderer.h"
#include "render/raycast/primitive_meshes.h"
#include "render/raycast/ray_caster.h"
#include "render/raycast/renderer.h"
#include "render/sensor/camera_presets.h"

namespace handforge::render {
namespace {

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0;
}

// Bitwise equality of float images (0 vs -0 and NaN-safe: there are no NaNs in depth).
bool same_bits(const cv::Mat1f& a, const cv::Mat1f& b) {
  if (a.size() != b.size()) return false;
  for (int v = 0; v < a.rows; ++v)
    if (std::memcmp(a.ptr(v), b.ptr(v), a.cols * sizeof(float)) != 0) return false;
  return true;
}

CameraIntrinsics small_camera() { return {160, 120, 120.0, 120.0, 80.0, 60.0}; }

TEST(RayCaster, PlaneGivesItsDepthEverywhere) {
  RayCaster caster;
  VerticesF v;
  TrianglesI f;
  make_depth_plane(0.5, 10.0, v, f);
  caster.set_mesh(GeometryRole::kScene, v, f);
  const CameraIntrinsics camera = small_camera();
  RenderOptions options;
  options.normals = true;
  const RenderOutput out = render(caster, camera, options);
  for (int r = 0; r < camera.height; ++r)
    for (int c = 0; c < camera.width; ++c) {
      ASSERT_NEAR(out.depth(r, c), 0.5f, 1e-6f) << c << "," << r;
      ASSERT_EQ(out.labels(r, c), kLabelSceneObject);
      ASSERT_EQ(out.mask(r, c), 0);
      const cv::Vec3f n = out.normals(r, c);
      ASSERT_NEAR(n[2], -1.0f, 1e-6f);  // facing the camera
    }
}

TEST(RayCaster, TiltedPlaneMatchesRayPlaneIntersection) {
  // Plane through (0, 0, 0.6) with normal (0.3, -0.2, -1): depth z = t along (x, y, 1) rays.
  RayCaster caster;
  const Eigen::Vector3d p0(0, 0, 0.6), n = Eigen::Vector3d(0.3, -0.2, -1).normalized();
  const Eigen::Vector3d e1 = n.cross(Eigen::Vector3d::UnitX()).normalized(), e2 = n.cross(e1);
  VerticesF v(4, 3);
  const double h = 3.0;
  v.row(0) = (p0 - h * e1 - h * e2).cast<float>().transpose();
  v.row(1) = (p0 + h * e1 - h * e2).cast<float>().transpose();
  v.row(2) = (p0 + h * e1 + h * e2).cast<float>().transpose();
  v.row(3) = (p0 - h * e1 + h * e2).cast<float>().transpose();
  TrianglesI f(2, 3);
  f << 0, 1, 2, 0, 2, 3;
  caster.set_mesh(GeometryRole::kScene, v, f);
  const CameraIntrinsics camera = small_camera();
  const RenderOutput out = render(caster, camera);
  for (int r = 0; r < camera.height; r += 7)
    for (int c = 0; c < camera.width; c += 5) {
      const Eigen::Vector3d d = camera.ray(c, r);
      const double t = n.dot(p0) / n.dot(d);
      ASSERT_NEAR(out.depth(r, c), t, 2e-6 * t) << c << "," << r;
    }
}

TEST(RayCaster, SphereDepthAndSilhouetteRadius) {
  const double radius = 0.05, distance = 0.5;
  VerticesF v;
  TrianglesI f;
  make_icosphere(Eigen::Vector3f(0, 0, static_cast<float>(distance)), static_cast<float>(radius), 5, v, f);
  RayCaster caster;
  caster.set_mesh(GeometryRole::kForearm, v, f);
  const CameraIntrinsics camera{321, 241, 400.0, 400.0, 160.0, 120.0};
  const RenderOutput out = render(caster, camera);
  // The inscribed icosphere (s = 5: edges of ~2 degrees) lies between 0.9997 R and R.
  const double inner = radius * 0.9997;
  EXPECT_NEAR(out.depth(120, 160), distance - radius, radius - inner);
  const double tan_outer = std::tan(std::asin(radius / distance));
  const double tan_inner = std::tan(std::asin(inner / distance));
  int hits = 0;
  for (int r = 0; r < camera.height; ++r)
    for (int c = 0; c < camera.width; ++c) {
      const double rho = std::hypot(c - camera.cx, r - camera.cy) / camera.fx;  // tan of ray angle
      const bool hit = out.depth(r, c) > 0.0f;
      hits += hit;
      if (rho < tan_inner) {
        ASSERT_TRUE(hit) << c << "," << r;
      }
      if (rho > tan_outer) {
        ASSERT_FALSE(hit) << c << "," << r;
      }
      if (hit && rho < 0.8 * tan_inner) {
        // Exact ray-sphere depth; the polyhedron is inside the sphere, so no nearer than it.
        const Eigen::Vector3d d = camera.ray(c, r);
        const double b = d.z() * distance, a = d.squaredNorm();
        const double t = (b - std::sqrt(b * b - a * (distance * distance - radius * radius))) / a;
        ASSERT_GE(out.depth(r, c), t - 1e-6);
        ASSERT_LE(out.depth(r, c), t + 1.5 * (radius - inner) / d.z() + 1e-6);
      }
    }
  // Silhouette area: pi rho^2 for rho = f tan(asin(R / D)).
  const double area = M_PI * std::pow(camera.fx * tan_outer, 2);
  EXPECT_NEAR(hits, area, 0.01 * area);
}

// Octant labels 1..8 on an icosphere.
std::vector<uint8_t> octant_labels(const VerticesF& v, const TrianglesI& f, const Eigen::Vector3f& c) {
  std::vector<uint8_t> labels(f.rows());
  for (Eigen::Index t = 0; t < f.rows(); ++t) {
    const Eigen::Vector3f m = (v.row(f(t, 0)) + v.row(f(t, 1)) + v.row(f(t, 2))).transpose() / 3.0f - c;
    labels[t] = static_cast<uint8_t>(1 + (m.x() > 0) + 2 * (m.y() > 0) + 4 * (m.z() > 0));
  }
  return labels;
}

// Nearest hit of a ray from the origin over all triangles (Moeller-Trumbore in double), with the
// barycentric coordinates allowed `slack` beyond the triangle's edges.
double brute_force_depth(const VerticesF& v, const TrianglesI& f, const Eigen::Vector3d& d, int* tri,
                         double slack = 0.0) {
  double best = std::numeric_limits<double>::infinity();
  *tri = -1;
  for (Eigen::Index t = 0; t < f.rows(); ++t) {
    const Eigen::Vector3d a = v.row(f(t, 0)).cast<double>(), b = v.row(f(t, 1)).cast<double>(),
                          c = v.row(f(t, 2)).cast<double>();
    const Eigen::Vector3d e1 = b - a, e2 = c - a, p = d.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-15) continue;
    const Eigen::Vector3d s = -a;
    const double bu = s.dot(p) / det;
    const Eigen::Vector3d q = s.cross(e1);
    const double bv = d.dot(q) / det, tt = e2.dot(q) / det;
    if (bu < -slack || bv < -slack || bu + bv > 1 + slack || tt <= 0) continue;
    if (tt < best) best = tt, *tri = static_cast<int>(t);
  }
  return best;
}

TEST(RayCaster, LabelsAndDepthMatchBruteForceOverAllTriangles) {
  const Eigen::Vector3f centre(0.01f, -0.005f, 0.3f);
  VerticesF v;
  TrianglesI f;
  make_icosphere(centre, 0.04f, 2, v, f);
  const std::vector<uint8_t> labels = octant_labels(v, f, centre);
  RayCaster caster;
  caster.set_mesh(GeometryRole::kForearm, v, f, labels);
  CameraIntrinsics camera{80, 60, 60.0, 60.0, 40.0, 30.0};
  RenderOptions options;
  options.triangle_ids = true;
  const RenderOutput out = render(caster, camera, options);
  EXPECT_EQ(cv::countNonZero(out.triangle_ids >= 0), 0);  // ids are of the hand role only
  int hits = 0, grazing = 0;
  for (int r = 0; r < camera.height; ++r)
    for (int c = 0; c < camera.width; ++c) {
      int tri, tri_slack;
      const double t = brute_force_depth(v, f, camera.ray(c, r), &tri);
      // A ray within rounding of an edge or vertex (the float vertices are rounded by ~2e-8 m, a
      // few 1e-6 of this mesh's ~8 mm edges) may hit or miss: Embree's watertight test
      // (ray_caster.cpp) decides either way, e.g. at vertices on the sphere's silhouette.
      brute_force_depth(v, f, camera.ray(c, r), &tri_slack, 1e-5);
      if (tri_slack != tri) {
        ++grazing;
        continue;
      }
      if (tri < 0) {
        ASSERT_EQ(out.depth(r, c), 0.0f) << c << "," << r;
        continue;
      }
      ++hits;
      ASSERT_NEAR(out.depth(r, c), t, 1e-5) << c << "," << r;
      ASSERT_EQ(out.labels(r, c), labels[tri]) << c << "," << r;
    }
  EXPECT_GT(hits, 150);
  EXPECT_LE(grazing, 4);
}

// The hand's triangle ids come back from Embree's quads (quad_pairing.h): the hit half of a quad.
TEST(RayCaster, TriangleIdsAreTheBruteForceTriangle) {
  const Eigen::Vector3f centre(-0.005f, 0.01f, 0.28f);
  VerticesF v;
  TrianglesI f;
  make_icosphere(centre, 0.04f, 2, v, f);
  RayCaster caster;
  caster.set_mesh(GeometryRole::kHand, v, f, octant_labels(v, f, centre));
  CameraIntrinsics camera{80, 60, 60.0, 60.0, 40.0, 30.0};
  RenderOptions options;
  options.triangle_ids = true;
  const RenderOutput out = render(caster, camera, options);
  int hits = 0, near_edge = 0;
  for (int r = 0; r < camera.height; ++r)
    for (int c = 0; c < camera.width; ++c) {
      int tri, tri_slack;
      brute_force_depth(v, f, camera.ray(c, r), &tri);
      brute_force_depth(v, f, camera.ray(c, r), &tri_slack, 1e-5);
      if (tri_slack != tri) {  // on a shared edge either triangle holds the point
        ++near_edge;
        continue;
      }
      ASSERT_EQ(out.triangle_ids(r, c), tri) << c << "," << r;
      hits += tri >= 0;
    }
  EXPECT_GT(hits, 150);
  EXPECT_LE(near_edge, 4);
}

TEST(RayCaster, HandLabelsAreThePartOfTheHitTriangle) {
  HandRenderer renderer(make_capsule_hand_model({}, 12));
  HandPose pose;
  pose.translation = {0.0, 0.08, 0.45};
  HandRenderOptions options;
  options.render.triangle_ids = true;
  options.render.normals = true;
  const HandRenderResult result = renderer.render(pose, std::nullopt, CameraIntrinsics{}, options);
  const RenderOutput& out = result.image;
  int hits = 0;
  for (int r = 0; r < out.depth.rows; ++r)
    for (int c = 0; c < out.depth.cols; ++c) {
      const int tri = out.triangle_ids(r, c);
      ASSERT_EQ(tri >= 0, out.depth(r, c) > 0.0f);
      if (tri < 0) {
        ASSERT_EQ(out.labels(r, c), 0);
        continue;
      }
      ++hits;
      ASSERT_EQ(out.labels(r, c), renderer.model().mesh.triangle_part[tri]);
      ASSERT_EQ(out.mask(r, c), out.labels(r, c) <= 16 ? 255 : 0);
      ASSERT_NEAR(cv::norm(out.normals(r, c)), 1.0, 1e-5);
    }
  EXPECT_GT(hits, 1000);
  std::set<int> parts(out.labels.begin(), out.labels.end());
  EXPECT_EQ(parts.size(), 17u);  // background + all 16 parts of an open hand seen from the palm
}

std::vector<HandPose> test_poses() {
  std::vector<HandPose> poses;
  for (int i = 0; i < 4; ++i) {
    HandPose p;
    p.translation = {0.01 * i, 0.07, 0.42 + 0.03 * i};
    p.rotation = Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d(0.2, 1.0, 0.1).normalized());
    for (int f = 0; f < kFingerCount; ++f) {
      p.angles[finger_angle(f, 0)] = 0.25 * i;
      p.angles[finger_angle(f, 2)] = 0.3 * i;
    }
    poses.push_back(p);
  }
  return poses;
}

TEST(RayCaster, RefitAndFullRebuildGiveIdenticalImages) {
  const HandModel model = make_capsule_hand_model({}, 16);
  HandRenderer refit(model), rebuild(model);
  rebuild.ray_caster().set_refit(false);
  HandRenderOptions options;
  options.render.triangle_ids = true;
  for (const HandPose& pose : test_poses()) {
    const HandRenderResult a = refit.render(pose, std::nullopt, CameraIntrinsics{}, options);
    const HandRenderResult b = rebuild.render(pose, std::nullopt, CameraIntrinsics{}, options);
    // A caster built from scratch for this frame only.
    RayCaster fresh;
    fresh.set_mesh(GeometryRole::kHand, refit.posed_vertices(), model.mesh.triangles,
                   model.mesh.triangle_part);
    const RenderOutput c = render(fresh, CameraIntrinsics{}, options.render);
    EXPECT_GT(cv::countNonZero(a.image.depth), 500);
    EXPECT_TRUE(same_bits(a.image.depth, b.image.depth));
    EXPECT_TRUE(same_bits(a.image.depth, c.depth));
    EXPECT_TRUE(same(a.image.labels, b.image.labels));
    EXPECT_TRUE(same(a.image.labels, c.labels));
  }
}

TEST(RayCaster, IdenticalImagesAtOneAndTwoThreads) {
  HandRenderer renderer(make_capsule_hand_model({}, 16));
  HandRenderOptions one, two;
  two.render.threads = 2;
  one.render.normals = two.render.normals = true;
  for (const HandPose& pose : test_poses()) {
    const HandRenderResult a = renderer.render(pose, std::nullopt, CameraIntrinsics{}, one);
    const HandRenderResult b = renderer.render(pose, std::nullopt, CameraIntrinsics{}, two);
    EXPECT_TRUE(same_bits(a.image.depth, b.image.depth));
    EXPECT_TRUE(same(a.image.labels, b.image.labels));
    EXPECT_TRUE(same(a.image.normals, b.image.normals));
  }
}

// Rendering into a reused result (the PSO's hypotheses) gives the images of a fresh render, byte
// for byte: the previous pose's hits are cleared, another camera size reallocates, and images no
// longer asked for are released.
TEST(HandRenderer, RenderingIntoAReusedResultEqualsAFreshRender) {
  HandRenderer renderer(make_capsule_hand_model({}, 16));
  HandRenderOptions with_extras;
  with_extras.render.normals = with_extras.render.triangle_ids = true;
  HandRenderResult reused;
  const std::vector<HandPose> poses = test_poses();
  const CameraIntrinsics cameras[] = {CameraIntrinsics{}, small_camera(), small_camera(), CameraIntrinsics{}};
  for (size_t i = 0; i < poses.size() * 2; ++i) {
    const HandPose& pose = poses[i % poses.size()];
    const CameraIntrinsics& camera = cameras[i % 4];
    const HandRenderOptions& options = i % 3 == 0 ? with_extras : HandRenderOptions{};
    renderer.render(pose, std::nullopt, camera, options, reused);
    const HandRenderResult fresh = renderer.render(pose, std::nullopt, camera, options);
    EXPECT_GT(cv::countNonZero(fresh.image.depth), 100) << i;
    EXPECT_TRUE(same_bits(reused.image.depth, fresh.image.depth)) << i;
    EXPECT_TRUE(same(reused.image.labels, fresh.image.labels)) << i;
    EXPECT_TRUE(same(reused.image.mask, fresh.image.mask)) << i;
    EXPECT_EQ(reused.image.normals.empty(), fresh.image.normals.empty()) << i;
    if (!fresh.image.normals.empty()) {
      EXPECT_TRUE(same(reused.image.normals, fresh.image.normals)) << i;
    }
    EXPECT_EQ(reused.image.triangle_ids.empty(), fresh.image.triangle_ids.empty()) << i;
    if (!fresh.image.triangle_ids.empty()) {
      EXPECT_TRUE(same(reused.image.triangle_ids, fresh.image.triangle_ids)) << i;
    }
    EXPECT_EQ(reused.image.region, fresh.image.region) << i;
    EXPECT_EQ(reused.image.cast_pixels, fresh.image.cast_pixels) << i;
    EXPECT_EQ(reused.visible, fresh.visible) << i;
  }
}

TEST(RayCaster, BoxCullingAndEveryTraceModeGiveTheSameImage) {
  HandRenderer renderer(make_capsule_hand_model({}, 16));
  for (const HandPose& pose : test_poses()) {
    HandRenderOptions culled, full;
    full.render.cull_to_bounds = false;
    const HandRenderResult a = renderer.render(pose, std::nullopt, CameraIntrinsics{}, culled);
    const HandRenderResult b = renderer.render(pose, std::nullopt, CameraIntrinsics{}, full);
    EXPECT_LT(a.image.region.area(), b.image.region.area());
    EXPECT_TRUE(same_bits(a.image.depth, b.image.depth));
    EXPECT_TRUE(same(a.image.labels, b.image.labels));
    for (RowMode mode : {RowMode::kPacket8, RowMode::kPacket16, RowMode::kStream, RowMode::kSingle}) {
      HandRenderOptions m;
      m.render.row_mode = mode;
      const HandRenderResult c = renderer.render(pose, std::nullopt, CameraIntrinsics{}, m);
      EXPECT_TRUE(same(a.image.labels, c.image.labels));
      EXPECT_LE(cv::norm(a.image.depth, c.image.depth, cv::NORM_INF), 1e-6);
    }
  }
}

TEST(RayCaster, CoverageCullingWithForearmAndBackgroundEqualsCastingEveryPixel) {
  HandRenderer renderer(make_capsule_hand_model({}, 16));
  int frame = 0;
  for (const HandPose& pose : test_poses()) {
    HandRenderOptions culled;
    culled.render.normals = true;
    culled.background_depth_m = 0.6 + 0.05 * frame;
    if (frame++ % 2 == 0) culled.forearm = ForearmParams{0.2, 20.0, -10.0};
    HandRenderOptions full = culled;
    full.render.cull_to_bounds = false;
    const HandRenderResult a = renderer.render(pose, std::nullopt, CameraIntrinsics{}, culled);
    const HandRenderResult b = renderer.render(pose, std::nullopt, CameraIntrinsics{}, full);
    // The plane fills the image, yet only the hand's and forearm's pixels are cast.
    EXPECT_LT(a.image.cast_pixels, b.image.cast_pixels / 4);
    EXPECT_EQ(cv::countNonZero(b.image.labels == kLabelSceneObject) + cv::countNonZero(b.image.mask) +
                  cv::countNonZero(b.image.labels == kPartForearm),
              CameraIntrinsics{}.width * CameraIntrinsics{}.height);
    EXPECT_TRUE(same_bits(a.image.depth, b.image.depth));
    EXPECT_TRUE(same(a.image.labels, b.image.labels));
    EXPECT_LE(cv::norm(a.image.normals, b.image.normals, cv::NORM_INF), 1e-6);
  }
}

TEST(Coverage, HoldsEveryHitPixelAndBoundsEachRowsOccluders) {
  HandRenderer renderer(make_capsule_hand_model({}, 12));
  HandPose pose;
  pose.translation = {0.02, 0.0, 0.5};
  HandRenderOptions options;
  options.forearm = ForearmParams{0.15, 0.0, 0.0};
  // Without noise queries (and without a plane) the rays are box-culled and the scene knows no
  // extents: every row may hold an occluder anywhere, the conservative answer.
  renderer.render(pose, std::nullopt, CameraIntrinsics{}, options);
  {
    float lo = 0, hi = 0, z_min = 1;
    ASSERT_TRUE(renderer.scene().occluder_row_extent(0, lo, hi, z_min));
    EXPECT_TRUE(std::isinf(lo) && lo < 0 && std::isinf(hi) && hi > 0);
    EXPECT_EQ(z_min, 0.0f);
  }
  options.noise_queries = true;
  const HandRenderResult r = renderer.render(pose, std::nullopt, CameraIntrinsics{}, options);
  const SceneQuery& scene = renderer.scene();
  for (int v = 0; v < r.image.depth.rows; ++v) {
    float lo = 0, hi = 0, z_min = 0;
    ASSERT_TRUE(scene.occluder_row_extent(v, lo, hi, z_min));
    ASSERT_GT(z_min, 0.3f);
    for (int u = 0; u < r.image.depth.cols; ++u)
      if (r.image.depth(v, u) > 0.0f) {
        EXPECT_LE(lo, u) << "row " << v;
        EXPECT_GE(hi, u) << "row " << v;
        EXPECT_LE(z_min, r.image.depth(v, u));
      }
  }
  // Rows above the fingertips and below the forearm's end meet nothing.
  float lo = 0, hi = 0, z_min = 0;
  ASSERT_TRUE(scene.occluder_row_extent(0, lo, hi, z_min));
  EXPECT_GT(lo, hi);
}

TEST(ProjectedBox, ContainsTheGeometryAndFallsBackBehindTheCamera) {
  const CameraIntrinsics camera;
  const Eigen::AlignedBox3f box(Eigen::Vector3f(-0.05f, -0.05f, 0.4f), Eigen::Vector3f(0.05f, 0.05f, 0.5f));
  const cv::Rect r = projected_box(camera, box, 0);
  // Nearest face at z = 0.4: u = 160 +- 240.99 * 0.125 = 160 +- 30.1.
  EXPECT_LE(r.x, 160 - 30);
  EXPECT_GE(r.x + r.width - 1, 160 + 30);
  EXPECT_LT(r.width, 70);
  const Eigen::AlignedBox3f crossing(Eigen::Vector3f(-0.05f, -0.05f, -0.1f), Eigen::Vector3f(0.05f, 0.05f, 0.5f));
  EXPECT_EQ(projected_box(camera, crossing, 2), cv::Rect(0, 0, camera.width, camera.height));
  const Eigen::AlignedBox3f outside(Eigen::Vector3f(5.0f, 5.0f, 0.4f), Eigen::Vector3f(6.0f, 6.0f, 0.5f));
  EXPECT_TRUE(projected_box(camera, outside, 2).empty());
  Eigen::AlignedBox3f empty;
  empty.setEmpty();
  EXPECT_TRUE(projected_box(camera, empty, 2).empty());
}

TEST(RayCaster, ViewBoundsAreTheExtremeDirectionsOfTheVertices) {
  VerticesF v;
  TrianglesI f;
  make_icosphere(Eigen::Vector3f(0.03f, -0.02f, 0.4f), 0.05f, 2, v, f);
  v.conservativeResize(v.rows() - 3, 3);  // a count that is not a multiple of four
  f.resize(1, 3);
  f << 0, 1, 2;
  RayCaster caster;
  EXPECT_FALSE(caster.view_bounds());
  caster.set_mesh(GeometryRole::kScene, v, f);
  Eigen::AlignedBox2f expected;
  expected.setEmpty();
  for (int i = 0; i < v.rows(); ++i) expected.extend(Eigen::Vector2f(v(i, 0) / v(i, 2), v(i, 1) / v(i, 2)));
  const std::optional<Eigen::AlignedBox2f> view = caster.view_bounds();
  ASSERT_TRUE(view);
  EXPECT_EQ(view->min(), expected.min());
  EXPECT_EQ(view->max(), expected.max());
  EXPECT_EQ(caster.bounds().min(), v.colwise().minCoeff().transpose());
  EXPECT_EQ(caster.bounds().max(), v.colwise().maxCoeff().transpose());
  // The pixels of those directions hold every pixel centre the mesh covers.
  const CameraIntrinsics camera = small_camera();
  const cv::Rect box = projected_box(camera, *view, 0);
  for (int i = 0; i < v.rows(); ++i) {
    const Eigen::Vector2d uv = camera.project(v.row(i).transpose().cast<double>());
    EXPECT_TRUE(box.contains(cv::Point(static_cast<int>(std::round(uv.x())), static_cast<int>(std::round(uv.y())))));
  }
  v(5, 2) = 0.0005f;  // a vertex nearer than 1 mm: directions unbounded
  caster.update_vertices(GeometryRole::kScene, v);
  EXPECT_FALSE(caster.view_bounds());
}

TEST(RayCaster, BoxCullingIsExactWhenTheHandCrossesTheImageBorder) {
  HandRenderer renderer(make_capsule_hand_model({}, 12));
  HandPose pose;
  pose.translation = {0.2, 0.05, 0.35};  // partly outside the right border
  HandRenderOptions culled, full;
  full.render.cull_to_bounds = false;
  const HandRenderResult a = renderer.render(pose, std::nullopt, CameraIntrinsics{}, culled);
  const HandRenderResult b = renderer.render(pose, std::nullopt, CameraIntrinsics{}, full);
  EXPECT_GT(cv::countNonZero(a.image.depth.col(319)), 0);
  EXPECT_TRUE(same_bits(a.image.depth, b.image.depth));
}

TEST(SceneQuery, MatchesTheCameraRaysAndHonoursTheRange) {
  VerticesF v;
  TrianglesI f;
  make_icosphere(Eigen::Vector3f(0, 0, 0.5f), 0.05f, 3, v, f);
  RayCaster caster;
  caster.set_mesh(GeometryRole::kForearm, v, f);
  const CameraIntrinsics camera = small_camera();
  const RenderOutput out = render(caster, camera);
  std::vector<Eigen::Vector3f> origins, directions;
  std::vector<std::pair<int, int>> pixels;
  for (int r = 0; r < camera.height; r += 3)
    for (int c = 0; c < camera.width; c += 3) {
      origins.push_back(Eigen::Vector3f::Zero());
      directions.push_back(camera.ray(c, r).cast<float>());
      pixels.push_back({c, r});
    }
  std::vector<float> t;
  std::vector<uint8_t> label;
  const SceneQuery& query = caster;
  query.intersect(origins, directions, 0.0f, INFINITY, t, label);
  int hits = 0;
  for (size_t i = 0; i < pixels.size(); ++i) {
    const float d = out.depth(pixels[i].second, pixels[i].first);
    if (d == 0.0f) {
      EXPECT_TRUE(std::isinf(t[i]));
      EXPECT_EQ(label[i], 0);
    } else {
      ++hits;
      EXPECT_NEAR(t[i], d, 1e-6);
      EXPECT_EQ(label[i], kPartForearm);
    }
  }
  EXPECT_GT(hits, 40);
  // From inside the sphere outwards along +z: the far side at 0.55 (within tessellation).
  query.intersect({Eigen::Vector3f(0, 0, 0.5f)}, {Eigen::Vector3f(0, 0, 2.0f)}, 0.0f, INFINITY, t, label);
  EXPECT_NEAR(t[0] * 2.0f, 0.05f, 1e-3f);  // t is in units of the (non-unit) direction
  // The range excludes the near side: only the far side remains.
  query.intersect({Eigen::Vector3f::Zero()}, {Eigen::Vector3f::UnitZ()}, 0.5f, 10.0f, t, label);
  EXPECT_NEAR(t[0], 0.55f, 1e-3f);
  query.intersect({Eigen::Vector3f::Zero()}, {Eigen::Vector3f::UnitZ()}, 0.0f, 0.4f, t, label);
  EXPECT_TRUE(std::isinf(t[0]));
  EXPECT_THROW(query.intersect({Eigen::Vector3f::Zero()}, {}, 0.0f, 1.0f, t, label), Error);
}

TEST(RayCaster, RejectsBadMeshes) {
  RayCaster caster;
  VerticesF v;
  TrianglesI f;
  make_icosphere(Eigen::Vector3f(0, 0, 0.5f), 0.05f, 1, v, f);
  EXPECT_THROW(caster.set_mesh(GeometryRole::kHand, v, f), Error);  // hand needs labels
  EXPECT_THROW(caster.set_mesh(GeometryRole::kForearm, v, f, {1, 2}), Error);
  TrianglesI bad = f;
  bad(0, 0) = static_cast<int>(v.rows());
  EXPECT_THROW(caster.set_mesh(GeometryRole::kForearm, v, bad), Error);
  VerticesF nan = v;
  nan(3, 1) = NAN;
  EXPECT_THROW(caster.set_mesh(GeometryRole::kForearm, nan, f), Error);
  EXPECT_THROW(caster.update_vertices(GeometryRole::kHand, v), Error);  // nothing to update
  caster.set_mesh(GeometryRole::kForearm, v, f);
  EXPECT_TRUE(caster.has(GeometryRole::kForearm));
  EXPECT_THROW(caster.update_vertices(GeometryRole::kForearm, v.topRows(5)), Error);
  // A non-finite coordinate in the vectorised part or the tail of the update: refused with its
  // vertex, and the caster keeps the mesh it had.
  const RenderOutput before = render(caster, small_camera());
  for (const Eigen::Index i : {Eigen::Index{5}, v.rows() - 1}) {
    VerticesF moved = v;
    moved.col(2).array() += 0.1f;
    moved(i, 2) = INFINITY;
    try {
      caster.update_vertices(GeometryRole::kForearm, moved);
      ADD_FAILURE() << "vertex " << i << " accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("vertex " + std::to_string(i) + " is not finite"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(same_bits(render(caster, small_camera()).depth, before.depth));
  }
  caster.clear(GeometryRole::kForearm);
  EXPECT_FALSE(caster.has(GeometryRole::kForearm));
  EXPECT_TRUE(caster.bounds().isEmpty());
  const RenderOutput out = render(caster, small_camera());
  EXPECT_EQ(cv::countNonZero(out.depth), 0);
}

// The generator's forearm comes and goes between frames: clear() keeps the geometry disabled, and
// set_mesh with the same triangles re-enables and refits it. The image must be the one a caster
// built for that mesh alone gives.
TEST(RayCaster, ClearedMeshSetAgainEqualsAFreshCaster) {
  VerticesF near_v, far_v;
  TrianglesI f, f2;
  make_icosphere(Eigen::Vector3f(-0.02f, 0.01f, 0.45f), 0.05f, 2, near_v, f);
  make_icosphere(Eigen::Vector3f(0.03f, -0.02f, 0.6f), 0.08f, 2, far_v, f2);
  ASSERT_TRUE(f == f2);
  RayCaster reused;
  reused.set_mesh(GeometryRole::kForearm, near_v, f);
  EXPECT_GT(cv::countNonZero(render(reused, small_camera()).depth), 100);
  reused.clear(GeometryRole::kForearm);
  EXPECT_FALSE(reused.has(GeometryRole::kForearm));
  EXPECT_EQ(cv::countNonZero(render(reused, small_camera()).depth), 0);
  EXPECT_THROW(reused.update_vertices(GeometryRole::kForearm, far_v), Error);  // cleared: set_mesh first
  reused.set_mesh(GeometryRole::kForearm, far_v, f);
  EXPECT_TRUE(reused.has(GeometryRole::kForearm));

  RayCaster fresh;
  fresh.set_mesh(GeometryRole::kForearm, far_v, f);
  const RenderOutput a = render(reused, small_camera()), b = render(fresh, small_camera());
  EXPECT_GT(cv::countNonZero(a.depth), 100);
  EXPECT_TRUE(same_bits(a.depth, b.depth));
  EXPECT_TRUE(same(a.labels, b.labels));
  EXPECT_TRUE(reused.bounds().isApprox(fresh.bounds()));
}

TEST(HandRenderer, JointsUvdAndVisibility) {
  HandRenderer renderer(make_capsule_hand_model({}, 12));
  HandPose pose;
  pose.translation = {0.0, 0.08, 0.45};
  const CameraIntrinsics camera;
  const HandRenderResult open = renderer.render(pose, std::nullopt, camera);
  const PosedSkeleton fk = forward_kinematics(make_rest_skeleton({}), pose);
  for (int j = 0; j < kJointCount; ++j) {
    EXPECT_NEAR((open.joints[j] - fk.joints[j]).norm(), 0.0, 1e-12);
    const Eigen::Vector2d uv = camera.project(fk.joints[j]);
    EXPECT_NEAR(open.uvd[j].x(), uv.x(), 1e-9);
    EXPECT_NEAR(open.uvd[j].z(), 1000.0 * fk.joints[j].z(), 1e-9);
    EXPECT_TRUE(open.visible[j]) << joint_name(j);  // flat open hand facing the camera
  }
  // A wall in front of the hand hides every joint (and labels it a scene object).
  HandRenderOptions wall;
  wall.background_depth_m = 0.3;
  const HandRenderResult hidden = renderer.render(pose, std::nullopt, camera, wall);
  for (int j = 0; j < kJointCount; ++j) EXPECT_FALSE(hidden.visible[j]) << joint_name(j);
  EXPECT_EQ(hidden.image.labels(0, 0), kLabelSceneObject);
  // A wall behind it hides nothing; the hand keeps its labels in front of it.
  wall.background_depth_m = 0.8;
  const HandRenderResult behind = renderer.render(pose, std::nullopt, camera, wall);
  for (int j = 0; j < kJointCount; ++j) EXPECT_TRUE(behind.visible[j]) << joint_name(j);
  EXPECT_TRUE(same(behind.image.mask, open.image.mask));
  // Back of the hand to the camera, fingers curled: the curled fingertips are behind the palm.
  HandPose fist = pose;
  fist.rotation = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY());
  for (int f = 1; f < kFingerCount; ++f) {
    fist.angles[finger_angle(f, 0)] = 1.4;
    fist.angles[finger_angle(f, 2)] = 1.5;
    fist.angles[finger_angle(f, 3)] = 1.0;
  }
  const HandRenderResult back = renderer.render(fist, std::nullopt, camera);
  // The middle tip lies behind the palm. (The other curled tips can show through the gaps between
  // the capsule fixture's palm capsules, and are then rightly visible.)
  EXPECT_FALSE(back.visible[kMiddleTip]);
  EXPECT_TRUE(back.visible[kWrist]);
}

}  // namespace
}  // namespace handforge::render

// ---- the `render` and `cameras` verbs, end to end ----

namespace handforge::render {
namespace {

namespace fs = std::filesystem;

int run_cli(const std::string& args, const fs::path& log) {
  const std::string command = std::string(HANDFORGE_CLI) + " " + args + " > " + log.string() + " 2>&1";
  return std::system(command.c_str());
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class RenderVerb : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("handforge_render_verb_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    model_ = (dir_ / "capsules.glb").string();
    if (!fs::exists(model_)) write_glb(make_capsule_hand_model({}, 12), model_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  std::string model_;
};

TEST_F(RenderVerb, WritesAllFilesConsistentWithEachOther) {
  const fs::path prefix = dir_ / "out" / "frame";
  ASSERT_EQ(run_cli("render --camera icvl --posture open --model " + model_ +
                        " --view 0,10,20 --distance 0.45 --out " + prefix.string(), dir_ / "log"), 0)
      << slurp(dir_ / "log");
  const cv::Mat1f depth = read_depth_png(prefix.string() + ".depth.png");
  const cv::Mat1b labels = read_label_png(prefix.string() + ".label.png");
  const ExrFrame exr = read_exr(prefix.string() + ".exr");
  EXPECT_TRUE(fs::exists(prefix.string() + ".preview.png"));
  ASSERT_EQ(depth.size(), cv::Size(320, 240));
  EXPECT_EQ(exr.camera, (CameraIntrinsics{320, 240, 240.99, 240.96, 160.0, 120.0}));
  EXPECT_EQ(cv::norm(exr.labels, labels, cv::NORM_INF), 0.0);
  // The PNG is the EXR depth rounded to millimetres.
  EXPECT_LE(cv::norm(exr.depth, depth, cv::NORM_INF), 0.0005 + 1e-6);
  EXPECT_GT(cv::countNonZero(labels), 1000);
  const nlohmann::json j = nlohmann::json::parse(slurp(prefix.string() + ".json"));
  ASSERT_EQ(j["joints"].size(), 21u);
  // The palm centre sits on the optical axis at the requested distance.
  Eigen::Vector3d palm = Eigen::Vector3d::Zero();
  for (int k : {0, 5, 9, 13, 17})
    palm += Eigen::Vector3d(j["joints"][k]["xyz_m"][0], j["joints"][k]["xyz_m"][1], j["joints"][k]["xyz_m"][2]);
  palm /= 5.0;
  EXPECT_NEAR((palm - Eigen::Vector3d(0, 0, 0.45)).norm(), 0.0, 1e-9);
  // uvd of every joint is its projection, d in mm.
  for (const auto& joint : j["joints"]) {
    const Eigen::Vector3d p(joint["xyz_m"][0], joint["xyz_m"][1], joint["xyz_m"][2]);
    const Eigen::Vector2d uv = exr.camera.project(p);
    EXPECT_NEAR(joint["uvd"][0].get<double>(), uv.x(), 1e-9);
    EXPECT_NEAR(joint["uvd"][2].get<double>(), 1000 * p.z(), 1e-9);
  }
  EXPECT_FALSE(j["pose"].is_null());
  EXPECT_EQ(j["camera"]["name"], "icvl");
  for (const auto& e : fs::recursive_directory_iterator(dir_)) EXPECT_NE(e.path().extension(), ".tmp");
}

TEST_F(RenderVerb, BadInputIsOneLineAndNonZero) {
  EXPECT_NE(run_cli("render --camera nope --posture open --out " + (dir_ / "x").string(), dir_ / "log"), 0);
  EXPECT_NE(slurp(dir_ / "log").find("camera preset 'nope'"), std::string::npos);
  // A pose outside the joint limits without --clamp.
  nlohmann::json angles;
  for (int a = 0; a < kCoreAngleCount; ++a) angles[std::string(angle_name(a))] = 0.0;
  angles["index_pip_flex"] = 3.0;
  std::ofstream(dir_ / "pose.json") << nlohmann::json{{"angles_rad", angles}}.dump();
  const std::string pose_args = "render --pose " + (dir_ / "pose.json").string() + " --distance 0.5 --model " +
                                model_ + " --out " + (dir_ / "clamped").string();
  EXPECT_NE(run_cli(pose_args, dir_ / "log"), 0);
  const std::string log = slurp(dir_ / "log");
  EXPECT_NE(log.find("index_pip_flex"), std::string::npos) << log;
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
  EXPECT_FALSE(fs::exists(dir_ / "clamped.depth.png"));
  EXPECT_EQ(run_cli(pose_args + " --clamp", dir_ / "log"), 0) << slurp(dir_ / "log");
  EXPECT_TRUE(fs::exists(dir_ / "clamped.depth.png"));
}

TEST_F(RenderVerb, ForearmAddsLabel17PixelsAndBadLengthsAreRefused) {
  const std::string args = "render --camera icvl --posture open --model " + model_ + " --distance 0.45 --out ";
  ASSERT_EQ(run_cli(args + (dir_ / "bare").string(), dir_ / "log"), 0) << slurp(dir_ / "log");
  ASSERT_EQ(run_cli(args + (dir_ / "arm").string() + " --forearm 0.25,10,-5", dir_ / "log"), 0) << slurp(dir_ / "log");
  const cv::Mat1b bare = read_label_png((dir_ / "bare.label.png").string());
  const cv::Mat1b arm = read_label_png((dir_ / "arm.label.png").string());
  EXPECT_GT(cv::countNonZero(arm == kPartForearm), cv::countNonZero(bare == kPartForearm) + 300);
  EXPECT_NE(run_cli(args + (dir_ / "long").string() + " --forearm 0.9", dir_ / "log"), 0);
  const std::string log = slurp(dir_ / "log");
  EXPECT_NE(log.find("forearm.length_m"), std::string::npos) << log;
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
  EXPECT_FALSE(fs::exists(dir_ / "long.depth.png"));
}

TEST_F(RenderVerb, CamerasListsEveryPreset) {
  ASSERT_EQ(run_cli("cameras --json", dir_ / "log"), 0);
  const nlohmann::json j = nlohmann::json::parse(slurp(dir_ / "log"));
  ASSERT_EQ(j.size(), camera_presets().size());
  EXPECT_EQ(j[0]["name"], "icvl");
  EXPECT_EQ(j[0]["fx"], 240.99);
}

}  // namespace
}  // namespace handforge::render
