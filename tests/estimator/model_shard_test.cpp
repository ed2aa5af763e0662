// Trees trained as independent tasks (docs/distributed.md "Forests"): `train --shard K/N` tasks,
// started the way a Slurm array or a Kubernetes Indexed Job starts them, merged by
// `handforge model merge`, give the model file one run writes, byte for byte; bad merges are refused.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "tests/estimator/corpus_fixture.h"
#include "tests/support/cli.h"

namespace handforge::estimator {
namespace {

using handforge::testing::expect_error;
using handforge::testing::run_cli;
using handforge::testing::slurp;
using handforge::testing::script_exit_status;
using handforge::testing::TempDir;

const std::string kScripts = std::string(HANDFORGE_SOURCE_DIR) + "/scripts/distributed/";

// Small forests: the property is the bytes, not the accuracy.
std::string train_flags(const std::string& kind, int trees, int seed = 7) {
  const std::string common = " --data " + testing::tiny_corpus() + " --frames 60 --trees " + std::to_string(trees) +
                             " --features 30 --thresholds 5 --seed " + std::to_string(seed) + " --threads 2 --quiet";
  if (kind == "lrf") return "--kind lrf --depth-max 4 --error-depth 2" + common;
  return "--kind " + kind + " --depth-max 6" + common;
}

TEST(ModelShards, FourTasksOfFourTreesMergedEqualOneSixteenTreeRun) {
  TempDir tmp;
  const std::string flags = train_flags("holistic", 16);
  ASSERT_EQ(run_cli("train " + flags + " --out " + (tmp / "one.model")).exit_code, 0);
  const std::string task = kScripts + "train-task.sh " + (tmp / "dist") + " " + flags;
  ASSERT_EQ(script_exit_status("SHARD_INDEX=0 SHARD_COUNT=4 " + task), 0);
  ASSERT_EQ(script_exit_status("SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=4 " + task), 0);
  ASSERT_EQ(script_exit_status("JOB_COMPLETION_INDEX=2 SHARD_COUNT=4 " + task), 0);
  ASSERT_EQ(script_exit_status("SHARD_INDEX=3 SHARD_COUNT=4 " + task), 0);
  // A requeued task whose shard is complete leaves it as it is.
  const auto written = std::filesystem::last_write_time(tmp.path / "dist" / "shard-3.model");
  ASSERT_EQ(script_exit_status("SHARD_INDEX=3 SHARD_COUNT=4 " + task), 0);
  EXPECT_EQ(std::filesystem::last_write_time(tmp.path / "dist" / "shard-3.model"), written);
  ASSERT_EQ(script_exit_status(kScripts + "merge-model.sh " + (tmp / "dist") + " 4"), 0);
  EXPECT_EQ(slurp(tmp.path / "dist" / "forest.model"), slurp(tmp.path / "one.model"));
}

TEST(ModelShards, EveryForestKindMergesToTheWholeModel) {
  for (const std::string kind : {"patch", "segmentation", "lrf"}) {
    TempDir tmp;
    const std::string flags = train_flags(kind, 3);
    ASSERT_EQ(run_cli("train " + flags + " --out " + (tmp / "one.model")).exit_code, 0) << kind;
    for (int k = 0; k < 2; ++k)
      ASSERT_EQ(run_cli("train " + flags + " --shard " + std::to_string(k) + "/2 --out " + (tmp / std::to_string(k))).exit_code, 0);
    const auto merged = run_cli("model merge " + (tmp / "merged.model") + " " + (tmp / "1") + " " + (tmp / "0"));
    ASSERT_EQ(merged.exit_code, 0) << merged.err;
    EXPECT_NE(merged.out.find("merged 2 " + kind + " shards into"), std::string::npos) << merged.out;
    EXPECT_EQ(slurp(tmp.path / "merged.model"), slurp(tmp.path / "one.model")) << kind;
  }
}

TEST(ModelShards, BadMergesAndUnmergedShardsAreRefusedWithOneLine) {
  TempDir tmp;
  const std::string flags = train_flags("holistic", 4);
  for (int k = 0; k < 2; ++k)
    ASSERT_EQ(run_cli("train " + flags + " --shard " + std::to_string(k) + "/2 --out " + (tmp / ("s" + std::to_string(k)))).exit_code, 0);
  ASSERT_EQ(run_cli("train " + train_flags("holistic", 4, 8) + " --shard 1/2 --out " + (tmp / "other")).exit_code, 0);
  ASSERT_EQ(run_cli("train " + flags + " --out " + (tmp / "whole")).exit_code, 0);
  const std::string out = tmp / "merged.model";
  expect_error(run_cli("model merge " + out + " " + (tmp / "s0")), "shard 1/2 of the holistic run is missing");
  expect_error(run_cli("model merge " + out + " " + (tmp / "s0") + " " + (tmp / "s0")), "is given twice");
  expect_error(run_cli("model merge " + out + " " + (tmp / "s0") + " " + (tmp / "other")), "of another run");
  expect_error(run_cli("model merge " + out + " " + (tmp / "s0") + " " + (tmp / "whole")), "expected a model shard");
  EXPECT_FALSE(std::filesystem::exists(out));
  // A shard is not a model: evaluating it asks for the merge.
  expect_error(run_cli("eval --model " + (tmp / "s0") + " --data " + testing::tiny_corpus() + " --frames 2"),
               "join all N shards with handforge model merge");
  // Options: out of range, more shards than trees, kinds without trees, validating a part.
  expect_error(run_cli("train " + flags + " --shard 2/2 --out " + (tmp / "x")), "expected K/N with 0 <= K < N");
  expect_error(run_cli("train " + flags + " --shard 0/5 --out " + (tmp / "x")), "at most one shard per tree");
  expect_error(run_cli("train --kind mean-pose --data " + testing::tiny_corpus() + " --shard 0/2 --out " + (tmp / "x")),
               "not mean-pose");
  expect_error(run_cli("train " + flags + " --shard 0/2 --validate " + testing::tiny_corpus() + " --out " + (tmp / "x")),
               "--validate needs the whole model");
  EXPECT_FALSE(std::filesystem::exists(tmp.path / "x"));
}

}  // namespace
}  // namespace handforge::estimator
