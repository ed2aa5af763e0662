#pragma once
// Where a worker thread's CPU time goes, stage by stage (`handforge generate --profile`,
// docs/formats.md "Profiling a run"). A thread installs a StageTimes with StageProfile; code on that
// thread marks its stages with StageScope. The thread's time is partitioned: entering a stage
// pauses the enclosing one, so the stages of a frame sum exactly to the thread's CPU time in it.
// Without an installed profile a StageScope reads no clock (one thread-local load), so the hot path
// costs nothing when profiling is off; profiling never changes what is computed.
#include <array>
#include <cstdint>
#include <string_view>

namespace handforge {

// In pipeline order; kOther is the time of a profiled region that no stage claims.
enum class Stage : int {
  kSampling, kSkinning, kRefit, kForearm, kCoverage, kPrimaryRays, kBackground, kNoise,
  kEncoding, kWriting, kOther, kCount
};
inline constexpr int kStageCount = static_cast<int>(Stage::kCount);

// One line's label of the profile table, e.g. "primary rays".
std::string_view stage_name(Stage stage);

struct StageTimes {
  std::array<double, kStageCount> seconds{};  // thread CPU time
  uint64_t frames = 0;

  double total() const;
  StageTimes& operator+=(const StageTimes& other);
};

// Installs `times` as the calling thread's profile until destruction (time is charged to kOther
// until a stage starts). One per thread at a time.
class StageProfile {
 public:
  explicit StageProfile(StageTimes& times);
  ~StageProfile();
  StageProfile(const StageProfile&) = delete;
  StageProfile& operator=(const StageProfile&) = delete;
};

// Charges the time until its destruction to `stage` on this thread, if a profile is installed.
class StageScope {
 public:
  explicit StageScope(Stage stage);
  ~StageScope();
  // Ends this scope's current stage and charges what follows to `next` (the pipeline's next step).
  void next(Stage next);
  StageScope(const StageScope&) = delete;
  StageScope& operator=(const StageScope&) = delete;

 private:
  Stage outer_ = Stage::kOther;
  bool active_ = false;
};

}  // namespace handforge
