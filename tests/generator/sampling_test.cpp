// FrameSampler and SamplingConfig (generator/sampling/frame_sampler.h, sampling_config.h): the
// per-frame contract the batch engine relies on.
#include <gtest/gtest.h>

#include "render/sensor/camera_presets.h"
#include "tests/support/error_of.h"

#include "core/error.h"

#include <functional>
#include <fstream>
#include <numbers>

#include "core/units.h"
#include "generator/sampling/frame_sampler.h"
#include "render/hand/joint_limits.h"
#include "render/hand/pose_io.h"
#include "render/hand/postures.h"
#include "tests/support/cli.h"

namespace handforge::generator {
namespace {

using namespace handforge::render;


using handforge::testing::error_of;

TEST(FrameSampler, SameSeedAndIndexGiveTheSameFrame) {
  SamplingConfig c;
  c.background.probability = 0.5;
  c.view.inplane_deg = {-30, 30};
  const FrameSampler a(c, render::camera_preset("icvl").intrinsics), b(c, render::camera_preset("icvl").intrinsics);
  for (uint64_t i = 0; i < 200; ++i) {
    const FrameSpec fa = a.frame(42, i);
    ASSERT_EQ(fa, b.frame(42, i));
    ASSERT_EQ(fa, a.frame(42, i));
    EXPECT_NE(fa, a.frame(42, i + 1));
    EXPECT_NE(fa, a.frame(43, i));
    EXPECT_NE(fa.noise_seed, a.frame(42, i + 1).noise_seed);
    EXPECT_EQ(fa.sequence_id, -1);
    EXPECT_EQ(fa.frame_in_sequence, -1);
  }
  // Reverse order on a fresh sampler: nothing depends on call history.
  const FrameSampler r(c, render::camera_preset("icvl").intrinsics);
  for (uint64_t i = 200; i-- > 0;) ASSERT_EQ(r.frame(42, i), a.frame(42, i));
}

TEST(FrameSampler, GridModeCoversAll135ClassesWithBalancedCounts) {
  SamplingConfig c;
  const FrameSampler sampler(c, render::camera_preset("icvl").intrinsics);
  constexpr int per_class = 3;
  std::vector<int> counts(kViewClassCount, 0);
  for (uint64_t i = 0; i < per_class * kViewClassCount; ++i) {
    const FrameSpec f = sampler.frame(7, i);
    ASSERT_EQ(f.view_class, static_cast<int>(i % kViewClassCount));
    ++counts[f.view_class];
    EXPECT_EQ(view_class(c.view, f.roll_deg, f.pitch_deg, f.yaw_deg), f.view_class);
    EXPECT_TRUE(f.pose.rotation.isApprox(
        view_rotation(f.roll_deg, f.pitch_deg, f.yaw_deg, f.inplane_deg), 1e-12));
  }
  for (int k = 0; k < kViewClassCount; ++k) EXPECT_EQ(counts[k], per_class);
}

TEST(FrameSampler, PosesWithinLimitsCollisionFreeAndHandInsideImage) {
  const CameraIntrinsics cam = render::camera_preset("icvl").intrinsics;
  for (const char* name : {"bending", "uniform", "postures"}) {
    SamplingConfig c;
    c.pose.sampler = name;
    c.view.mode = ViewMode::kUniform;
    const FrameSampler sampler(c, cam);
    const int n = std::string(name) == "bending" ? 1000 : 300;
    for (uint64_t i = 0; i < static_cast<uint64_t>(n); ++i) {
      const FrameSpec f = sampler.frame(1, i);
      std::string why;
      ASSERT_TRUE(within_limits(f.pose, {}, &why)) << name << " " << i << ": " << why;
      ASSERT_NO_THROW(f.shape.validate());
      const RestSkeleton skeleton = make_rest_skeleton(f.shape);
      Contact contact;
      ASSERT_FALSE(self_intersects(skeleton, f.pose, c.pose.collision, &contact)) << contact.what;
      const PosedSkeleton posed = forward_kinematics(skeleton, f.pose);
      ASSERT_TRUE(inside_image(cam, hand_spheres(skeleton, posed), c.placement.margin_px)) << i;
      for (const auto& j : posed.joints) {
        const Eigen::Vector2d uv = cam.project(j);
        ASSERT_GE(uv.x(), 0.0);
        ASSERT_LT(uv.x(), cam.width - 1.0);
        ASSERT_GE(uv.y(), 0.0);
        ASSERT_LT(uv.y(), cam.height - 1.0);
      }
      const Eigen::Vector2d pc = cam.project(palm_centre(posed));
      ASSERT_NEAR(pc.x(), f.palm_u, 1e-6);
      ASSERT_NEAR(pc.y(), f.palm_v, 1e-6);
    }
  }
}

TEST(FrameSampler, BendingPosesFollowTheBendingModel) {
  SamplingConfig c;
  c.pose.bending_jitter_deg = 0.0;
  const FrameSampler sampler(c, render::camera_preset("icvl").intrinsics);
  for (uint64_t i = 0; i < 200; ++i) {
    const HandPose p = sampler.frame(3, i).pose;
    for (int f = kIndex; f <= kLittle; ++f) {
      const double b = p.angles[finger_angle(f, 0)] / (80.0 * kDeg);  // MCP = 80 b
      EXPECT_NEAR(p.angles[finger_angle(f, 2)], 100.0 * b * kDeg, 1e-9);  // PIP follows MCP
      EXPECT_NEAR(p.angles[finger_angle(f, 3)], 2.0 / 3.0 * p.angles[finger_angle(f, 2)], 1e-12);
      EXPECT_LE(std::abs(p.angles[finger_angle(f, 1)]), 15.0 * (1.0 - b) * kDeg + 1e-12);
    }
  }
}

TEST(FrameSampler, ScenePartsAndShapes) {
  SamplingConfig c;
  c.forearm.probability = 0.5;
  c.background.probability = 0.5;
  c.shape.left_fraction = 0.25;
  const FrameSampler sampler(c, render::camera_preset("icvl").intrinsics);
  int forearms = 0, backgrounds = 0, lefts = 0;
  for (uint64_t i = 0; i < 1000; ++i) {
    const FrameSpec f = sampler.frame(2, i);
    ASSERT_NO_THROW(f.shape.validate());
    lefts += f.shape.side == Side::kLeft;
    if (f.forearm) {
      ++forearms;
      EXPECT_TRUE(c.forearm.length_m.contains(f.forearm_params.length_m));
      EXPECT_TRUE(c.forearm.flexion_deg.contains(f.forearm_params.flexion_deg));
    } else {
      EXPECT_EQ(f.forearm_params, ForearmParams{});
    }
    if (f.background_depth_m) {
      ++backgrounds;
      const RestSkeleton skeleton = make_rest_skeleton(f.shape);
      for (const Sphere& s : hand_spheres(skeleton, forward_kinematics(skeleton, f.pose)))
        EXPECT_GT(*f.background_depth_m, s.centre.z() + s.radius + c.background.gap_m.min - 1e-9);
    }
  }
  EXPECT_NEAR(forearms, 500, 60);
  EXPECT_NEAR(backgrounds, 500, 60);
  EXPECT_NEAR(lefts, 250, 50);
}

TEST(FrameSampler, PoseListFramesCycleThroughTheFile) {
  handforge::testing::TempDir dir;
  const std::string path = dir / "poses.jsonl";
  {
    std::ofstream out(path);
    for (const char* name : {"open", "fist", "point"}) {
      HandPose p = posture(name);
      p.translation = {1, 2, 3};  // ignored: the view sampler sets the global transform
      out << pose_to_json(p).dump() << "\n";
    }
  }
  SamplingConfig c;
  c.pose.sampler = path;
  const FrameSampler sampler(c, render::camera_preset("icvl").intrinsics);
  for (uint64_t i = 0; i < 9; ++i) {
    const char* expected = i % 3 == 0 ? "open" : i % 3 == 1 ? "fist" : "point";
    EXPECT_EQ(sampler.frame(1, i).pose.angles, posture(expected).angles) << i;
  }
  // A bad line names the file and the line.
  {
    std::ofstream out(path, std::ios::app);
    out << "{\"angles_deg\": {\"index_pip_flex\": 10}}\n";
  }
  const std::string e = error_of([&] { FrameSampler s(c, render::camera_preset("icvl").intrinsics); });
  EXPECT_NE(e.find(path + ":4"), std::string::npos) << e;
  c.pose.sampler = dir / "missing.jsonl";
  EXPECT_NE(error_of([&] { FrameSampler s(c, render::camera_preset("icvl").intrinsics); }).find("missing.jsonl"), std::string::npos);
}

TEST(SamplingConfig, JsonRoundTrip) {
  SamplingConfig c;
  c.pose.sampler = "postures";
  c.pose.postures = {"fist", "open"};
  c.pose.posture_sigma_deg = 5.5;
  c.pose.collision.tolerance_m = 0.003;
  c.view.mode = ViewMode::kUniform;
  c.view.inplane_deg = {-45, 45};
  c.placement.distance_m = {0.3, 0.7};
  c.placement.margin_px = 4;
  c.shape.left_fraction = 1.0;
  c.shape.hand_length_m = {0.18, 0.2};
  c.forearm.probability = 0.9;
  c.background.probability = 0.1;
  c.sequence.enabled = true;
  c.sequence.frames = 120;
  c.sequence.max_angular_speed_deg_s = 200;
  const nlohmann::json j = sampling_config_to_json(c);
  EXPECT_EQ(sampling_config_from_json(j, "test"), c);
  // Text round trip too, and an empty object is the default config.
  EXPECT_EQ(sampling_config_from_json(nlohmann::json::parse(j.dump()), "test"), c);
  EXPECT_EQ(sampling_config_from_json(nlohmann::json::object(), "test"), SamplingConfig{});
  EXPECT_EQ(sampling_config_to_json(SamplingConfig{}), sampling_config_to_json(
                                                           sampling_config_from_json(
                                                               sampling_config_to_json(SamplingConfig{}), "t")));
}

TEST(SamplingConfig, BadConfigsNameTheField) {
  auto err = [](const char* text) {
    return error_of([&] { (void)sampling_config_from_json(nlohmann::json::parse(text), "cfg.json"); });
  };
  auto has = [](const std::string& e, const char* what) {
    return e.find(what) != std::string::npos && e.rfind("cfg.json: ", 0) == 0;
  };
  std::string e = err(R"({"veiw": {}})");
  EXPECT_TRUE(has(e, "veiw: unknown key")) << e;
  e = err(R"({"pose": {"collision": {"tolerence_m": 0.1}}})");
  EXPECT_TRUE(has(e, "pose.collision.tolerence_m: unknown key")) << e;
  e = err(R"({"sequence": {"frames": -5}})");
  EXPECT_TRUE(has(e, "sequence.frames = -5")) << e;
  e = err(R"({"placement": {"max_attempts": -1}})");
  EXPECT_TRUE(has(e, "placement.max_attempts = -1")) << e;
  e = err(R"({"placement": {"distance_m": [-0.5, 0.5]}})");
  EXPECT_TRUE(has(e, "placement.distance_m")) << e;
  e = err(R"({"view": {"yaw_deg": [30, -30]}})");
  EXPECT_TRUE(has(e, "view.yaw_deg = [30, -30]")) << e;
  EXPECT_TRUE(has(e, "min > max")) << e;
  e = err(R"({"view": {"mode": "grd"}})");
  EXPECT_TRUE(has(e, "view.mode")) << e;
  e = err(R"({"shape": {"left_fraction": "half"}})");
  EXPECT_TRUE(has(e, "shape.left_fraction: expected a number")) << e;
  e = err(R"({"sequence": {"frames": 2.5}})");
  EXPECT_TRUE(has(e, "sequence.frames: expected an integer")) << e;
  e = err(R"({"pose": {"sampler": "gaussian"}})");
  EXPECT_TRUE(has(e, "pose.sampler = 'gaussian'")) << e;
  e = err(R"({"pose": {"postures": ["fist", "wave"]}})");
  EXPECT_TRUE(has(e, "pose.postures")) << e;
  e = err(R"({"shape": {"hand_width_m": [0.05, 0.09]}})");
  EXPECT_TRUE(has(e, "shape.hand_width_m")) << e;
  e = err(R"({"background": {"gap_m": [0.1]}})");
  EXPECT_TRUE(has(e, "background.gap_m: expected [min, max]")) << e;
  e = err(R"([1, 2])");
  EXPECT_TRUE(has(e, "expected a JSON object")) << e;
  // Every message is one line.
  EXPECT_EQ(err(R"({"veiw": {}})").find('\n'), std::string::npos);
}

}  // namespace
}  // namespace handforge::generator
