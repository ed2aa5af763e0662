// handforge train --kind hsf, then eval / bench estimate on it with --samples / --hypotheses; bad
// search options and frames of another camera are refused with one line and nothing written.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "tests/estimator/corpus_fixture.h"
#include "tests/support/cli.h"

namespace handforge::estimator {
namespace {

using handforge::testing::expect_error;
using handforge::testing::run_cli;
using handforge::testing::TempDir;

// A small hsf model of the tiny corpus, trained once per test process.
std::string hsf_model() {
  static TempDir tmp;
  static const std::string path = [] {
    const std::string p = tmp / "hsf.model";
    const auto r = run_cli("train --kind hsf --data " + testing::tiny_corpus() +
                           " --frames 120 --trees 2 --depth-max 8 --features 40 --threads 2 --out " + p);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("trained hierarchical sampling forests: 12 nodes x 2 trees"), std::string::npos) << r.out;
    return p;
  }();
  return path;
}

// The per-joint errors `eval --json` prints for the tiny corpus's first 12 frames with `args`.
nlohmann::json eval_joints(const std::string& args) {
  const auto r = run_cli("eval --model " + hsf_model() + " --data " + testing::tiny_corpus() +
                         " --frames 12 --samples 6 --json --quiet " + args);
  EXPECT_EQ(r.exit_code, 0) << args << ": " << r.err;
  return nlohmann::json::parse(r.out)["joints"];
}

TEST(HsfCli, TrainsAndEvaluatesWithSearchOptions) {
  const std::string data = testing::tiny_corpus();
  const auto r = run_cli("eval --model " + hsf_model() + " --data " + data + " --frames 10 --samples 4 --hypotheses 2 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["estimator"], "hsf");
  EXPECT_GT(j["mean_error_mm"].get<double>(), 0.0);
  const auto b = run_cli("bench estimate --model " + hsf_model() + " --data " + data +
                         " --frames 5 --seconds 0.2 --samples 2 --hypotheses 1 --json");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_GT(nlohmann::json::parse(b.out)["frames_per_second"].get<double>(), 0.0);
}

TEST(HsfCli, RefusesOutOfRangeSearchAndOtherModelsWithOneLine) {
  const std::string data = testing::tiny_corpus();
  TempDir tmp;
  for (const std::string args : {"--samples 1001", "--samples -1", "--hypotheses 1001", "--hypotheses -3", "--bone-points 17",
                                 "--bone-points -2", "--finger-golden 101", "--finger-golden -0.5", "--finger-golden nan",
                                 "--wrist-draws -1", "--hypotheses 3 --wrist-draws 4", "--blend -0.5", "--blend 11",
                                 "--blend nan"}) {
    const auto r = run_cli("eval --model " + hsf_model() + " --data " + data + " --frames 5 --report " + (tmp / "rep") + " " + args);
    expect_error(r, args.substr(args.rfind("--"), args.find(' ', args.rfind("--")) - args.rfind("--")));
    EXPECT_FALSE(std::filesystem::exists(tmp / "rep")) << args;
  }
  const auto m = run_cli("train --kind mean-pose --data " + data + " --frames 20 --quiet --out " + (tmp / "m.model"));
  ASSERT_EQ(m.exit_code, 0) << m.err;
  expect_error(run_cli("eval --model " + (tmp / "m.model") + " --data " + data + " --samples 3"), "is a mean-pose model");
  expect_error(run_cli("eval --model " + (tmp / "m.model") + " --data " + data + " --bone-points 2"), "is a mean-pose model");
  // bench estimate and run say the same, and run writes no overlays.
  expect_error(run_cli("bench estimate --model " + (tmp / "m.model") + " --data " + data + " --hypotheses 2"),
               "is a mean-pose model");
  expect_error(run_cli("bench estimate --model " + (tmp / "m.model") + " --data " + data + " --finger-golden 0.1"),
               "is a mean-pose model");
  expect_error(run_cli("eval --model " + (tmp / "m.model") + " --data " + data + " --wrist-draws 2"), "is a mean-pose model");
  expect_error(run_cli("eval --model " + (tmp / "m.model") + " --data " + data + " --blend 0.1"), "is a mean-pose model");
  expect_error(run_cli("run --model " + (tmp / "m.model") + " --source dir:" + data + " --hypotheses 2 --out " + (tmp / "run")),
               "is a mean-pose model");
  EXPECT_FALSE(std::filesystem::exists(tmp / "run"));
  expect_error(run_cli("train --kind hsf --data " + data + " --frames 10 --hso-samples 0 --out " + (tmp / "x.model")),
               "--samples (HSO samples per node, M) 0, expected 1..1000");
  EXPECT_FALSE(std::filesystem::exists(tmp / "x.model"));
}

TEST(HsfCli, RefusesFramesOfAnotherCameraAndWritesNothing) {
  TempDir tmp;
  const std::string config = tmp / "config.json";
  std::ofstream(config) << R"({"count": 2, "seed": 5, "camera": {"preset": "sr300"}, "noise": "none",
      "output": {"format": "native"}, "sampling": {"pose": {"sampler": "bending"}}})";
  const auto g = run_cli("generate --config " + config + " --threads 1 --quiet --out " + (tmp / "other"));
  ASSERT_EQ(g.exit_code, 0) << g.err;
  // --quiet: without it the progress bar would precede the error line on stderr.
  const auto r = run_cli("eval --model " + hsf_model() + " --data " + (tmp / "other") + " --quiet --report " + (tmp / "rep"));
  expect_error(r, "hsf model trained for the camera 320x240");
  EXPECT_FALSE(std::filesystem::exists(tmp / "rep"));
}

