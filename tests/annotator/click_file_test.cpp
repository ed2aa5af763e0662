#include <gtest/gtest.h>

#include <fstream>

#include "annotator/click/click_file.h"
#include "annotator/click/click_observation.h"
#include "tests/support/cli.h"
#include "tests/support/error_of.h"

namespace handforge::annotator {
namespace {

using handforge::testing::error_of;
using handforge::testing::TempDir;

std::string write(const TempDir& dir, const std::string& text) {
  const std::string path = dir / "clicks.jsonl";
  std::ofstream(path) << text;
  return path;
}

TEST(ClickFile, ParsesNamesIndicesAndFrameIndices) {
  const FrameClicks f = parse_clicks_line(
      R"({"frame": 42, "clicks": [{"joint": "index_tip", "u": 10.5, "v": 20, "visible": true},)"
      R"( {"joint": 0, "u": 1, "v": 2, "visible": false}]})",
      "c:1");
  EXPECT_EQ(f.frame, "00000042");
  ASSERT_TRUE(f.joints[render::kIndexTip]);
  EXPECT_DOUBLE_EQ(f.joints[render::kIndexTip]->u, 10.5);
  EXPECT_TRUE(f.joints[render::kIndexTip]->visible);
  ASSERT_TRUE(f.joints[render::kWrist]);
  EXPECT_FALSE(f.joints[render::kWrist]->visible);
  EXPECT_EQ(f.count(), 2);
  EXPECT_EQ(f.visible_count(), 1);
  // Round trip through the writer's line.
  EXPECT_EQ(parse_clicks_line(clicks_line(f), "c:2"), f);
}

TEST(ClickFile, FileRoundTripSkipsBlankLines) {
  TempDir dir;
  FrameClicks a;
  a.frame = "00000001";
  a.joints[render::kThumbTip] = Click{3.25, 4.5, false};
  FrameClicks b;
  b.frame = "00000007";
  b.joints[render::kLittleMcp] = Click{30, 40, true};
  write_clicks_file(dir / "c.jsonl", {a, b});
  std::ofstream(dir / "c.jsonl", std::ios::app) << "\n   \n";
  const auto frames = read_clicks_file(dir / "c.jsonl");
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0], a);
  EXPECT_EQ(frames[1], b);
  EXPECT_EQ(frames[1].where, dir / "c.jsonl:2");
}

TEST(ClickFile, BadLinesNameFileLineAndField) {
  TempDir dir;
  const std::string ok = R"({"frame": "00000000", "clicks": []})";
  struct Case {
    std::string line, expect;
  };
  const Case cases[] = {
      {"{not json", "clicks.jsonl:2: not a JSON line"},
      {R"({"frame": "00000001", "clicks": [{"joint": "indx_tip", "u": 1, "v": 2, "visible": true}]})",
       "clicks.jsonl:2: clicks[0].joint 'indx_tip': expected a joint name"},
      {R"({"frame": "00000001", "clicks": [{"joint": 21, "u": 1, "v": 2, "visible": true}]})",
       "clicks.jsonl:2: clicks[0].joint 21: expected a joint name"},
      {R"({"frame": "00000001", "clicks": [{"joint": 3, "u": "a", "v": 2, "visible": true}]})",
       "clicks.jsonl:2: clicks[0].u \"a\": expected a finite number"},
      {R"({"frame": "00000001", "clicks": [{"joint": 3, "u": 1, "v": 2}]})", "clicks.jsonl:2: clicks[0].visible: missing"},
      {R"({"frame": "00000001", "clicks": [{"joint": 3, "u": 1, "v": 2, "visible": 1}]})",
       "clicks.jsonl:2: clicks[0].visible 1: expected true or false"},
      {R"({"frame": "00000001", "clicks": [{"joint": 3, "u": 1, "v": 2, "visible": true},)"
       R"( {"joint": "thumb_ip", "u": 1, "v": 2, "visible": true}]})",
       "clicks.jsonl:2: clicks[1].joint thumb_ip: clicked twice"},
      {R"({"frame": -3, "clicks": []})", "clicks.jsonl:2: frame -3: expected a frame id"},
      {R"({"clicks": []})", "clicks.jsonl:2: frame: missing"},
      {R"({"frame": "00000001", "click": []})", "clicks.jsonl:2: unknown key 'click'"},
      {ok, "clicks.jsonl:2: frame 00000000: appears on an earlier line"},
  };
  for (const auto& c : cases) {
    const std::string path = write(dir, ok + "\n" + c.line + "\n");
    const std::string err = error_of([&] { read_clicks_file(path); });
    EXPECT_NE(err.find(c.expect), std::string::npos) << c.line << "\n -> " << err;
    EXPECT_EQ(err.find('\n'), std::string::npos) << err;
  }
  EXPECT_NE(error_of([&] { read_clicks_file(dir / "missing.jsonl"); }).find("missing.jsonl: cannot read"),
            std::string::npos);
}

