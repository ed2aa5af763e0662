// The parent frames HSF nodes read their input in (thesis §7.6.3, kinematic_nodes.h): layers 1
// and 2 read the image as it is; a finger node's probes turn with its parent bone's image
// direction and its offsets are in the parent joint's rigid frame; and a probe read through a turn
// is the probe of the turned offset.
#include <gtest/gtest.h>

#include <cmath>

#include "estimator/forest/depth_feature.h"
#include "estimator/hsf/kinematic_nodes.h"
#include "render/hand/default_model.h"
#include "render/hand/kinematics.h"

namespace handforge::estimator {
namespace {

render::CameraIntrinsics test_camera() {
  render::CameraIntrinsics c;
  c.width = 320, c.height = 240, c.fx = c.fy = 240, c.cx = 160, c.cy = 120;
  return c;
}

render::PosedSkeleton posed_hand(double in_plane_rad) {
  render::HandPose pose;
  pose.translation = Eigen::Vector3d(0, 0, 0.35);
  pose.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(in_plane_rad, Eigen::Vector3d::UnitZ()));
  return render::forward_kinematics(render::make_rest_skeleton(render::HandShape{}), pose);
}

double probe_angle(const NodeFrame& f) { return std::atan2(f.sin_a, f.cos_a); }

TEST(HsfFrame, WristLayersReadTheImageAsItIs) {
  const render::PosedSkeleton posed = posed_hand(0.7);
  for (int node : {0, 1}) {
    const NodeFrame f = node_frame(node, posed, test_camera());
    EXPECT_EQ(f.cos_a, 1.0f);
    EXPECT_EQ(f.sin_a, 0.0f);
    EXPECT_TRUE(f.rotation.isIdentity());
  }
}

TEST(HsfFrame, FingerProbesTurnWithTheHandAndOffsetsAreInTheParentFrame) {
  const render::CameraIntrinsics camera = test_camera();
  const render::PosedSkeleton upright = posed_hand(0.0), turned = posed_hand(0.6);
  for (int node = 2; node < kHsfNodeCount; ++node) {
    // Turning the hand about the optical axis turns every finger node's probes by the same angle.
    double d = probe_angle(node_frame(node, turned, camera)) - probe_angle(node_frame(node, upright, camera));
    d = std::remainder(d, 2 * M_PI);
    EXPECT_NEAR(std::abs(d), 0.6, 1e-3) << "node " << node;
    // The offsets' rotation is the rigid frame of the input joint's parent.
    const int parent = render::joint_parent(hsf_nodes()[node].input_joint);
    EXPECT_TRUE(node_frame(node, turned, camera).rotation.isApprox(turned.frames[parent].linear())) << "node " << node;
  }
}

// A 5 x 5 image whose pixel (x, y) holds 10 y + x: a probe read through a quarter turn lands where
// the turned offset points.
struct Ramp {
  float at(int x, int y) const { return x < 0 || y < 0 || x > 4 || y > 4 ? 0.0f : 10.0f * y + x; }
};

TEST(HsfFrame, AQuarterTurnReadsTheTurnedProbe) {
  FeaturePoint p{2.0f, 2.0f, 1.0f, 1.0f};
  EXPECT_EQ(probe_depth(Ramp{}, 1.0f, 0.0f, p), 23.0f);  // one pixel right
  p.cos_a = 0.0f, p.sin_a = 1.0f;                        // "right" turned a quarter: down
  EXPECT_EQ(probe_depth(Ramp{}, 1.0f, 0.0f, p), 32.0f);
}

}  // namespace
}  // namespace handforge::estimator
