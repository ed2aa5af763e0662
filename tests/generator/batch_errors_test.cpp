// Bad input to `handforge generate` and `handforge dataset verify`: one line naming the problem,
// a non-zero exit, and nothing corrupted.
#include <gtest/gtest.h>

#include <fstream>

#include "render/hand/pose_io.h"
#include "tests/generator/batch_support.h"

namespace handforge::generator {
namespace {

using handforge::testing::CliResult;
using handforge::testing::run_cli;
using handforge::testing::TempDir;

using handforge::testing::expect_error;

TEST(BatchErrors, BadConfigAndOptionsAreOneLineErrors) {
  TempDir tmp;
  {
    std::ofstream(tmp / "typo.json") << R"({"count": 10, "sampling": {"view": {"mdoe": "grid"}}})";
    std::ofstream(tmp / "top.json") << R"({"cuont": 10})";
    std::ofstream(tmp / "neg.json") << R"({"count": -5})";
    std::ofstream(tmp / "noisekey.json") << R"({"noise": {"kind": "tof", "tof": {"supersampel": 2}}})";
    std::ofstream(tmp / "noiserange.json") << R"({"noise": {"kind": "tof", "tof": {"supersample": 0}}})";
    std::ofstream(tmp / "noisesection.json") << R"({"noise": {"kind": "tof", "kinect": {}}})";
    std::ofstream(tmp / "noisebool.json") << R"({"noise": {"kind": "tof", "tof": {"cast_all_subrays": 1}}})";
  }
  expect_error(run_cli("generate --config " + tmp / "typo.json" + " --out " + tmp / "a"), "view.mdoe");
  expect_error(run_cli("generate --config " + tmp / "top.json" + " --out " + tmp / "a"), "cuont");
  expect_error(run_cli("generate --config " + tmp / "neg.json" + " --out " + tmp / "a"), "count");
  expect_error(run_cli("generate --config " + tmp / "noisekey.json" + " --out " + tmp / "a"), "noise.tof.supersampel: unknown key");
  expect_error(run_cli("generate --config " + tmp / "noiserange.json" + " --out " + tmp / "a"), "noise.tof.supersample: 0");
  expect_error(run_cli("generate --config " + tmp / "noisesection.json" + " --out " + tmp / "a"), "noise.kinect: unknown key");
  expect_error(run_cli("generate --config " + tmp / "noisebool.json" + " --out " + tmp / "a"),
               "noise.tof.cast_all_subrays: expected true or false");
  expect_error(run_cli("generate --count -3 --out " + tmp / "a"), "count");
  expect_error(run_cli("generate --count 3 --shard 4/4 --out " + tmp / "a"), "--shard");
  expect_error(run_cli("generate --count 3 --shard 1/0 --out " + tmp / "a"), "--shard");
  expect_error(run_cli("generate --count 3 --camera nope --out " + tmp / "a"), "nope");
  EXPECT_FALSE(std::filesystem::exists(tmp / "a"));  // nothing written for a bad command
}

// A sequence whose hand cannot stay inside the image at the configured distances fails when its
// first frame is sampled (the check needs the sequence's shape): a fresh run that completed no
// frame leaves no folder behind, or an empty folder it was given empty, and a corrected config
// then generates into it.
TEST(BatchErrors, AFreshRunThatFailsBeforeItsFirstFrameLeavesNothing) {
  TempDir tmp;
  const std::string near = R"({"count": 4, "camera": {"preset": "icvl"},
      "sampling": {"placement": {"distance_m": [0.2, 0.3]}, "sequence": {"enabled": true, "frames": 2}}})";
  std::ofstream(tmp / "near.json") << near;
  expect_error(run_cli("generate --config " + tmp / "near.json" + " --quiet --out " + tmp / "a"),
               "to stay inside the 320x240 image at any pose; raise placement.distance_m.max (now 0.3 m)");
  EXPECT_FALSE(std::filesystem::exists(tmp / "a"));
  std::filesystem::create_directories(tmp / "empty");
  expect_error(run_cli("generate --config " + tmp / "near.json" + " --quiet --out " + tmp / "empty"), "raise placement");
  ASSERT_TRUE(std::filesystem::exists(tmp / "empty"));
  EXPECT_TRUE(std::filesystem::is_empty(tmp / "empty"));
  std::ofstream(tmp / "far.json") << R"({"count": 4, "camera": {"preset": "icvl"},
      "sampling": {"placement": {"distance_m": [0.5, 0.8]}, "shape": {"vary": false},
                   "sequence": {"enabled": true, "frames": 2}}})";
  const CliResult r = run_cli("generate --config " + tmp / "far.json" + " --quiet --out " + tmp / "a");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(BatchErrors, AFolderHoldingAnotherDatasetIsRefusedAndUntouched) {
  TempDir tmp;
  const std::string out = tmp / "d";
  ASSERT_EQ(run_cli("generate --count 3 --seed 1 --quiet --out " + out).exit_code, 0);
  const auto before = testing::folder_bytes(out);
  expect_error(run_cli("generate --count 3 --seed 2 --out " + out), "different dataset");
  expect_error(run_cli("generate --count 4 --seed 1 --out " + out), "different dataset");
  expect_error(run_cli("generate --count 3 --seed 1 --noise none --out " + out), "different dataset");
  EXPECT_EQ(testing::folder_bytes(out), before);
  // An unrelated non-empty folder is not written into either.
  std::filesystem::create_directories(tmp / "other");
  std::ofstream(tmp / "other/notes.txt") << "mine";
  expect_error(run_cli("generate --count 3 --out " + tmp / "other"), "not empty");
  EXPECT_EQ(testing::folder_bytes(tmp.path / "other").size(), 1u);
  // Also the interrupted (unfinished) state: .parts/run.json of another run that wrote a frame (a
  // bare claim without frames is taken over: dataset_consistency_test.cpp).
  std::filesystem::remove_all(tmp / "half");
  std::filesystem::create_directories(tmp / "half/.parts");
  std::filesystem::create_directories(tmp / "half/depth");
  std::filesystem::copy_file(out + "/dataset.json", tmp / "half/.parts/run.json");
  std::filesystem::copy_file(out + "/depth/00000000.png", tmp / "half/depth/00000000.png");
  expect_error(run_cli("generate --count 3 --seed 5 --out " + tmp / "half"), "different dataset");
}

