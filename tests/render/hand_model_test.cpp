// Joint sets, postures, limits, pose/shape JSON and the `pose` verb.
#include <gtest/gtest.h>

#include <numbers>

#include "core/error.h"
#include "core/units.h"
#include "render/hand/joint_limits.h"
#include "render/hand/joint_sets.h"
#include "render/hand/kinematics.h"
#include "render/hand/pose_io.h"
#include "render/hand/postures.h"
#include "tests/support/cli.h"

namespace handforge::render {
namespace {

using handforge::testing::run_cli;
using handforge::testing::TempDir;

std::array<Eigen::Vector3d, kJointCount> numbered_joints() {
  std::array<Eigen::Vector3d, kJointCount> j;
  for (int i = 0; i < kJointCount; ++i) j[i] = Eigen::Vector3d(i, 10.0 * i, 100.0 * i);
  return j;
}

TEST(JointSets, IcvlOrderIsPalmThenRootMidTipPerFinger) {
  const auto out = map_joints(joint_set("icvl16"), numbered_joints());
  const int expected[16] = {kWrist,     kThumbMcp,  kThumbIp,   kThumbTip, kIndexMcp, kIndexPip,
                            kIndexTip,  kMiddleMcp, kMiddlePip, kMiddleTip, kRingMcp, kRingPip,
                            kRingTip,   kLittleMcp, kLittlePip, kLittleTip};
  ASSERT_EQ(out.size(), 16u);
  for (int i = 0; i < 16; ++i) EXPECT_EQ(out[i].x(), expected[i]) << i;
  EXPECT_EQ(joint_set("icvl16").joints[13].name, "Pinky root");
  EXPECT_EQ(joint_set("thesis16").joints[4].name, "I1");
}

TEST(JointSets, MsraOrderIsWristThenIndexMiddleRingLittleThumb) {
  const auto out = map_joints(joint_set("msra21"), numbered_joints());
  ASSERT_EQ(out.size(), 21u);
  EXPECT_EQ(out[0].x(), kWrist);
  EXPECT_EQ(out[1].x(), kIndexMcp);
  EXPECT_EQ(out[4].x(), kIndexTip);
  EXPECT_EQ(out[5].x(), kMiddleMcp);
  EXPECT_EQ(out[13].x(), kLittleMcp);
  EXPECT_EQ(out[17].x(), kThumbCmc);
  EXPECT_EQ(out[20].x(), kThumbTip);
}

TEST(JointSets, NyuOrderIsTipMidFromPinkyToIndexThenThumbWristPalm) {
  const JointSet& nyu = joint_set("nyu14");
  ASSERT_EQ(nyu.joints.size(), 14u);
  const auto out = map_joints(nyu, numbered_joints());
  const int singles[11] = {kLittleTip, kLittlePip, kRingTip, kRingPip, kMiddleTip, kMiddlePip,
                           kIndexTip,  kIndexPip,  kThumbTip, kThumbIp, kThumbMcp};
  for (int i = 0; i < 11; ++i) EXPECT_EQ(out[i].x(), singles[i]) << i;
  // Every joint is an affine combination: the mapping commutes with translation.
  for (const auto& dj : nyu.joints) {
    double sum = 0;
    for (const auto& t : dj.terms) sum += t.weight;
    EXPECT_NEAR(sum, 1.0, 1e-12) << dj.name;
  }
  // Palm centre lies between the wrist and the knuckles on a real skeleton.
  const auto rest = forward_kinematics(make_rest_skeleton(HandShape{}), HandPose{}).joints;
  const auto mapped = map_joints(nyu, rest);
  EXPECT_LT(mapped[13].y(), rest[kWrist].y());
  EXPECT_GT(mapped[13].y(), rest[kMiddleMcp].y());
  EXPECT_LT(mapped[11].x(), mapped[12].x());  // W1 ulnar (little side, -x) of W2
}

TEST(JointSets, UnknownNameThrowsListingKnownOnes) {
  try {
    joint_set("foo");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("icvl16"), std::string::npos);
  }
}

TEST(Postures, AtLeastTenAllWithinLimitsAndDistinct) {
  const auto names = posture_names();
  ASSERT_GE(names.size(), 10u);
  for (const auto& name : {"open", "fist", "point", "pinch", "ok", "victory", "thumbs_up", "claw",
                           "relaxed", "spread"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  }
  for (const auto& a : names) {
    std::string why;
    EXPECT_TRUE(within_limits(posture(a), {}, &why)) << a << ": " << why;
    for (const auto& b : names) {
      if (a == b) continue;
      EXPECT_FALSE(posture(a) == posture(b)) << a << " == " << b;
    }
  }
  EXPECT_THROW(posture("jazz_hands"), Error);
}

TEST(Postures, FistCurlsTipsTowardsThePalmAndPointKeepsIndexStraight) {
  const RestSkeleton s = make_rest_skeleton(HandShape{});
  const auto open = forward_kinematics(s, posture("open")).joints;
  const auto fist = forward_kinematics(s, posture("fist")).joints;
  const auto point = forward_kinematics(s, posture("point")).joints;
  for (int tip : {kIndexTip, kMiddleTip, kRingTip, kLittleTip}) {
    EXPECT_LT((fist[tip] - fist[kWrist]).norm(), 0.6 * (open[tip] - open[kWrist]).norm());
    EXPECT_LT(fist[tip].z(), -0.015);  // in front of the palm
  }
  EXPECT_TRUE(point[kIndexTip].isApprox(open[kIndexTip], 1e-12));
  EXPECT_FALSE(point[kMiddleTip].isApprox(open[kMiddleTip], 1e-3));
}

TEST(Limits, ClampAndCoupling) {
  HandPose pose;
  pose.angles[kIndexPipFlex] = 150 * kDeg;  // above 110
  pose.angles[kRingMcpAbd] = -40 * kDeg;    // below -15
  std::string why;
  EXPECT_FALSE(within_limits(pose, {}, &why));
  EXPECT_NE(why.find("index_pip_flex"), std::string::npos) << why;
  const HandPose clamped = clamp_to_limits(pose);
  EXPECT_DOUBLE_EQ(clamped.angles[kIndexPipFlex], 110 * kDeg);
  EXPECT_DOUBLE_EQ(clamped.angles[kRingMcpAbd], -15 * kDeg);
  EXPECT_TRUE(within_limits(clamped));

  LimitOptions coupled;
  coupled.dip_coupling = true;
  HandPose c = clamp_to_limits(pose, coupled);
  EXPECT_TRUE(within_limits(c, coupled));
  for (int f = kIndex; f <= kLittle; ++f)
    EXPECT_DOUBLE_EQ(c.angles[finger_angle(f, 3)], c.angles[finger_angle(f, 2)] * 2.0 / 3.0);
  c.angles[kMiddleDipFlex] += 5 * kDeg;
  EXPECT_FALSE(within_limits(c, coupled, &why));
  EXPECT_NE(why.find("middle_dip_flex"), std::string::npos) << why;

  HandPose extra;
  extra.angles[kThumbMcpAbd] = 5 * kDeg;
  EXPECT_FALSE(within_limits(extra));
  LimitOptions with_extra;
  with_extra.extra_thumb_dof = true;
  EXPECT_TRUE(within_limits(extra, with_extra));
  EXPECT_EQ(clamp_to_limits(extra).angles[kThumbMcpAbd], 0.0);

  HandPose nan;
  nan.angles[kLittlePipFlex] = std::nan("");
  EXPECT_FALSE(within_limits(nan));
}

TEST(PoseJson, RoundTripIsExact) {
  HandPose pose = posture("ok");
  pose.translation = Eigen::Vector3d(0.0123456789, -0.3, 0.61);
  pose.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -1, 2).normalized()));
  pose.angles[kThumbMcpAbd] = 0.1 / 3.0;
  TempDir dir;
  write_json_file(pose_to_json(pose), dir / "pose.json");
  const HandPose back = read_pose_json(dir / "pose.json");
  EXPECT_TRUE(back == pose);
  EXPECT_TRUE(pose_to_vector(back, true) == pose_to_vector(pose, true));
  EXPECT_TRUE(pose_from_vector(pose_to_vector(pose)).translation == pose.translation);

  HandShape shape;
  shape.hand_length = 0.1801234567;
  shape.finger_length_delta[kRing] = -0.00312;
  shape.side = Side::kLeft;
  write_json_file(shape_to_json(shape), dir / "shape.json");
  EXPECT_TRUE(read_shape_json(dir / "shape.json") == shape);
}

