// Self-intersection test (generator/sampling/collision.h): named postures pass, constructed
// crossings and palm penetrations are caught, the capsule distance agrees with brute force, and
// rejection sampling returns collision-free poses.
#include <gtest/gtest.h>

#include "core/error.h"

#include <cmath>
#include <numbers>

#include "core/units.h"
#include "generator/sampling/collision.h"
#include "generator/sampling/pose_sampler.h"
#include "render/hand/joint_limits.h"
#include "render/hand/postures.h"

namespace handforge::generator {
namespace {

using namespace handforge::render;

std::vector<HandShape> test_shapes() {
  std::vector<HandShape> shapes(1);
  HandShape narrow;
  narrow.hand_length = kHandLengthRange.max;
  narrow.hand_width = kHandWidthRange.min;
  narrow.palm_width_delta = kPalmDeltaRange.min;
  narrow.palm_height_delta = kPalmDeltaRange.min;
  narrow.finger_length_delta = {0.005, 0.005, 0.005, 0.005, 0.005};
  shapes.push_back(narrow);
  HandShape wide;
  wide.hand_length = kHandLengthRange.min;
  wide.hand_width = kHandWidthRange.max;
  wide.palm_width_delta = kPalmDeltaRange.max;
  wide.palm_height_delta = kPalmDeltaRange.max;
  wide.finger_length_delta = {-0.005, -0.005, -0.005, -0.005, -0.005};
  shapes.push_back(wide);
  HandShape left;
  left.side = Side::kLeft;
  shapes.push_back(left);
  return shapes;
}

TEST(Collision, NamedPosturesAreCollisionFreeForEveryShape) {
  for (const HandShape& shape : test_shapes()) {
    const RestSkeleton skeleton = make_rest_skeleton(shape);
    for (const std::string& name : posture_names()) {
      Contact c;
      EXPECT_FALSE(self_intersects(skeleton, posture(name), {}, &c))
          << name << " (width " << shape.hand_width << "): " << c.what << " " << c.depth_m * 1000
          << " mm";
    }
  }
}

TEST(Collision, CrossedIndexAndMiddleAreRejected) {
  const RestSkeleton skeleton = make_rest_skeleton(HandShape{});
  // Index abducted towards the middle finger, middle towards the index: their proximal phalanges
  // converge (18.6 mm apart at the knuckles, 27 deg between them) and cross within their length.
  HandPose crossed = posture("open");
  crossed.angles[kIndexMcpAbd] = -15.0 * kDeg;
  crossed.angles[kMiddleMcpAbd] = 15.0 * kDeg;
  for (int f : {kIndex, kMiddle}) {
    crossed.angles[finger_angle(f, 0)] = 40.0 * kDeg;
    crossed.angles[finger_angle(f, 2)] = 60.0 * kDeg;
    crossed.angles[finger_angle(f, 3)] = 40.0 * kDeg;
  }
  ASSERT_TRUE(within_limits(crossed));
  Contact c;
  ASSERT_TRUE(self_intersects(skeleton, crossed, {}, &c));
  EXPECT_GT(c.depth_m, 0.005);
  EXPECT_NE(c.what.find("index"), std::string::npos) << c.what;
  EXPECT_NE(c.what.find("middle"), std::string::npos) << c.what;
  // Spread apart instead, the same flexion is fine.
  HandPose spread = crossed;
  spread.angles[kIndexMcpAbd] = 10.0 * kDeg;
  spread.angles[kMiddleMcpAbd] = -5.0 * kDeg;
  EXPECT_FALSE(self_intersects(skeleton, spread, {}, &c)) << c.what;
  // The mirror image (left hand) collides the same way.
  HandShape left;
  left.side = Side::kLeft;
  EXPECT_TRUE(self_intersects(make_rest_skeleton(left), crossed));
}

TEST(Collision, FingerCurledThroughThePalmIsRejected) {
  const RestSkeleton skeleton = make_rest_skeleton(HandShape{});
  // Within the joint limits a long finger's tip stops short of the palm (the tightest curl,
  // MCP 90 / PIP 110 / DIP 60, is accepted); curled beyond them (MCP 110, PIP 130) its distal
  // phalanx goes into the palm.
  HandPose tight = posture("open");
  tight.angles[kMiddleMcpFlex] = 90.0 * kDeg;
  tight.angles[kMiddlePipFlex] = 110.0 * kDeg;
  tight.angles[kMiddleDipFlex] = 60.0 * kDeg;
  ASSERT_TRUE(within_limits(tight));
  Contact c;
  EXPECT_FALSE(self_intersects(skeleton, tight, {}, &c)) << c.what;
  HandPose through = tight;
  through.angles[kMiddleMcpFlex] = 110.0 * kDeg;
  through.angles[kMiddlePipFlex] = 130.0 * kDeg;
  ASSERT_FALSE(within_limits(through));
  ASSERT_TRUE(self_intersects(skeleton, through, {}, &c));
  EXPECT_EQ(c.what, "middle distal x palm");
  EXPECT_GT(c.depth_m, 0.005);
  CollisionOptions no_palm;
  no_palm.check_palm = false;
  EXPECT_FALSE(self_intersects(skeleton, through, no_palm, &c)) << c.what;
}

TEST(Collision, ThumbThroughAFingerIsRejected) {
  const RestSkeleton skeleton = make_rest_skeleton(HandShape{});
  // The fist's thumb resting on the curled fingers is accepted; brought nearer the palm plane
  // (CMC abduction 10 instead of 27.5 deg) and flexed more, its tip sits inside the middle finger.
  HandPose fist = posture("fist");
  Contact c;
  EXPECT_FALSE(self_intersects(skeleton, fist, {}, &c)) << c.what;
  fist.angles[kThumbCmcFlex] = 0.0;
  fist.angles[kThumbCmcAbd] = 10.0 * kDeg;
  fist.angles[kThumbMcpFlex] = 60.0 * kDeg;
  fist.angles[kThumbIpFlex] = 75.0 * kDeg;
  ASSERT_TRUE(within_limits(fist));
  ASSERT_TRUE(self_intersects(skeleton, fist, {}, &c));
  EXPECT_EQ(c.what.rfind("thumb", 0), 0u) << c.what;
  EXPECT_GT(c.depth_m, CollisionOptions{}.thumb_tolerance_m);
}

// Brute force: the deepest overlap of two tapered capsules over a dense grid of points on both
// axes; the exact test must agree (up to the grid and the taper) on every pair of fingers.
double brute_force_depth(const RestSkeleton& skeleton, const HandPose& pose, double scale) {
  const PosedSkeleton p = forward_kinematics(skeleton, pose);
  double worst = -1.0;
  for (int fa = 0; fa < kFingerCount; ++fa)
    for (int fb = fa + 1; fb < kFingerCount; ++fb)
      for (int ka = 0; ka < 3; ++ka)
        for (int kb = 0; kb < 3; ++kb) {
          auto seg = [&](int f, int k, Eigen::Vector3d& a, Eigen::Vector3d& b, double& ra,
                         double& rb) {
            const int j = finger_root_joint(f) + k;
            a = p.joints[j];
            b = p.joints[j + 1];
            ra = scale * skeleton.radius[j];
            rb = scale * skeleton.radius[j + 1];
            if (k == 2) b -= (b - a).normalized() * skeleton.radius[j + 1];
          };
          Eigen::Vector3d a0, a1, b0, b1;
          double ra0, ra1, rb0, rb1;
          seg(fa, ka, a0, a1, ra0, ra1);
          seg(fb, kb, b0, b1, rb0, rb1);
          constexpr int n = 60;
          for (int i = 0; i <= n; ++i)
            for (int j = 0; j <= n; ++j) {
              const double s = double(i) / n, t = double(j) / n;
              const double d = ((a0 + s * (a1 - a0)) - (b0 + t * (b1 - b0))).norm();
              worst = std::max(worst, ra0 + s * (ra1 - ra0) + rb0 + t * (rb1 - rb0) - d);
            }
        }
  return worst;
}

TEST(Collision, CapsuleDepthAgreesWithBruteForce) {
  const RestSkeleton skeleton = make_rest_skeleton(HandShape{});
  PoseSamplerOptions uo;
  uo.sampler = "uniform";
  const auto sampler = make_pose_sampler(uo);
  CollisionOptions o;
  o.check_palm = false;
  o.thumb_tolerance_m = o.tolerance_m;
  int checked = 0, agree = 0;
  for (uint64_t i = 0; i < 150; ++i) {
    Rng rng(frame_seed(7, i));
    const HandPose pose = sampler->draw(i, rng);
    const double brute = brute_force_depth(skeleton, pose, o.radius_scale);
    if (std::abs(brute - o.tolerance_m) < 0.001) continue;  // too close to call on a grid
    ++checked;
    Contact c;
    const bool hit = self_intersects(skeleton, pose, o, &c);
    agree += hit == (brute > o.tolerance_m);
    if (hit) {
      EXPECT_NEAR(c.depth_m, brute, 0.0015) << i << " " << c.what;
    }
  }
  EXPECT_GT(checked, 100);
  EXPECT_EQ(agree, checked);
}

TEST(Collision, RejectionSamplingReturnsCollisionFreePosesWithinLimits) {
  const RestSkeleton skeleton = make_rest_skeleton(HandShape{});
  for (const char* name : {"uniform", "bending", "postures"}) {
    PoseSamplerOptions o;
    o.sampler = name;
    const auto sampler = make_pose_sampler(o);
    int raw_collisions = 0;
    for (uint64_t i = 0; i < 300; ++i) {
      Rng rng(stream_seed(3, i, kStreamPose));
      raw_collisions += self_intersects(skeleton, sampler->draw(i, rng), o.collision);
      const HandPose pose = sample_pose(*sampler, o, skeleton, 3, i);
      std::string why;
      ASSERT_TRUE(within_limits(pose, {}, &why)) << name << " " << why;
      Contact c;
      ASSERT_FALSE(self_intersects(skeleton, pose, o.collision, &c)) << name << " " << c.what;
    }
    // Uniform joint angles cross fingers often: the test does reject something.
    if (std::string(name) == "uniform") {
      EXPECT_GT(raw_collisions, 30);
    }
    std::printf("%s: %d of 300 raw draws collide\n", name, raw_collisions);
  }
}

TEST(Collision, ExhaustedAttemptsNameTheContact) {
  const RestSkeleton skeleton = make_rest_skeleton(HandShape{});
  PoseSamplerOptions o;
  o.sampler = "uniform";
  o.max_attempts = 1;
  o.collision.tolerance_m = 0.0;
  o.collision.radius_scale = 1.0;
  o.collision.palm_half_thickness_m = 0.03;
  const auto sampler = make_pose_sampler(o);
  int thrown = 0;
  for (uint64_t i = 0; i < 50; ++i) {
    try {
      (void)sample_pose(*sampler, o, skeleton, 1, i);
    } catch (const Error& e) {
      ++thrown;
      EXPECT_NE(std::string(e.what()).find("pose.max_attempts = 1"), std::string::npos) << e.what();
    }
  }
  EXPECT_GT(thrown, 0);
}

}  // namespace
}  // namespace handforge::generator
