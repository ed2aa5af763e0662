// handforge train --kind hsf --rotation-clusters K, then eval (by the classifier, and with
// --true-rotation-cluster) and bench estimate on it unchanged; bad K, the conditioning option on a
// model without clusters and on frames without pose parameters: one line each, nothing written.
#include <gtest/gtest.h>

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

const std::string kSmall = " --trees 2 --depth-max 6 --features 30 --jitters 3 --threads 2 --quiet";

// A 2-cluster model of the tiny corpus's first 120 frames, trained once per test process.
std::string rotation_model() {
  static TempDir tmp;
  static const std::string path = [] {
    const std::string p = tmp / "rot.model";
    const auto r = run_cli("train --kind hsf --rotation-clusters 2 --data " + testing::tiny_corpus() + " --frames 120" +
                           kSmall + " --out " + p);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return p;
  }();
  return path;
}

double mean_error(const std::string& args) {
  const auto r = run_cli("eval --model " + rotation_model() + " --data " + testing::tiny_corpus() +
                         " --frames 10 --samples 4 --hypotheses 3 --threads 2 --json --quiet " + args);
  EXPECT_EQ(r.exit_code, 0) << args << ": " << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["estimator"], "hsf-rotation");
  return j["mean_error_mm"].get<double>();
}

TEST(RotationCli, TrainsEvaluatesAndBenchmarks) {
  const double by_classifier = mean_error(""), by_truth = mean_error("--true-rotation-cluster");
  EXPECT_GT(by_classifier, 0.0);
  EXPECT_GT(by_truth, 0.0);
  const auto b = run_cli("bench estimate --model " + rotation_model() + " --data " + testing::tiny_corpus() +
                         " --frames 5 --seconds 0.2 --hypotheses 2 --json");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_GT(nlohmann::json::parse(b.out)["frames_per_second"].get<double>(), 0.0);
}

TEST(RotationCli, RefusesBadClusterCountsWithOneLineAndWritesNothing) {
  const std::string data = testing::tiny_corpus();
  TempDir tmp;
  for (const std::string k : {"0", "257", "-2"}) {
    expect_error(run_cli("train --kind hsf --rotation-clusters " + k + " --data " + data + " --frames 40" + kSmall +
                         " --out " + (tmp / "x.model")),
                 "--rotation-clusters " + k);
    EXPECT_FALSE(std::filesystem::exists(tmp / "x.model")) << k;
  }
  expect_error(run_cli("train --kind hsf --rotation-clusters 20 --data " + data + " --frames 40" + kSmall + " --out " +
                       (tmp / "x.model")),
               "training frames, expected >= 10 (fewer --rotation-clusters or more frames)");
  EXPECT_FALSE(std::filesystem::exists(tmp / "x.model"));
  expect_error(run_cli("train --kind holistic --rotation-clusters 2 --data " + data + " --frames 40 --out " + (tmp / "x.model")),
               "--rotation-clusters applies to --kind hsf, not holistic");
}

TEST(RotationCli, RefusesTrueClusterConditioningWithoutClustersOrPoses) {
  const std::string data = testing::tiny_corpus();
  TempDir tmp;
  const auto m = run_cli("train --kind mean-pose --data " + data + " --frames 20 --quiet --out " + (tmp / "m.model"));
  ASSERT_EQ(m.exit_code, 0) << m.err;
  expect_error(run_cli("eval --model " + (tmp / "m.model") + " --data " + data + " --true-rotation-cluster --report " +
                       (tmp / "rep")),
               "--true-rotation-cluster applies to hsf-rotation models (train --kind hsf --rotation-clusters K); " +
                   (tmp / "m.model") + " is a mean-pose model");
  // Three frames of the tiny corpus's camera exported to the ICVL layout and imported back: frames
  // without pose parameters.
  const std::string config = tmp / "config.json";
  std::ofstream(config) << R"({"count": 3, "seed": 5, "camera": {"preset": "icvl"}, "noise": "none",
      "output": {"format": "native"}, "sampling": {"pose": {"sampler": "bending"}, "shape": {"left_fraction": 0.0}}})";
  const auto g = run_cli("generate --config " + config + " --threads 1 --quiet --out " + (tmp / "three"));
  ASSERT_EQ(g.exit_code, 0) << g.err;
  const auto x = run_cli("dataset export " + (tmp / "three") + " --format icvl --quiet --out " + (tmp / "icvl"));
  ASSERT_EQ(x.exit_code, 0) << x.err;
  const auto i = run_cli("dataset import " + (tmp / "icvl") + " --format icvl --quiet --out " + (tmp / "bare"));
  ASSERT_EQ(i.exit_code, 0) << i.err;
  const std::filesystem::path bare = tmp.path / "bare";
  expect_error(run_cli("eval --model " + rotation_model() + " --data " + bare.string() +
                       " --true-rotation-cluster --quiet --report " + (tmp / "rep2")),
               "has no pose parameters, expected frames.jsonl's pose for --true-rotation-cluster");
  EXPECT_FALSE(std::filesystem::exists(tmp / "rep2"));
}

}  // namespace
}  // namespace handforge::estimator