TEST(BlendPoses, InterpolatesAnglesLinearlyAndTheRotationAlongTheShorterArc) {
  HandPose a = posture("fist"), b = posture("open");
  a.translation = Eigen::Vector3d(0.0, 0.0, 0.4);
  b.translation = Eigen::Vector3d(0.1, -0.02, 0.5);
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, -0.5).normalized();
  a.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.2, axis));
  // The same rotation with the quaternion's sign flipped: the blend must not go the long way round.
  b.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(1.0, axis));
  b.rotation.coeffs() *= -1.0;

  EXPECT_TRUE(blend_poses(a, b, 0.0).translation == a.translation);
  EXPECT_NEAR(blend_poses(a, b, 1.0).rotation.angularDistance(b.rotation), 0.0, 1e-12);
  const HandPose m = blend_poses(a, b, 0.25);
  EXPECT_TRUE(m.translation.isApprox(0.75 * a.translation + 0.25 * b.translation, 1e-15));
  for (int k = 0; k < kAngleCount; ++k) EXPECT_NEAR(m.angles[k], 0.75 * a.angles[k] + 0.25 * b.angles[k], 1e-15);
  // A quarter of the way from 0.2 to 1.0 rad about the same axis: 0.4 rad.
  EXPECT_NEAR(m.rotation.angularDistance(Eigen::Quaterniond(Eigen::AngleAxisd(0.4, axis))), 0.0, 1e-12);
  EXPECT_NEAR(m.rotation.norm(), 1.0, 1e-15);
}

