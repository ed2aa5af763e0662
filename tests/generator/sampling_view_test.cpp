// Viewpoints, placement and shapes (generator/sampling/viewpoint.h, placement.h, shape_sampler.h).
#include <gtest/gtest.h>

#include "core/error.h"
#include "render/sensor/camera_presets.h"

#include <cmath>
#include <numbers>

#include "generator/sampling/placement.h"
#include "generator/sampling/pose_sampler.h"
#include "generator/sampling/shape_sampler.h"
#include "generator/sampling/viewpoint.h"
#include "render/hand/postures.h"

namespace handforge::generator {
namespace {

using namespace handforge::render;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;


TEST(Viewpoint, CompositionMatchesTheDocumentedAxes) {
  // Yaw +90 about y turns the thumb (+x) towards the camera (-z).
  EXPECT_TRUE((view_rotation(0, 0, 90) * Vector3d::UnitX()).isApprox(-Vector3d::UnitZ(), 1e-12));
  // Pitch +90 about x turns the fingers (-y) towards the camera (-z).
  EXPECT_TRUE((view_rotation(0, 90, 0) * -Vector3d::UnitY()).isApprox(-Vector3d::UnitZ(), 1e-12));
  // Roll +90 about z turns +x into +y (clockwise on screen); in-plane adds to it.
  EXPECT_TRUE((view_rotation(90, 0, 0) * Vector3d::UnitX()).isApprox(Vector3d::UnitY(), 1e-12));
  EXPECT_TRUE(view_rotation(30, 0, 0, 60).isApprox(view_rotation(90, 0, 0), 1e-12));
  // Order: R = Rz(roll) Rx(pitch) Ry(yaw).
  const Eigen::Matrix3d expected =
      (Eigen::AngleAxisd(0.3, Vector3d::UnitZ()) * Eigen::AngleAxisd(-0.4, Vector3d::UnitX()) *
       Eigen::AngleAxisd(1.1, Vector3d::UnitY())).toRotationMatrix();
  EXPECT_TRUE(view_rotation(0.3 * 180 / kPi, -0.4 * 180 / kPi, 1.1 * 180 / kPi)
                  .toRotationMatrix().isApprox(expected, 1e-12));
}

TEST(Viewpoint, AnglesRoundTrip) {
  Rng rng(5);
  for (int n = 0; n < 2000; ++n) {
    const double roll = rng.uniform(-179.9, 179.9), pitch = rng.uniform(-89.9, 89.9),
                 yaw = rng.uniform(-179.9, 179.9);
    double r, p, y;
    view_angles(view_rotation(roll, pitch, yaw).toRotationMatrix(), r, p, y);
    ASSERT_NEAR(r, roll, 1e-7);
    ASSERT_NEAR(p, pitch, 1e-7);
    ASSERT_NEAR(y, yaw, 1e-7);
  }
}

TEST(Viewpoint, ClassIdsAreTheDocumentedBins) {
  const ViewOptions o;
  EXPECT_EQ(view_class(o, -30, -60, -90), 0);
  EXPECT_EQ(view_class(o, 30, 60, 90), 134);  // upper bounds belong to the last bin
  EXPECT_EQ(view_class(o, -29, -59, -69), 1);  // yaw bin 1 = [-70, -50)
  EXPECT_EQ(view_class(o, -29, -35, -89), 9);  // pitch bin 1 = [-36, -12)
  EXPECT_EQ(view_class(o, -9, -59, -89), 45);  // roll bin 1 = [-10, 10)
  EXPECT_EQ(view_class(o, 31, 0, 0), -1);
  for (int id = 0; id < kViewClassCount; ++id)
    EXPECT_EQ(view_class_id(class_roll_bin(id), class_pitch_bin(id), class_yaw_bin(id)), id);
}

TEST(Viewpoint, GridCoversEveryClassWithTheRequestedCounts) {
  ViewOptions o;
  o.inplane_deg = {-20.0, 20.0};
  constexpr int per_class = 4;
  std::vector<int> counts(kViewClassCount, 0);
  for (uint64_t i = 0; i < per_class * kViewClassCount; ++i) {
    const Viewpoint v = sample_viewpoint(o, 11, i);
    ASSERT_GE(v.view_class, 0);
    ++counts[v.view_class];
    // The exact angles lie inside the bins of the class, and the rotation is made of them.
    EXPECT_EQ(view_class(o, v.roll_deg, v.pitch_deg, v.yaw_deg), v.view_class);
    EXPECT_GE(v.inplane_deg, -20.0);
    EXPECT_LE(v.inplane_deg, 20.0);
    EXPECT_TRUE(v.rotation.isApprox(view_rotation(v.roll_deg, v.pitch_deg, v.yaw_deg, v.inplane_deg)));
  }
  for (int c = 0; c < kViewClassCount; ++c) EXPECT_EQ(counts[c], per_class) << c;
  for (int c = 0; c < kViewClassCount; ++c) {
    EXPECT_EQ(grid_class_count(135 * 2500, c), 2500);  // the thesis' 337.5K set
    EXPECT_EQ(grid_class_count(140, c), c < 5 ? 2 : 1);
  }
}

TEST(Viewpoint, UniformModeIsUniformOverRotations) {
  ViewOptions o;
  o.mode = ViewMode::kUniform;
  constexpr int n = 20000;
  Eigen::Matrix3d mean = Eigen::Matrix3d::Zero();
  std::array<int, 8> angle_hist{};
  int in_grid = 0;
  for (int i = 0; i < n; ++i) {
    const Viewpoint v = sample_viewpoint(o, 2, i);
    const Eigen::Matrix3d r = v.rotation.toRotationMatrix();
    mean += r / n;
    // Haar measure: the rotation angle has density (1 - cos t) / pi on [0, pi].
    const double t = Eigen::AngleAxisd(v.rotation).angle();
    ++angle_hist[std::min(7, static_cast<int>(t / kPi * 8))];
    EXPECT_EQ(v.view_class, view_class(o, v.roll_deg, v.pitch_deg, v.yaw_deg));
    in_grid += v.view_class >= 0;
  }
  EXPECT_LT(mean.cwiseAbs().maxCoeff(), 0.03);  // E[R] = 0
  for (int b = 0; b < 8; ++b) {
    const double a = b * kPi / 8, c = (b + 1) * kPi / 8;
    const double p = ((c - std::sin(c)) - (a - std::sin(a))) / kPi;
    EXPECT_NEAR(angle_hist[b] / double(n), p, 0.012) << b;
  }
  // The grid covers 60 x 120 x 180 deg of roll x pitch x yaw: a small part of all rotations.
  EXPECT_GT(in_grid, 0);
  EXPECT_LT(in_grid, n / 4);
}

TEST(Viewpoint, BadRangesNameTheField) {
  ViewOptions o;
  o.pitch_deg = {-100.0, 10.0};
  EXPECT_THROW(o.validate(), Error);
  o = {};
  o.roll_deg = {10.0, -10.0};
  try {
    o.validate();
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("view.roll_deg"), std::string::npos) << e.what();
  }
  o = {};
  o.yaw_deg = {5.0, 5.0};
  EXPECT_THROW(o.validate(), Error);  // a grid needs a positive width
  o.mode = ViewMode::kUniform;
  EXPECT_NO_THROW(o.validate());
}

// Independent check of "inside the image": points on each joint sphere project inside.
bool spheres_visible(const CameraIntrinsics& cam, const std::array<Sphere, kHandSphereCount>& s) {
  for (const Sphere& sp : s)
    for (int a = 0; a < 12; ++a)
      for (int b = 0; b <= 6; ++b) {
        const double th = a * kPi / 6, ph = b * kPi / 6;
        const Vector3d p = sp.centre + sp.radius * Vector3d(std::sin(ph) * std::cos(th),
                                                            std::sin(ph) * std::sin(th), std::cos(ph));
        if (p.z() <= 0) return false;
        const Eigen::Vector2d uv = cam.project(p);
        if (uv.x() < 0 || uv.x() > cam.width - 1 || uv.y() < 0 || uv.y() > cam.height - 1) return false;
      }
  return true;
}

TEST(Placement, WholeHandInsideTheImageFor1000Samples) {
  const CameraIntrinsics cam = render::camera_preset("icvl").intrinsics;
  PlacementOptions o;
  ViewOptions vo;
  vo.mode = ViewMode::kUniform;
  PoseSamplerOptions po;
  po.sampler = "uniform";
  po.reject_collisions = false;
  const auto sampler = make_pose_sampler(po);
  const ShapeSamplerOptions so;
  int fallbacks = 0;
  for (uint64_t i = 0; i < 1000; ++i) {
    const HandShape shape = sample_shape(so, 9, i);
    const RestSkeleton skeleton = make_rest_skeleton(shape);
    Rng rng(i);
    HandPose pose = sampler->draw(i, rng);
    pose.rotation = sample_viewpoint(vo, 9, i).rotation;
    const Placement p = place_hand(o, cam, skeleton, pose, 9, i);
    pose.translation = p.translation;
    const PosedSkeleton posed = forward_kinematics(skeleton, pose);
    ASSERT_TRUE(spheres_visible(cam, hand_spheres(skeleton, posed))) << i;
    // The palm centre is where the placement says.
    const Eigen::Vector2d uv = cam.project(palm_centre(posed));
    EXPECT_NEAR(uv.x(), p.u, 1e-6);
    EXPECT_NEAR(uv.y(), p.v, 1e-6);
    EXPECT_NEAR(palm_centre(posed).z(), p.depth_m, 1e-9);
    if (p.depth_m == o.distance_m.max) ++fallbacks;
    else {
      EXPECT_GE(p.u, o.u_fraction.min * cam.width);
      EXPECT_LE(p.u, o.u_fraction.max * cam.width);
      EXPECT_GE(p.depth_m, o.distance_m.min);
    }
  }
  EXPECT_LT(fallbacks, 10);
}

TEST(Placement, TooNearForTheImageIsAClearError) {
  PlacementOptions o;
  o.distance_m = {0.06, 0.08};
  o.max_attempts = 4;
  const RestSkeleton skeleton = make_rest_skeleton(HandShape{});
  try {
    (void)place_hand(o, render::camera_preset("icvl").intrinsics, skeleton, posture("open"), 1, 0);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("placement.distance_m"), std::string::npos) << e.what();
  }
  o.distance_m = {0.5, 0.2};
  EXPECT_THROW(o.validate(), Error);
}

