#pragma once
// The §4.3 set accuracy of a sequence of frames, accumulated one frame at a time (memory flat in
// the number of frames): per-joint mean and largest error, D_avg (eq. 4.2) and D_max (eq. 4.3)
// averaged over the frames, their cumulative moving averages (eq. 4.4) and the fraction of frames
// within 0..max_threshold mm (eq. 4.5) for both. Frames without an estimate ("failures": the
// estimator found no hand) are counted apart: they enter the fractions as within no threshold and
// are left out of the averages, which are over the frames that have an estimate.
#include <cstdint>
#include <string>
#include <vector>

#include "estimator/eval/cumulative_average.h"
#include "estimator/eval/fraction_within.h"
#include "estimator/eval/joint_error.h"

namespace handforge::estimator {

class PoseErrorAccumulator {
 public:
  // joint_names: the joint set scored (its size is the joint count of every frame);
  // max_threshold_mm: the fraction-within curve is at 0, 1, ..., max_threshold_mm mm.
  explicit PoseErrorAccumulator(std::vector<std::string> joint_names, int max_threshold_mm = 80);

  // Frames must be added in sequence order (the CMA is a function of time).
  void add(const FrameError& error);  // throws Error when error.joint_mm has the wrong size
  void add_failure();

  const std::vector<std::string>& joint_names() const { return joint_names_; }
  uint64_t frames() const { return frames_; }      // all frames, failures included
  uint64_t failures() const { return failures_; }
  uint64_t scored() const { return frames_ - failures_; }

  double mean_error_mm() const;        // mean over scored frames of D_avg (= mean over all joints)
  double mean_max_error_mm() const;    // mean over scored frames of D_max
  double worst_max_error_mm() const;   // largest D_max of any frame
  uint64_t worst_frame() const { return worst_frame_; }  // 0-based index of that frame
  std::vector<double> joint_mean_mm() const;              // per joint, mean over scored frames
  const std::vector<double>& joint_max_mm() const { return joint_max_; }

  const CumulativeAverage& cma_mean() const { return cma_mean_; }  // of D_avg
  const CumulativeAverage& cma_max() const { return cma_max_; }    // of D_max
  const FractionWithin& within_max() const { return within_max_; }
  const FractionWithin& within_mean() const { return within_mean_; }

 private:
  std::vector<std::string> joint_names_;
  uint64_t frames_ = 0, failures_ = 0, worst_frame_ = 0;
  double sum_mean_ = 0.0, sum_max_ = 0.0, worst_max_ = 0.0;
  std::vector<double> joint_sum_, joint_max_;
  CumulativeAverage cma_mean_, cma_max_;
  FractionWithin within_max_, within_mean_;
};

}  // namespace handforge::estimator
