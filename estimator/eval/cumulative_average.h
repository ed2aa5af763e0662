#pragma once
// Cumulative moving average of a per-frame error against time (thesis eq. 4.4):
//   D^t = (D + (t - 1) D^{t-1}) / t,
// the curve the thesis plots instead of the raw per-frame errors, which fluctuate too much to read.
// The curve is kept at a bounded number of points (every `stride`-th frame; the stride doubles
// whenever the points would exceed the capacity), so memory stays flat however long the sequence.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace handforge::estimator {

struct CurvePoint {
  uint64_t frame = 0;  // t, 1-based frame count
  double value = 0.0;  // D^t
};

class CumulativeAverage {
 public:
  // capacity: most points kept (>= 2); the final value is always available exactly.
  explicit CumulativeAverage(size_t capacity = 1024);

  // Adds the error D of frame t = count() + 1; returns D^t.
  double add(double error);
  uint64_t count() const { return count_; }
  double value() const { return value_; }  // D^t of the last frame (0 before the first)
  // Points at frames stride, 2 stride, ... plus the last frame; frames strictly increasing.
  std::vector<CurvePoint> curve() const;
  uint64_t stride() const { return stride_; }

 private:
  size_t capacity_;
  uint64_t stride_ = 1;
  uint64_t count_ = 0;
  double value_ = 0.0;
  std::vector<CurvePoint> points_;
};

}  // namespace handforge::estimator