TEST(BatchErrors, VerifyNamesTheBadFile) {
  TempDir tmp;
  const std::string out = tmp / "d";
  ASSERT_EQ(run_cli("generate --count 4 --quiet --out " + out).exit_code, 0);
  const CliResult ok = run_cli("dataset verify " + out);
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("OK, 4 frames"), std::string::npos) << ok.out;

  // Truncated depth PNG.
  const std::string depth = out + "/depth/00000002.png";
  const std::string bytes = handforge::testing::slurp(depth);
  std::ofstream(depth, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2);
  expect_error(run_cli("dataset verify " + out), "00000002.png");
  std::ofstream(depth, std::ios::binary | std::ios::trunc) << bytes;
  EXPECT_EQ(run_cli("dataset verify " + out).exit_code, 0);

  // A missing label file.
  std::filesystem::rename(out + "/label/00000001.png", tmp / "saved.png");
  expect_error(run_cli("dataset verify " + out), "label/00000001.png");
  std::filesystem::rename(tmp / "saved.png", out + "/label/00000001.png");

  // A frames.jsonl line that lost a joint.
  std::string frames = handforge::testing::slurp(out + "/frames.jsonl");
  const std::string saved = frames;
  const size_t at = frames.find("\"visible\":[") + 11;
  frames.erase(at, frames.find(',', at) - at + 1);
  std::ofstream(out + "/frames.jsonl", std::ios::binary | std::ios::trunc) << frames;
  expect_error(run_cli("dataset verify " + out), "frames.jsonl:1: joints.visible");
  std::ofstream(out + "/frames.jsonl", std::ios::binary | std::ios::trunc) << saved;

  // An edited dataset.json (count) no longer matches its frames.
  std::string info = handforge::testing::slurp(out + "/dataset.json");
  const size_t c = info.find("\"frames\": 4");
  ASSERT_NE(c, std::string::npos);
  info = info.substr(0, c) + "\"frames\": 5" + info.substr(c + 11);
  std::ofstream(out + "/dataset.json", std::ios::binary | std::ios::trunc) << info;
  expect_error(run_cli("dataset verify " + out), "frames");
}

}  // namespace
}  // namespace handforge::generator
