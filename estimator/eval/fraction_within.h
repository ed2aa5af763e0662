#pragma once
// Worst-case accuracy of Taylor et al. 2012 (thesis eq. 4.5): the fraction of frames whose error
// D_d lies within a threshold tau, for a range of thresholds (the curve of Fig. 6.10 / 7.x).
// "Within" is D_d <= tau, as in the public evaluation scripts of the ICVL / NYU / MSRA results
// (awesome-hand-pose-estimation evaluation/src/compute_error.py: `err <= th`); the thesis writes
// < tau, which differs only for errors exactly on a threshold. Streaming: one counter per
// threshold, memory independent of the frame count.
#include <cstdint>
#include <vector>

namespace handforge::estimator {

class FractionWithin {
 public:
  // thresholds_mm: increasing, >= 0. Throws Error otherwise.
  explicit FractionWithin(std::vector<double> thresholds_mm);
  // 0, 1, ..., max_mm (integer millimetres), the x axis of the thesis' and the public plots.
  static FractionWithin integer_mm(int max_mm);

  void add(double error_mm);  // one frame
  void add_failure();         // a frame without an estimate: within no threshold
  uint64_t frames() const { return frames_; }
  const std::vector<double>& thresholds_mm() const { return thresholds_; }
  // Fraction of frames (0..1) with error <= thresholds_mm()[i]; 0 for every i before any frame.
  std::vector<double> fractions() const;

 private:
  std::vector<double> thresholds_;
  std::vector<uint64_t> within_;
  uint64_t frames_ = 0;
};

}  // namespace handforge::estimator