TEST(ShapeSampler, WithinRangesAndLeftFraction) {
  ShapeSamplerOptions o;
  o.left_fraction = 0.3;
  int left = 0;
  double lo = 1, hi = 0;
  for (uint64_t i = 0; i < 4000; ++i) {
    const HandShape s = sample_shape(o, 4, i);
    ASSERT_NO_THROW(s.validate());
    left += s.side == Side::kLeft;
    lo = std::min(lo, s.hand_length);
    hi = std::max(hi, s.hand_length);
  }
  EXPECT_NEAR(left / 4000.0, 0.3, 0.03);
  // The whole range is used.
  EXPECT_LT(lo, kHandLengthRange.min + 0.001);
  EXPECT_GT(hi, kHandLengthRange.max - 0.001);
  o.vary = false;
  HandShape ref = sample_shape(o, 4, 0);
  ref.side = Side::kRight;
  EXPECT_EQ(ref, HandShape{});
  o.hand_width_m = {0.05, 0.09};
  EXPECT_THROW(o.validate(), Error);
}

TEST(Rng, DrawsAreFixedAndInRange) {
  Rng a(123), b(123);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(a.bits(), b.bits());
  // mt19937_64's 10000th output for the default seed is fixed by the standard.
  std::mt19937_64 ref;
  ref.discard(9999);
  EXPECT_EQ(ref(), 9981545732273789042ULL);
  Rng r(1);
  double sum = 0, sum2 = 0;
  for (int i = 0; i < 20000; ++i) {
    const double u = r.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    const double g = r.normal();
    sum += g;
    sum2 += g * g;
    const uint64_t k = r.below(7);
    ASSERT_LT(k, 7u);
    const double t = r.truncated_normal(0.0, 1.0, 0.5, 0.7);
    ASSERT_GE(t, 0.5);
    ASSERT_LE(t, 0.7);
  }
  EXPECT_NEAR(sum / 20000, 0.0, 0.03);
  EXPECT_NEAR(sum2 / 20000, 1.0, 0.04);
}

}  // namespace
}  // namespace handforge::generator
