#include "core/stage_profile.h"

#include <time.h>

namespace handforge {

namespace {

// The calling thread's CPU time (s): time on a core, not waiting or preempted, so a profile taken on a
// loaded machine still shows where the work goes (docs/PERFORMANCE.md, "Machine"). A system call,
// ~0.1-0.3 us, a few dozen a frame.
double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The calling thread's profile: the times, the stage being charged and since when.
struct ThreadClock {
  StageTimes* times = nullptr;
  Stage stage = Stage::kOther;
  double since = 0.0;
};
thread_local ThreadClock t_clock;

// Charges the time since the last switch to the current stage and makes `next` current.
void switch_stage(Stage next) {
  const double now = thread_cpu_seconds();
  t_clock.times->seconds[static_cast<int>(t_clock.stage)] += now - t_clock.since;
  t_clock.stage = next;
  t_clock.since = now;
}

}  // namespace

std::string_view stage_name(Stage stage) {
  static constexpr std::array<std::string_view, kStageCount> kNames = {
      "sampling", "skinning", "hand BVH refit", "forearm + background geometry", "coverage",
      "primary rays", "background fill + visibility", "noise", "PNG encoding", "file writing + record",
      "other"};
  return kNames[static_cast<int>(stage)];
}

double StageTimes::total() const {
  double sum = 0.0;
  for (double s : seconds) sum += s;
  return sum;
}

StageTimes& StageTimes::operator+=(const StageTimes& other) {
  for (int i = 0; i < kStageCount; ++i) seconds[i] += other.seconds[i];
  frames += other.frames;
  return *this;
}

StageProfile::StageProfile(StageTimes& times) {
  t_clock = ThreadClock{&times, Stage::kOther, thread_cpu_seconds()};
}

StageProfile::~StageProfile() {
  switch_stage(Stage::kOther);
  t_clock = ThreadClock{};
}

StageScope::StageScope(Stage stage) {
  if (!t_clock.times) return;
  active_ = true;
  outer_ = t_clock.stage;
  switch_stage(stage);
}

void StageScope::next(Stage next) {
  if (active_ && t_clock.times) switch_stage(next);
}

StageScope::~StageScope() {
  if (active_ && t_clock.times) switch_stage(outer_);
}

}  // namespace handforge
