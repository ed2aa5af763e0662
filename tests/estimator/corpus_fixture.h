#pragma once
// A tiny ICVL-like corpus for the estimator tests (forearm and background plane in most frames, for
// the segmentation forest; the pose forests segment with the labels), generated once with the CLI and shared by the
// test processes (ctest runs each test in its own process): frames are a deterministic function of
// the config, so a finished folder is reused; an flock serialises concurrent first runs.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "estimator/training/training_frames.h"
#include "tests/support/cli.h"

namespace handforge::estimator::testing {

inline constexpr size_t kCorpusTrain = 160;  // frames [0, 160) train, [160, 200) test
inline constexpr size_t kCorpusTest = 40;

// The estimator tests' generator config: COUNT frames of the ICVL camera, preset noise, bending
// poses over a grid of views, a forearm and a background plane in most frames.
inline std::string corpus_config(int count, int seed) {
  return R"({"count": )" + std::to_string(count) + R"(, "seed": )" + std::to_string(seed) +
         R"(, "camera": {"preset": "icvl"}, "noise": "preset",
      "output": {"format": "native"},
      "sampling": {"pose": {"sampler": "bending"},
                   "view": {"mode": "grid", "roll_deg": [-30, 30], "pitch_deg": [-30, 30], "yaw_deg": [-40, 40],
                            "inplane_deg": [-30, 30]},
                   "placement": {"distance_m": [0.25, 0.4], "u_fraction": [0.4, 0.6], "v_fraction": [0.4, 0.6]},
                   "shape": {"left_fraction": 0.0}, "forearm": {"probability": 0.7},
                   "background": {"probability": 0.7, "gap_m": [0.05, 0.4]}}})";
}

inline std::string tiny_corpus() {
  const auto root = std::filesystem::temp_directory_path() / "handforge_estimator_test_corpus_v2";
  const std::string dir = (root / "data").string();
  std::filesystem::create_directories(root);
  const int lock = ::open((root / "lock").c_str(), O_CREAT | O_RDWR, 0644);
  ::flock(lock, LOCK_EX);
  if (!std::filesystem::exists(dir + "/dataset.json")) {
    const std::string config = (root / "config.json").string();
    std::ofstream(config) << corpus_config(200, 11);
    const auto r = handforge::testing::run_cli("generate --config " + config + " --threads 2 --quiet --out " + dir);
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
  ::flock(lock, LOCK_UN);
  ::close(lock);
  return dir;
}

inline TrainingFrames corpus_frames(bool train, DepthSource depth = DepthSource::kClean) {
  TrainingFrameOptions o;
  o.depth = depth;
  o.skip_frames = train ? 0 : kCorpusTrain;
  o.max_frames = train ? kCorpusTrain : kCorpusTest;
  return TrainingFrames(tiny_corpus(), o);
}

}  // namespace handforge::estimator::testing
