#include "estimator/eval/pixel_accuracy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"

namespace handforge::estimator {

PixelAccuracy::PixelAccuracy(int classes) : classes_(classes) {
  if (classes < 1 || classes > 256)
    throw Error("pixel accuracy: " + std::to_string(classes) + " classes, expected 1..256");
  confusion_.assign(static_cast<size_t>(classes) * classes, 0);
}

void PixelAccuracy::add(const cv::Mat1b& truth, const cv::Mat1b& predicted, const cv::Mat1b& mask) {
  if (truth.size() != predicted.size() || (!mask.empty() && mask.size() != truth.size()))
    throw Error("pixel accuracy: label images of " + std::to_string(truth.cols) + "x" +
                std::to_string(truth.rows) + " and " + std::to_string(predicted.cols) + "x" +
                std::to_string(predicted.rows) + " pixels (mask " + std::to_string(mask.cols) + "x" +
                std::to_string(mask.rows) + "), expected equal sizes");
  for (int v = 0; v < truth.rows; ++v) {
    const uint8_t* t = truth[v];
    const uint8_t* p = predicted[v];
    const uint8_t* m = mask.empty() ? nullptr : mask[v];
    for (int u = 0; u < truth.cols; ++u) {
      if (m && !m[u]) continue;
      if (t[u] >= classes_ || p[u] >= classes_)
        throw Error("pixel accuracy: label " + std::to_string(std::max(t[u], p[u])) + " at pixel (" +
                    std::to_string(u) + ", " + std::to_string(v) + "), expected < " +
                    std::to_string(classes_));
      ++confusion_[static_cast<size_t>(t[u]) * classes_ + p[u]];
    }
  }
}

uint64_t PixelAccuracy::confusion(int truth, int predicted) const {
  if (truth < 0 || truth >= classes_ || predicted < 0 || predicted >= classes_)
    throw Error("pixel accuracy: class (" + std::to_string(truth) + ", " + std::to_string(predicted) +
                ") outside 0.." + std::to_string(classes_ - 1));
  return confusion_[static_cast<size_t>(truth) * classes_ + predicted];
}

uint64_t PixelAccuracy::truth_pixels(int label) const {
  uint64_t n = 0;
  for (int p = 0; p < classes_; ++p) n += confusion(label, p);
  return n;
}

uint64_t PixelAccuracy::correct_pixels(int label) const { return confusion(label, label); }

double PixelAccuracy::class_accuracy(int label) const {
  const uint64_t n = truth_pixels(label);
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(correct_pixels(label)) / static_cast<double>(n);
}

double PixelAccuracy::mean_class_accuracy() const {
  double sum = 0.0;
  int present = 0;
  for (int j = 0; j < classes_; ++j)
    if (truth_pixels(j) > 0) {
      sum += class_accuracy(j);
      ++present;
    }
  return present ? sum / present : std::numeric_limits<double>::quiet_NaN();
}

double PixelAccuracy::overall_accuracy() const {
  uint64_t total = 0, correct = 0;
  for (int j = 0; j < classes_; ++j) {
    total += truth_pixels(j);
    correct += correct_pixels(j);
  }
  return total ? static_cast<double>(correct) / static_cast<double>(total)
               : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace handforge::estimator
