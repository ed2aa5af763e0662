// Sequences (generator/sampling/sequence.h): speed caps, keyframes, continuity, frames computable
// from (seed, i) alone, hand inside the image, joint limits.
#include <gtest/gtest.h>

#include "core/error.h"
#include "render/sensor/camera_presets.h"

#include <cmath>
#include <numbers>

#include "core/units.h"
#include "generator/sampling/frame_sampler.h"
#include "generator/sampling/sequence.h"
#include "render/hand/joint_limits.h"

namespace handforge::generator {
namespace {

using namespace handforge::render;
using Eigen::Vector3d;


SamplingConfig sequence_config() {
  SamplingConfig c;
  c.sequence.enabled = true;
  c.sequence.frames = 240;
  c.sequence.fps = 30.0;
  return c;
}

void check_caps(const SamplingConfig& c, uint64_t seed, int sequences) {
  const FrameSampler sampler(c, render::camera_preset("icvl").intrinsics);
  const double fps = c.sequence.fps;
  double top_speed = 0, top_turn = 0, top_joint = 0;
  for (int s = 0; s < sequences; ++s) {
    FrameSpec prev = sampler.frame(seed, s * c.sequence.frames);
    for (int f = 1; f < c.sequence.frames; ++f) {
      const FrameSpec cur = sampler.frame(seed, s * c.sequence.frames + f);
      ASSERT_EQ(cur.sequence_id, s);
      ASSERT_EQ(cur.frame_in_sequence, f);
      ASSERT_EQ(cur.shape, prev.shape);
      const double speed = (cur.pose.translation - prev.pose.translation).norm() * fps;
      const double turn = cur.pose.rotation.angularDistance(prev.pose.rotation) / kDeg * fps;
      double joint = 0;
      for (int a = 0; a < kAngleCount; ++a)
        joint = std::max(joint, std::abs(cur.pose.angles[a] - prev.pose.angles[a]) / kDeg * fps);
      ASSERT_LE(speed, c.sequence.max_wrist_speed_m_s) << s << " " << f;
      ASSERT_LE(turn, c.sequence.max_angular_speed_deg_s) << s << " " << f;
      ASSERT_LE(joint, c.sequence.max_joint_speed_deg_s) << s << " " << f;
      top_speed = std::max(top_speed, speed);
      top_turn = std::max(top_turn, turn);
      top_joint = std::max(top_joint, joint);
      std::string why;
      ASSERT_TRUE(within_limits(cur.pose, {}, &why)) << why;
      prev = cur;
    }
  }
  std::printf("top wrist %.3f m/s, rotation %.1f deg/s, joint %.1f deg/s\n", top_speed, top_turn,
              top_joint);
  // The motion is not trivially slow: it uses a fair part of the budget somewhere.
  EXPECT_GT(top_turn, 0.2 * c.sequence.max_angular_speed_deg_s);
}

TEST(Sequence, SpeedsNeverExceedTheThesisExtremes) {
  check_caps(sequence_config(), 1, 4);
}

TEST(Sequence, SpeedsRespectLowerCapsInUniformViewMode) {
  SamplingConfig c = sequence_config();
  c.view.mode = ViewMode::kUniform;
  c.sequence.max_wrist_speed_m_s = 0.5;
  c.sequence.max_angular_speed_deg_s = 90.0;
  c.sequence.max_joint_speed_deg_s = 200.0;
  check_caps(c, 2, 3);
}

TEST(Sequence, PassesThroughItsKeyframes) {
  // Small view ranges and a 1 s keyframe interval: no segment needs stretching, so view keyframe k
  // is at (k - 1) s = frame 30 (k - 1); articulation keyframes every 0.8 s = 24 frames.
  SamplingConfig c = sequence_config();
  c.view.roll_deg = {-10, 10};
  c.view.pitch_deg = {-10, 10};
  c.view.yaw_deg = {-10, 10};
  c.placement.distance_m = {0.4, 0.5};
  const auto pose_sampler = make_pose_sampler(c.pose);
  const SequenceSampler seq(c.sequence, c.view, c.placement, c.shape, c.pose, *pose_sampler, render::camera_preset("icvl").intrinsics);
  const FrameSampler sampler(c, render::camera_preset("icvl").intrinsics);
  const uint64_t seed = 5, s = 2;
  for (uint64_t k = 1; k <= 7; ++k) {
    ASSERT_NEAR(seq.view_keyframe_time(seed, s, k), double(k - 1), 1e-12);
    const auto key = seq.view_keyframe(seed, s, k);
    const FrameSpec f = sampler.frame(seed, s * c.sequence.frames + 30 * (k - 1));
    EXPECT_NEAR(f.roll_deg, key.roll, 1e-9);
    EXPECT_NEAR(f.pitch_deg, key.pitch, 1e-9);
    EXPECT_NEAR(f.yaw_deg, key.yaw, 1e-9);
    // The palm centre sits at the keyframe's position.
    EXPECT_NEAR(f.palm_depth_m, key.position.z(), 1e-9);
    EXPECT_NEAR(f.palm_u, render::camera_preset("icvl").intrinsics.project(key.position).x(), 1e-6);
  }
  for (uint64_t k = 1; k <= 9; ++k) {
    const HandPose key = seq.pose_keyframe(seed, s, k);
    const FrameSpec f = sampler.frame(seed, s * c.sequence.frames + 24 * (k - 1));
    for (int a = 0; a < kAngleCount; ++a) EXPECT_NEAR(f.pose.angles[a], key.angles[a], 1e-12) << k;
  }
  // With the default ranges, segments stretch to respect the caps: keyframes are at least the
  // interval apart.
  const SamplingConfig d = sequence_config();
  const SequenceSampler wide(d.sequence, d.view, d.placement, d.shape, d.pose, *pose_sampler, render::camera_preset("icvl").intrinsics);
  for (uint64_t k = 1; k < 8; ++k)
    EXPECT_GE(wide.view_keyframe_time(seed, s, k + 1) - wide.view_keyframe_time(seed, s, k),
              d.sequence.keyframe_interval_s - 1e-12);
}

TEST(Sequence, MotionIsSmooth) {
  // C1: the frame-to-frame velocity changes by a bounded amount (second differences are O(dt^2)).
  const SamplingConfig c = sequence_config();
  const FrameSampler sampler(c, render::camera_preset("icvl").intrinsics);
  std::vector<FrameSpec> f;
  for (int i = 0; i < c.sequence.frames; ++i) f.push_back(sampler.frame(9, i));
  double worst_accel = 0;
  for (size_t i = 2; i < f.size(); ++i) {
    const Vector3d a = f[i].pose.translation - 2 * f[i - 1].pose.translation + f[i - 2].pose.translation;
    worst_accel = std::max(worst_accel, a.norm() * c.sequence.fps * c.sequence.fps);
    for (int k = 0; k < kCoreAngleCount; ++k) {
      const double d2 = f[i].pose.angles[k] - 2 * f[i - 1].pose.angles[k] + f[i - 2].pose.angles[k];
      ASSERT_LT(std::abs(d2) / kDeg, 3.0) << i << " " << k;  // deg per frame^2
    }
  }
  EXPECT_LT(worst_accel, 60.0);  // m/s^2: no jumps (a jump of 1 cm in one frame would be 9 m/s^2 x 30)
}

TEST(Sequence, FramesDependOnSeedAndIndexOnly) {
  const SamplingConfig c = sequence_config();
  const FrameSampler a(c, render::camera_preset("icvl").intrinsics), b(c, render::camera_preset("icvl").intrinsics);
  // Evaluate in different orders on different samplers.
  std::vector<FrameSpec> forward;
  for (uint64_t i = 0; i < 600; i += 7) forward.push_back(a.frame(3, i));
  int n = static_cast<int>(forward.size());
  for (uint64_t i = 7 * (n - 1) + 1; i-- > 0;)
    if (i % 7 == 0) {
      ASSERT_EQ(b.frame(3, i), forward[i / 7]) << i;
    }
  EXPECT_NE(a.frame(3, 0), a.frame(4, 0));
}

TEST(Sequence, HandStaysInsideTheImage) {
  SamplingConfig c = sequence_config();
  c.view.mode = ViewMode::kUniform;
  const CameraIntrinsics cam = render::camera_preset("icvl").intrinsics;
  const FrameSampler sampler(c, cam);
  for (uint64_t i = 0; i < 480; ++i) {
    const FrameSpec f = sampler.frame(8, i);
    const RestSkeleton skeleton = make_rest_skeleton(f.shape);
    const auto spheres = hand_spheres(skeleton, forward_kinematics(skeleton, f.pose));
    ASSERT_TRUE(inside_image(cam, spheres, c.placement.margin_px)) << i;
    ASSERT_GE(f.palm_depth_m, c.placement.distance_m.min);
    ASSERT_LE(f.palm_depth_m, c.placement.distance_m.max + 1e-12);
  }
}

TEST(Sequence, BadOptionsNameTheField) {
  SequenceOptions o;
  o.max_wrist_speed_m_s = 6.0;
  EXPECT_THROW(o.validate(), Error);
  o = {};
  o.frames = -5;
  try {
    o.validate();
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sequence.frames = -5"), std::string::npos) << e.what();
  }
  // A distance range too near for any hand to stay in the image.
  SamplingConfig c = sequence_config();
  c.placement.distance_m = {0.1, 0.15};
  try {
    const FrameSampler sampler(c, render::camera_preset("icvl").intrinsics);
    (void)sampler.frame(1, 0);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("placement.distance_m.max"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace handforge::generator