TEST(PoseJson, DegreesAreAccepted) {
  nlohmann::json j = pose_to_json(HandPose{});
  nlohmann::json deg = j["angles_rad"];
  deg["index_pip_flex"] = 90.0;
  j.erase("angles_rad");
  j["angles_deg"] = deg;
  EXPECT_NEAR(pose_from_json(j, "test").angles[kIndexPipFlex], std::numbers::pi / 2, 1e-15);
}

TEST(PoseJson, BadInputNamesTheField) {
  auto message = [](const nlohmann::json& j) {
    try {
      pose_from_json(j, "p.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  nlohmann::json j = pose_to_json(HandPose{});
  j["angles_rad"].erase("ring_pip_flex");
  EXPECT_NE(message(j).find("ring_pip_flex is missing"), std::string::npos) << message(j);
  j = pose_to_json(HandPose{});
  j["angles_rad"]["index_pip_flex"] = "a lot";
  EXPECT_NE(message(j).find("expected a number"), std::string::npos) << message(j);
  j = pose_to_json(HandPose{});
  j["angles_rad"]["index_pip_flexx"] = 0.1;
  EXPECT_NE(message(j).find("unknown key"), std::string::npos) << message(j);
  j = pose_to_json(HandPose{});
  j["rotation_wxyz"] = {2, 0, 0, 0};
  EXPECT_NE(message(j).find("unit quaternion"), std::string::npos) << message(j);
  j = pose_to_json(HandPose{});
  j["translation_m"] = {0, 0};
  EXPECT_NE(message(j).find("translation_m"), std::string::npos) << message(j);

  nlohmann::json s = shape_to_json(HandShape{});
  s["hand_width_m"] = 0.2;
  EXPECT_THROW(shape_from_json(s, "s.json"), Error);
}

TEST(PoseCli, PrintsJointsAndParameters) {
  const auto r = run_cli("pose --posture point --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["joints_model_m"].size(), 21u);
  EXPECT_EQ(j["params"].size(), static_cast<size_t>(kParamCount));
  const auto expected = forward_kinematics(make_rest_skeleton(HandShape{}), posture("point")).joints;
  for (int i = 0; i < kJointCount; ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(j["joints_model_m"][i][k].get<double>(), expected[i][k], 1e-12);
  const auto icvl = run_cli("pose --posture fist --joint-set icvl16");
  EXPECT_EQ(icvl.exit_code, 0);
  EXPECT_NE(icvl.out.find("Pinky tip"), std::string::npos);
}

TEST(PoseCli, BadInputGivesOneLineAndNonZeroExit) {
  TempDir dir;
  {
    std::ofstream(dir / "broken.json") << "{\"angles_rad\": {";
    nlohmann::json far = pose_to_json(posture("fist"));
    far["angles_rad"]["index_pip_flex"] = 3.0;
    std::ofstream(dir / "far.json") << far.dump();
    nlohmann::json missing = pose_to_json(HandPose{});
    missing["angles_rad"].erase("thumb_ip_flex");
    std::ofstream(dir / "missing.json") << missing.dump();
  }
  for (const std::string& args : std::vector<std::string>{"pose --posture jazz_hands", "pose --file " + dir / "broken.json",
        "pose --file " + dir / "far.json", "pose --file " + dir / "missing.json",
        "pose --file " + dir / "nothere.json", "pose --posture fist --joint-set xyz", "pose"}) {
    const auto r = run_cli(args);
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_TRUE(r.error_is_one_line()) << args << ": " << r.err;
  }
  const auto far = run_cli("pose --file " + dir / "far.json");
  EXPECT_NE(far.err.find("index_pip_flex"), std::string::npos) << far.err;
  EXPECT_EQ(run_cli("pose --file " + dir / "far.json --clamp").exit_code, 0);
}

}  // namespace
}  // namespace handforge::render
