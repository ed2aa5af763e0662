// Clutter placement (generator/sampling/clutter_sampler.h, hand_keepout.h, frame_sampler.h): present
// at probability 1 and absent at 0, within the configured counts, shapes and sizes, clear of the
// hand, the palm's line of sight and the background plane, and drawn from its own stream so that
// everything else about a frame is what it is without clutter.
#include <gtest/gtest.h>

#include <map>

#include "generator/sampling/frame_sampler.h"
#include "generator/sampling/hand_keepout.h"
#include "render/hand/kinematics.h"
#include "render/sensor/camera_presets.h"

namespace handforge::generator {
namespace {

using namespace handforge::render;

SamplingConfig cluttered(double probability) {
  SamplingConfig c;
  c.forearm.probability = 0.5;
  c.background.probability = 0.5;
  c.clutter.probability = probability;
  c.clutter.count = {2, 4};
  return c;
}

FrameSpec without_clutter(FrameSpec f) {
  f.clutter.clear();
  return f;
}

TEST(ClutterSampling, PresentAtProbabilityOneAbsentAtZeroAndOtherwiseTheSameFrame) {
  const CameraIntrinsics camera = camera_preset("icvl").intrinsics;
  const FrameSampler none(cluttered(0.0), camera), all(cluttered(1.0), camera), off(SamplingConfig{}, camera);
  SamplingConfig plain = cluttered(0.0);
  plain.clutter = ClutterOptions{};
  const FrameSampler reference(plain, camera);
  size_t objects = 0;
  for (uint64_t i = 0; i < 60; ++i) {
    const FrameSpec a = all.frame(9, i);
    EXPECT_TRUE(none.frame(9, i).clutter.empty());
    EXPECT_TRUE(off.frame(9, i).clutter.empty());
    // Its own stream: pose, view, placement, forearm, background and noise seed are untouched.
    EXPECT_EQ(without_clutter(a), reference.frame(9, i));
    EXPECT_LE(a.clutter.size(), 4u);
    objects += a.clutter.size();
  }
  // Placements are rejected now and then, rarely all of an object's attempts.
  EXPECT_GT(objects, 60u * 2);
}

TEST(ClutterSampling, ObjectsFollowTheOptions) {
  SamplingConfig c = cluttered(1.0);
  c.clutter.shapes = {"sphere", "cylinder"};
  c.clutter.size_m = {0.05, 0.08};
  const CameraIntrinsics camera = camera_preset("icvl").intrinsics;
  const FrameSampler sampler(c, camera);
  std::map<ClutterShape, int> shapes;
  for (uint64_t i = 0; i < 60; ++i) {
    const FrameSpec f = sampler.frame(3, i);
    for (const ClutterObject& o : f.clutter) {
      ASSERT_NO_THROW(o.validate());
      ++shapes[o.shape];
      EXPECT_NE(o.shape, ClutterShape::kBox);
      EXPECT_GE(2.0 * o.half_size.minCoeff(), 0.05 - 1e-12);
      EXPECT_LE(2.0 * o.half_size.maxCoeff(), 0.08 + 1e-12);
      // In the camera's view (its centre projects inside the image) and not too near the camera.
      const Eigen::Vector2d uv = camera.project(o.centre);
      EXPECT_TRUE(uv.x() >= 0 && uv.x() < camera.width && uv.y() >= 0 && uv.y() < camera.height);
      EXPECT_GE(o.centre.z() - bounding_radius(o), kClutterMinDepthM);
      EXPECT_GE(o.centre.z() - f.palm_depth_m, c.clutter.depth_offset_m.min - 1e-12);
      EXPECT_LE(o.centre.z() - f.palm_depth_m, c.clutter.depth_offset_m.max + 1e-12);
      if (f.background_depth_m) {
        EXPECT_LE(o.centre.z() + bounding_radius(o) + c.clutter.clearance_m, *f.background_depth_m);
      }
    }
  }
  EXPECT_GT(shapes[ClutterShape::kSphere], 10);
  EXPECT_GT(shapes[ClutterShape::kCylinder], 10);
}

TEST(ClutterSampling, ObjectsKeepClearOfTheHandAndThePalmsLineOfSight) {
  const SamplingConfig c = cluttered(1.0);
  const FrameSampler sampler(c, camera_preset("icvl").intrinsics);
  int in_front = 0;
  for (uint64_t i = 0; i < 80; ++i) {
    const FrameSpec f = sampler.frame(5, i);
    const RestSkeleton skeleton = make_rest_skeleton(f.shape);
    const PosedSkeleton posed = forward_kinematics(skeleton, f.pose);
    const std::optional<ForearmParams> forearm =
        f.forearm ? std::optional<ForearmParams>(f.forearm_params) : std::nullopt;
    const Eigen::Vector3d palm = palm_centre(posed);
    for (const ClutterObject& o : f.clutter) {
      for (const Sphere& s : hand_keepout(skeleton, posed, f.pose, f.shape.side, forearm))
        ASSERT_GE(signed_distance(o, s.centre), s.radius + c.clutter.clearance_m) << "frame " << i;
      for (int j = 0; j < kJointCount; ++j)
        ASSERT_GE(signed_distance(o, posed.joints[j]), skeleton.radius[j]) << "frame " << i << " joint " << j;
      // The ray to the palm centre passes outside the object's bounding sphere.
      const double t = std::clamp(o.centre.dot(palm) / palm.squaredNorm(), 0.0, 1.0);
      ASSERT_GT((o.centre - t * palm).norm(), bounding_radius(o));
      in_front += o.centre.z() + bounding_radius(o) < palm.z();
    }
  }
  EXPECT_GT(in_front, 5);  // clutter also comes between the camera and the hand
}

TEST(ClutterSampling, SequencesKeepTheirClutterStaticAndClearOfTheirReach) {
  SamplingConfig c = cluttered(1.0);
  c.sequence.enabled = true;
  c.sequence.frames = 30;
  c.placement.u_fraction = {0.45, 0.55};
  c.placement.v_fraction = {0.45, 0.55};
  const FrameSampler sampler(c, camera_preset("icvl").intrinsics);
  size_t objects = 0;
  for (uint64_t sequence = 0; sequence < 6; ++sequence) {
    const FrameSpec first = sampler.frame(2, sequence * 30);
    objects += first.clutter.size();
    for (uint64_t k = 1; k < 30; ++k) {
      const FrameSpec f = sampler.frame(2, sequence * 30 + k);
      ASSERT_EQ(f.clutter, first.clutter);
      const PosedSkeleton posed = forward_kinematics(make_rest_skeleton(f.shape), f.pose);
      for (const ClutterObject& o : f.clutter)
        for (int j = 0; j < kJointCount; ++j) ASSERT_GT(signed_distance(o, posed.joints[j]), 0.02);
    }
  }
  EXPECT_GT(objects, 0u);
}

}  // namespace
}  // namespace handforge::generator
