// The OpenNI2 sources, end to end through OpenNI itself: Debian's libopenni2 ships a test driver,
// "Dummy" (Source/Drivers/DummyDevice in OpenNI2), a 320x240 depth device at 30 fps whose frames
// are known exactly: row 0 is 2000 mm, and a moving disc holds 1000 + 3 (u - v) mm at pixel (u, v);
// every other pixel is 0. The tests read it as `openni2:Dummy` through the library, checking every
// pixel of every frame against that formula (units, stride, orientation), and through `handforge
// run`. Skipped in builds without OpenNI2 (scripts/install-deps.sh installs it, so CI runs them).
// Not covered: replaying `oni:FILE` frames. A recording of the dummy device made with OpenNI's own
// Recorder replays no frame through Debian's OniFile driver (its player thread never delivers,
// at any speed), and no real recording is at hand; only the errors of `oni:` are tested.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "estimator/live/openni2_source.h"
#include "estimator/live/source_spec.h"
#include "render/sensor/camera_presets.h"
#include "tests/estimator/corpus_fixture.h"
#include "tests/support/cli.h"
#include "tests/support/error_of.h"

namespace handforge::estimator {
namespace {

using handforge::testing::error_of;
using handforge::testing::run_cli;
using handforge::testing::TempDir;

// Pixels that break the dummy device's formula; 0 for a frame it could have produced.
int pixels_off_the_dummy_pattern(const cv::Mat1f& depth_m, int* disc_pixels) {
  int wrong = 0;
  *disc_pixels = 0;
  for (int v = 0; v < depth_m.rows; ++v)
    for (int u = 0; u < depth_m.cols; ++u) {
      const long mm = std::lround(depth_m(v, u) * 1000.0);
      if (v == 0) {
        wrong += mm != 2000;
      } else if (mm != 0) {
        wrong += mm != 1000 + 3 * (u - v);
        ++*disc_pixels;
      }
    }
  return wrong;
}

SourceOptions icvl_camera() {
  SourceOptions o;
  o.camera = render::camera_preset("icvl").intrinsics;  // the dummy device reports no field of view
  return o;
}


TEST(LiveOpenNi2, DeviceFramesArriveInMillimetresPixelForPixel) {
  if (!openni2_available()) GTEST_SKIP() << "built without OpenNI2";
  auto source = open_frame_source("openni2:Dummy", icvl_camera());
  EXPECT_NE(source->describe().find("openni2:Dummy (320x240)"), std::string::npos) << source->describe();
  std::atomic<bool> stop{false};
  for (int i = 0; i < 5; ++i) {
    SourceFrame frame;
    ASSERT_TRUE(source->next(frame, stop));
    ASSERT_EQ(frame.depth_m.cols, 320);
    ASSERT_EQ(frame.depth_m.rows, 240);
    int disc = 0;
    EXPECT_EQ(pixels_off_the_dummy_pattern(frame.depth_m, &disc), 0) << "frame " << i;
    EXPECT_GT(disc, 0) << "frame " << i;
    EXPECT_EQ(frame.index, static_cast<uint64_t>(i));
  }
}

TEST(LiveOpenNi2, RunEstimatesDeviceFramesFromTheCommandLine) {
  if (!openni2_available()) GTEST_SKIP() << "built without OpenNI2";
  TempDir dir;
  const std::string data = testing::tiny_corpus();
  const auto trained = run_cli("train --kind mean-pose --data " + data + " --out " + (dir / "m.model"));
  ASSERT_EQ(trained.exit_code, 0) << trained.err;
  const auto r = run_cli("run --model " + dir / "m.model" +
                         " --source openni2:Dummy --camera icvl --frames 10 --json --quiet --out " + (dir / "live"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary.at("frames_read").get<int>(), 10) << r.out;
  EXPECT_EQ(summary.at("frames_read").get<int>(),
            summary.at("frames_estimated").get<int>() + summary.at("frames_dropped").get<int>());
  EXPECT_GT(summary.at("frames_estimated").get<int>(), 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "live/estimates.jsonl"));
}

TEST(LiveOpenNi2, BadDevicesAndRecordingsAreOneLine) {
  TempDir dir;
  std::ofstream(dir / "junk.oni") << "not a recording";
  if (!openni2_available()) {
    EXPECT_NE(error_of([&] { open_frame_source("openni2", {}); }).find("built without OpenNI2"), std::string::npos);
    return;
  }
  EXPECT_NE(error_of([&] { open_frame_source("openni2:Dummy", {}); }).find("no usable field of view"), std::string::npos);
  EXPECT_NE(error_of([&] { open_frame_source("openni2:NoSuchDevice", {}); }).find("openni2:NoSuchDevice: cannot open"),
            std::string::npos);
  EXPECT_NE(error_of([&] { open_frame_source("oni:" + dir / "junk.oni", {}); }).find("junk.oni: cannot open"),
            std::string::npos);
  SourceOptions wrong = icvl_camera();
  wrong.camera = render::camera_preset("nyu").intrinsics;
  EXPECT_NE(error_of([&] { open_frame_source("openni2:Dummy", wrong); }).find("stream is 320x240, --camera is 640x480"),
            std::string::npos);
  const auto r = run_cli("run --model " + dir / "none.model" + " --source oni:" + dir / "junk.oni");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(r.error_is_one_line()) << r.err;
}

}  // namespace
}  // namespace handforge::estimator
