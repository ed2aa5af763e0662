// The scale-out scripts of docs/distributed.md (scripts/distributed/): four shard tasks run the way a
// Slurm array or a Kubernetes Indexed Job runs them, then merged, equal one run byte for byte; the
// index comes from whichever scheduler variable is set.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "tests/generator/batch_support.h"
#include "tests/support/cli.h"

namespace handforge::generator {
namespace {

using handforge::testing::script_exit_status;
using handforge::testing::TempDir;
using testing::same_folders;

const std::string kScripts = std::string(HANDFORGE_SOURCE_DIR) + "/scripts/distributed/";

std::string write_config(const TempDir& tmp) {
  const std::string path = tmp / "config.json";
  std::ofstream(path) << R"({"count": 18, "seed": 5, "camera": {"preset": "icvl"}, "noise": "preset",
    "sampling": {"forearm": {"probability": 0.5}, "background": {"probability": 0.5}}})";
  return path;
}

TEST(DistributedScripts, FourLocalShardTasksMergedEqualOneRun) {
  TempDir tmp;
  const std::string config = write_config(tmp);
  ASSERT_EQ(script_exit_status(std::string(HANDFORGE_CLI) + " generate --quiet --config " + config + " --out " + (tmp / "one")), 0);
  ASSERT_EQ(script_exit_status(kScripts + "run-local.sh " + config + " " + (tmp / "dist") + " 4 2"), 0);
  EXPECT_TRUE(same_folders(tmp.path / "one", tmp.path / "dist" / "dataset"));
}

TEST(DistributedScripts, ShardIndexComesFromSlurmKubernetesOrPlainVariables) {
  TempDir tmp;
  const std::string config = write_config(tmp);
  const std::string task = kScripts + "shard-task.sh " + config + " ";
  ASSERT_EQ(script_exit_status("SHARD_INDEX=2 SHARD_COUNT=3 " + task + (tmp / "plain") + " --quiet"), 0);
  ASSERT_EQ(script_exit_status("SLURM_ARRAY_TASK_ID=2 SLURM_ARRAY_TASK_COUNT=3 " + task + (tmp / "slurm") + " --quiet"), 0);
  ASSERT_EQ(script_exit_status("JOB_COMPLETION_INDEX=2 SHARD_COUNT=3 " + task + (tmp / "k8s") + " --quiet"), 0);
  EXPECT_TRUE(same_folders(tmp.path / "plain" / "shard-2", tmp.path / "slurm" / "shard-2"));
  EXPECT_TRUE(same_folders(tmp.path / "plain" / "shard-2", tmp.path / "k8s" / "shard-2"));
  // No index at all, or a merge with a shard missing: refused with a non-zero exit.
  EXPECT_NE(script_exit_status(task + (tmp / "none")), 0);
  EXPECT_NE(script_exit_status(kScripts + "merge.sh " + (tmp / "plain") + " 3"), 0);
  EXPECT_FALSE(std::filesystem::exists(tmp.path / "plain" / "dataset" / "dataset.json"));
}

}  // namespace
}  // namespace handforge::generator
