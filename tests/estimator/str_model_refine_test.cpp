// handforge model refine: the kinematic refinement fitted to a trained STR model's trees gives the
// bytes training with --posedb gives, and bad inputs are refused with one line and nothing written.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/estimator/str_fixture.h"
#include "tests/support/cli.h"

namespace handforge::estimator {
namespace {

using handforge::testing::expect_error;
using handforge::testing::run_cli;
using handforge::testing::slurp;
using handforge::testing::TempDir;

// A small STR forest (one tree) of the fixture, with `extra` training options.
std::string train_small(const testing::StrFixture& f, const std::string& out, const std::string& extra) {
  std::string args = testing::str_train_args(f, out) + extra;
  args.replace(args.find(" --trees 2 --depth-max 12"), 25, " --trees 1 --depth-max 8");
  const auto r = run_cli(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return out;
}

TEST(StrModelRefine, IsTrainingWithThePoseDatabase) {
  TempDir tmp;
  const auto f = testing::str_fixture();
  const std::string plain = train_small(f, tmp / "plain.model", "");
  const std::string trained = train_small(f, tmp / "trained.model", " --posedb " + f.posedb + " --reject-sigma 4");
  const auto r = run_cli("model refine " + plain + " --posedb " + f.posedb + " --reject-sigma 4 --out " + (tmp / "refined.model"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("32-component GMMs of 4096 poses"), std::string::npos) << r.out;
  EXPECT_EQ(slurp(tmp / "refined.model"), slurp(trained));
  // Other options give another refinement of the same trees.
  ASSERT_EQ(run_cli("model refine " + plain + " --posedb " + f.posedb + " --out " + (tmp / "default.model")).exit_code, 0);
  EXPECT_NE(slurp(tmp / "default.model"), slurp(trained));
  const auto e = run_cli("eval --model " + (tmp / "default.model") + " --data " + f.corpus + " --frames 40 --json");
  EXPECT_EQ(e.exit_code, 0) << e.err;
}

TEST(StrModelRefine, BadInputIsOneLineAndWritesNothing) {
  TempDir tmp;
  const auto f = testing::str_fixture();
  // The options and the database are checked before the model is read: no STR model is needed.
  const std::string plain = tmp / "never-read.model";
  ASSERT_EQ(run_cli("train --kind mean-pose --data " + f.corpus + " --quiet --out " + (tmp / "mean.model")).exit_code, 0);
  const std::string out = tmp / "out.model";
  expect_error(run_cli("model refine " + (tmp / "mean.model") + " --posedb " + f.posedb + " --out " + out),
               "a mean-pose model, expected an str model");
  expect_error(run_cli("model refine " + plain + " --posedb " + f.posedb + " --reject-sigma 0 --out " + out),
               "rejection threshold");
  expect_error(run_cli("model refine " + plain + " --posedb " + (tmp / "mean.model") + " --out " + out), "mean.model");
  expect_error(run_cli("model refine " + (tmp / "missing.model") + " --posedb " + f.posedb + " --out " + out), "missing.model");
  EXPECT_FALSE(std::filesystem::exists(out));
  // Refinement options need a pose database to refine with.
  expect_error(run_cli(testing::str_train_args(f, out) + " --gmm-components 8"), "need --posedb");
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace handforge::estimator
