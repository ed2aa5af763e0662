#pragma once
// Average per-class pixel accuracy of Shotton et al. 2011 (thesis eq. 4.1), for estimators with a
// per-pixel classification step (patch-based parts, segmentation):
//   D_cla = 1/|O| sum_{j in O} 1/N_j sum_{i=1..N_j} 1(p_i^j = p̂_i^j)
// O = the classes present in the ground truth, N_j = ground-truth pixels of class j. (The thesis
// prints the indicator as "!=", which would make it the per-class error; it names and uses the
// metric as an accuracy, so this is 1 - that error.) Averaging per class keeps small parts such
// as finger tips from being drowned by the palm. Streaming: a confusion matrix of counts.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace handforge::estimator {

class PixelAccuracy {
 public:
  // classes: label values 0..classes-1 are counted; others are an error.
  explicit PixelAccuracy(int classes);

  // truth, predicted: H x W labels of one frame. mask (optional, H x W): only pixels with
  // mask != 0 are counted (e.g. the foreground); empty = every pixel. Throws Error on a size
  // mismatch or a label >= classes.
  void add(const cv::Mat1b& truth, const cv::Mat1b& predicted, const cv::Mat1b& mask = {});

  int classes() const { return classes_; }
  uint64_t truth_pixels(int label) const;        // N_j
  uint64_t correct_pixels(int label) const;      // pixels of class j predicted as j
  uint64_t confusion(int truth, int predicted) const;
  // Per-class accuracy correct_j / N_j; NaN for a class without ground-truth pixels.
  double class_accuracy(int label) const;
  // eq. 4.1 over the classes with N_j > 0; NaN when no pixel was counted.
  double mean_class_accuracy() const;
  // Plain fraction of counted pixels classified correctly (dominated by large classes).
  double overall_accuracy() const;

 private:
  int classes_;
  std::vector<uint64_t> confusion_;  // classes x classes, row = truth
};

}  // namespace handforge::estimator