// The model keeps the mesh its golden energy renders with: a missing one is refused before the
// training reads the frames (frame 1's corrupt depth image would fail the reading; the memory
// estimate's 64 probes of the 200 frames, every 3.125th, pass it by), nothing written.
TEST(HsfCli, RefusesAMissingHandModelBeforeReadingTheFrames) {
  TempDir tmp;
  const std::string data = tmp / "data";
  std::filesystem::copy(testing::tiny_corpus(), data, std::filesystem::copy_options::recursive);
  std::ofstream(data + "/depth/00000001.png", std::ios::trunc) << "not a png";
  const std::string missing = tmp / "missing.glb";
  ::setenv("HANDFORGE_MODEL", missing.c_str(), 1);
  const auto r = run_cli("train --kind hsf --data " + data + " --frames 200 --trees 1 --quiet --out " + (tmp / "x.model"));
  ::unsetenv("HANDFORGE_MODEL");
  expect_error(r, missing);
  EXPECT_FALSE(std::filesystem::exists(tmp / "x.model"));
}

// The optional ranking terms (--bone-points, --finger-golden) change the estimates but not their
// dependence on the thread count (out of range or for other kinds of model: the test above).
TEST(HsfCli, RankingTermsChangeEstimatesButNotWithThreads) {
  auto joints = [](const std::string& args) { return eval_joints("--hypotheses 3 " + args).dump(); };
  const std::string terms = "--bone-points 2 --finger-golden 0.5";
  const std::string one = joints(terms + " --threads 1");
  EXPECT_EQ(one, joints(terms + " --threads 2"));
  EXPECT_NE(one, joints("--threads 1"));
  EXPECT_EQ(joints("--threads 1"), joints("--bone-points 0 --finger-golden 0 --threads 2"));  // 0 = the thesis' ranking
}

// --blend R: the joints are a weighted mean of the N hypotheses' joints, which moves them off the
// best hypothesis' but not with the thread count; R = 0 is the thesis' best hypothesis, bit for
// bit, and so is a scale so small that every other hypothesis weighs under 1e-9.
TEST(HsfCli, BlendedHypothesesChangeEstimatesButNotWithThreads) {
  auto joints = [](const std::string& args) { return eval_joints("--hypotheses 4 " + args).dump(); };
  const std::string thesis = joints("--threads 1");
  const std::string blended = joints("--blend 0.5 --threads 1");
  EXPECT_EQ(blended, joints("--blend 0.5 --threads 2"));
  EXPECT_NE(blended, thesis);
  EXPECT_EQ(joints("--blend 0 --threads 2"), thesis);
  EXPECT_EQ(joints("--blend 1e-9 --threads 2"), thesis);
}