TEST(ClickObservation, VisibleClicksBecomeJointCentresOccludedStay2D) {
  render::CameraIntrinsics cam;
  cv::Mat1f depth(cam.height, cam.width, 0.0f);
  depth(cv::Rect(100, 100, 20, 20)) = 0.5f;
  FrameClicks f;
  f.frame = "00000000";
  f.where = "c:1";
  f.joints[render::kIndexTip] = Click{110, 105, true};
  f.joints[render::kWrist] = Click{60, 70, false};
  ClickObservationOptions o;
  const ClickObservations obs = observe_clicks(f, depth, cam, o);
  const auto& tip = obs.joints[render::kIndexTip];
  ASSERT_EQ(tip.kind, JointClick::kVisible);
  EXPECT_FLOAT_EQ(tip.surface_depth_m, 0.5f);
  const double z = 0.5 + o.centre_offset_m[render::kIndexTip];
  EXPECT_GT(o.centre_offset_m[render::kIndexTip], 0.003);  // a fingertip's flesh radius, several mm
  EXPECT_NEAR(tip.xyz.z(), z, 1e-6);
  // The 3D point projects back onto the click.
  EXPECT_NEAR(cam.project(tip.xyz).x(), 110, 1e-9);
  EXPECT_NEAR(cam.project(tip.xyz).y(), 105, 1e-9);
  EXPECT_EQ(obs.joints[render::kWrist].kind, JointClick::kOccluded);
  EXPECT_EQ(obs.joints[render::kThumbTip].kind, JointClick::kNone);
  EXPECT_EQ(obs.visible_mask(), 1u << render::kIndexTip);
  EXPECT_EQ(obs.occluded_mask(), 1u << render::kWrist);
  EXPECT_TRUE(obs.warnings.empty());
}

TEST(ClickObservation, VisibleClickOnMissingDepthIsReportedAndOccluded) {
  render::CameraIntrinsics cam;
  cv::Mat1f depth(cam.height, cam.width, 0.0f);
  FrameClicks f;
  f.frame = "00000003";
  f.where = "clicks.jsonl:4";
  f.joints[render::kRingTip] = Click{50, 60, true};
  const ClickObservations obs = observe_clicks(f, depth, cam);
  EXPECT_EQ(obs.joints[render::kRingTip].kind, JointClick::kOccluded);
  ASSERT_EQ(obs.warnings.size(), 1u);
  EXPECT_NE(obs.warnings[0].find("clicks.jsonl:4: ring_tip visible at (u, v) = (50.0, 60.0) but no depth"),
            std::string::npos)
      << obs.warnings[0];
}

TEST(ClickObservation, ClicksOutsideTheImageAreErrors) {
  render::CameraIntrinsics cam;
  cv::Mat1f depth(cam.height, cam.width, 0.5f);
  FrameClicks f;
  f.frame = "00000003";
  f.where = "clicks.jsonl:4";
  f.joints[render::kRingTip] = Click{319.4, 239.4, false};  // last pixel: inside
  EXPECT_NO_THROW(observe_clicks(f, depth, cam));
  f.joints[render::kRingTip] = Click{320.0, 10, false};
  EXPECT_EQ(error_of([&] { observe_clicks(f, depth, cam); }),
            "clicks.jsonl:4: ring_tip (u, v) = (320.0, 10.0): outside the 320x240 image");
  f.joints[render::kRingTip] = Click{5, -0.6, true};
  EXPECT_NE(error_of([&] { observe_clicks(f, depth, cam); }).find("outside the 320x240 image"), std::string::npos);
}

}  // namespace
}  // namespace handforge::annotator
