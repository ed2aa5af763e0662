// `generate --profile` (core/stage_profile.h, generator/batch/generate.h): every stage of a frame is
// timed, the stages account for the workers' time, and profiling changes no byte.
#include <gtest/gtest.h>

#include <time.h>

#include "tests/generator/batch_support.h"

namespace handforge::generator {
namespace {

using handforge::testing::TempDir;
using testing::same_folders;
using testing::small_run;

double stage_seconds(const StageTimes& t, Stage s) { return t.seconds[static_cast<int>(s)]; }

// The calling thread's CPU time (s).
double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

TEST(BatchProfile, StagesAreTimedAndSumToTheWorkersTime) {
  TempDir tmp;
  generate(small_run(tmp / "warm", 1, 1));  // loads the default hand once, outside the measurement
  GenerateOptions o = small_run(tmp / "p", 24, 1);
  o.profile = true;
  // One thread: the arena runs every frame on this thread, so its CPU time bounds the profile's.
  const double before = thread_cpu_seconds();
  const GenerateSummary s = generate(o);
  const double generate_cpu = thread_cpu_seconds() - before;
  ASSERT_TRUE(s.profile);
  const StageTimes& t = *s.profile;
  EXPECT_EQ(t.frames, 24u);
  // small_run has forearms, background planes and time-of-flight noise: every stage runs.
  for (int i = 0; i < kStageCount; ++i) {
    if (static_cast<Stage>(i) != Stage::kOther) {
      EXPECT_GT(t.seconds[i], 0.0) << stage_name(static_cast<Stage>(i));
    }
  }
  // The frames are nearly all of generate's time (the rest: config, sampler, writer, dataset.json).
  EXPECT_LE(t.total(), generate_cpu);
  EXPECT_GE(t.total(), 0.8 * generate_cpu);
  // The named stages claim nearly all of it; the big ones are where docs/PERFORMANCE.md says.
  EXPECT_LT(stage_seconds(t, Stage::kOther), 0.05 * t.total());
  EXPECT_GT(stage_seconds(t, Stage::kPrimaryRays), stage_seconds(t, Stage::kSampling));
  EXPECT_GT(stage_seconds(t, Stage::kNoise), stage_seconds(t, Stage::kSampling));
}

TEST(BatchProfile, ProfilingChangesNoByte) {
  TempDir tmp;
  GenerateOptions on = small_run(tmp / "on", 12, 2);
  on.profile = true;
  const GenerateSummary a = generate(on);
  const GenerateSummary b = generate(small_run(tmp / "off", 12, 2));
  EXPECT_TRUE(a.profile);
  EXPECT_FALSE(b.profile);
  EXPECT_TRUE(same_folders(tmp.path / "on", tmp.path / "off"));
}

TEST(BatchProfile, CliPrintsTheTableEvenWhenQuiet) {
  TempDir tmp;
  const auto r = handforge::testing::run_cli("generate --camera icvl --count 4 --threads 1 --quiet --profile --out " +
                                             tmp / "d");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (int i = 0; i < kStageCount; ++i)
    EXPECT_NE(r.out.find(std::string(stage_name(static_cast<Stage>(i)))), std::string::npos)
        << stage_name(static_cast<Stage>(i)) << " missing from\n" << r.out;
  EXPECT_NE(r.out.find("over 4 frames (threads: 1)"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace handforge::generator