// --wrist-draws K: hypotheses K, K + 1, ... reuse the first K hypotheses' wrist layers. With K = 1
// every hypothesis has hypothesis 0's wrist, so the estimate's wrist is the one-hypothesis
// search's, while its fingers are the best of N draws; K = N is the thesis' search, bit for bit.
TEST(HsfCli, SharedWristDrawsKeepTheFirstHypothesesWrists) {
  auto joints = [](const std::string& args) { return eval_joints("--threads 2 " + args); };
  const auto one = joints("--hypotheses 1"), own = joints("--hypotheses 4"), shared = joints("--hypotheses 4 --wrist-draws 1");
  ASSERT_EQ(one[0]["name"], "wrist");
  EXPECT_EQ(shared[0].dump(), one[0].dump());
  EXPECT_NE(own[0].dump(), one[0].dump());  // else the test would not tell shared from own wrists
  EXPECT_NE(shared.dump(), one.dump());     // the fingers are still ranked among 4 draws
  EXPECT_EQ(joints("--hypotheses 4 --wrist-draws 4").dump(), own.dump());
}

// Two short sequences of the tiny corpus's camera (the sequences' hand must stay in the image at
// any pose, so they stand farther than the corpus' hands), generated once per test process.
std::string tiny_sequences() {
  static TempDir tmp;
  static const std::string dir = [] {
    const std::string config = tmp / "config.json", out = tmp / "seq";
    std::ofstream(config) << R"({"count": 16, "seed": 12, "camera": {"preset": "icvl"}, "noise": "preset",
      "output": {"format": "native"},
      "sampling": {"pose": {"sampler": "bending"}, "shape": {"left_fraction": 0.0},
                   "placement": {"distance_m": [0.35, 0.6]}, "sequence": {"enabled": true, "frames": 8}}})";
    const auto r = run_cli("generate --config " + config + " --threads 2 --quiet --out " + out);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return out;
  }();
  return dir;
}

// --temporal (thesis §7.6.1): each node also scores the previous frame's chosen partial pose, which
// changes the estimates of every frame after a sequence's first, and not with the thread count
// (the sequences run in parallel, their frames in order); the first frame of each sequence has
// nothing to follow. Other models and frames outside sequences are refused with one line.
TEST(HsfCli, TemporalTermFollowsEachSequenceAlikeAtAnyThreadCount) {
  auto per_frame = [](const std::string& args) {
    const auto r = run_cli("eval --model " + hsf_model() + " --data " + tiny_sequences() +
                           " --samples 4 --hypotheses 2 --per-frame --json --quiet " + args);
    EXPECT_EQ(r.exit_code, 0) << args << ": " << r.err;
    return nlohmann::json::parse(r.out)["per_frame"];
  };
  const auto plain = per_frame("--threads 2"), one = per_frame("--temporal --threads 1");
  EXPECT_EQ(one.dump(), per_frame("--temporal --threads 2").dump());
  ASSERT_EQ(one.size(), 16u);
  int changed = 0;
  for (size_t i = 0; i < one.size(); ++i) {
    if (i % 8 == 0) EXPECT_EQ(one[i].dump(), plain[i].dump()) << "frame " << i << " starts a sequence";
    else changed += one[i].dump() != plain[i].dump();
  }
  EXPECT_GE(changed, 3) << "of 14 frames that follow another";

  TempDir tmp;
  const auto m = run_cli("train --kind mean-pose --data " + testing::tiny_corpus() + " --frames 20 --quiet --out " + (tmp / "m.model"));
  ASSERT_EQ(m.exit_code, 0) << m.err;
  expect_error(run_cli("eval --model " + (tmp / "m.model") + " --data " + tiny_sequences() + " --temporal --quiet"),
               "--temporal applies to hsf models");
  expect_error(run_cli("run --model " + (tmp / "m.model") + " --source dir:" + tiny_sequences() + " --temporal --out " + (tmp / "run")),
               "--temporal applies to hsf models");
  EXPECT_FALSE(std::filesystem::exists(tmp / "run"));
  expect_error(run_cli("eval --model " + hsf_model() + " --data " + testing::tiny_corpus() + " --frames 3 --temporal --quiet --report " +
                       (tmp / "rep")),
               "belongs to no sequence, expected the frames of generated sequences for --temporal");
  EXPECT_FALSE(std::filesystem::exists(tmp / "rep"));
}

}  // namespace
}  // namespace handforge::estimator
