#include "estimator/eval/pose_error_accumulator.h"

#include <algorithm>
#include <limits>

#include "core/error.h"

namespace handforge::estimator {

PoseErrorAccumulator::PoseErrorAccumulator(std::vector<std::string> joint_names, int max_threshold_mm)
    : joint_names_(std::move(joint_names)),
      joint_sum_(joint_names_.size(), 0.0),
      joint_max_(joint_names_.size(), 0.0),
      within_max_(FractionWithin::integer_mm(max_threshold_mm)),
      within_mean_(FractionWithin::integer_mm(max_threshold_mm)) {
  if (joint_names_.empty()) throw Error("pose errors: empty joint set, expected at least one joint");
}

void PoseErrorAccumulator::add(const FrameError& e) {
  if (e.joint_mm.size() != joint_names_.size())
    throw Error("pose errors: frame " + std::to_string(frames_) + " has " +
                std::to_string(e.joint_mm.size()) + " joint errors, expected " +
                std::to_string(joint_names_.size()));
  within_max_.add(e.max_mm);  // validates the value before anything is counted
  within_mean_.add(e.mean_mm);
  if (scored() == 0 || e.max_mm > worst_max_) {
    worst_max_ = e.max_mm;
    worst_frame_ = frames_;
  }
  ++frames_;
  sum_mean_ += e.mean_mm;
  sum_max_ += e.max_mm;
  for (size_t j = 0; j < joint_sum_.size(); ++j) {
    joint_sum_[j] += e.joint_mm[j];
    joint_max_[j] = std::max(joint_max_[j], e.joint_mm[j]);
  }
  cma_mean_.add(e.mean_mm);
  cma_max_.add(e.max_mm);
}

void PoseErrorAccumulator::add_failure() {
  ++frames_;
  ++failures_;
  within_max_.add_failure();
  within_mean_.add_failure();
}

static double ratio(double sum, uint64_t n) {
  return n ? sum / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
}

double PoseErrorAccumulator::mean_error_mm() const { return ratio(sum_mean_, scored()); }
double PoseErrorAccumulator::mean_max_error_mm() const { return ratio(sum_max_, scored()); }
double PoseErrorAccumulator::worst_max_error_mm() const {
  return scored() ? worst_max_ : std::numeric_limits<double>::quiet_NaN();
}

std::vector<double> PoseErrorAccumulator::joint_mean_mm() const {
  std::vector<double> m(joint_sum_.size());
  for (size_t j = 0; j < m.size(); ++j) m[j] = ratio(joint_sum_[j], scored());
  return m;
}

}  // namespace handforge::estimator
