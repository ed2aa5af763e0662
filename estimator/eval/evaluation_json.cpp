#include "estimator/eval/evaluation_json.h"

#include <cmath>

namespace handforge::estimator {
namespace {

// NaN (no scored frame) is not valid JSON: null instead.
nlohmann::ordered_json number(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); }

nlohmann::ordered_json curve(const FractionWithin& f) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  const auto fractions = f.fractions();
  for (size_t i = 0; i < fractions.size(); ++i) {
    const double t = f.thresholds_mm()[i];
    const std::string key = t == std::floor(t) ? std::to_string(static_cast<long long>(t)) : std::to_string(t);
    j[key] = fractions[i];
  }
  return j;
}

}  // namespace

nlohmann::ordered_json pose_errors_json(const PoseErrorAccumulator& e) {
  nlohmann::ordered_json joints = nlohmann::ordered_json::array();
  const auto mean = e.joint_mean_mm();
  for (size_t j = 0; j < e.joint_names().size(); ++j)
    joints.push_back({{"name", e.joint_names()[j]}, {"mean_error_mm", number(mean[j])},
                      {"max_error_mm", e.scored() ? number(e.joint_max_mm()[j]) : nlohmann::ordered_json()}});
  nlohmann::ordered_json j = {{"frames", e.frames()},
                              {"scored", e.scored()},
                              {"failures", e.failures()},
                              {"mean_error_mm", number(e.mean_error_mm())},
                              {"max_error_mm", number(e.mean_max_error_mm())},
                              {"worst_max_error_mm", number(e.worst_max_error_mm())},
                              {"worst_frame", e.scored() ? nlohmann::ordered_json(e.worst_frame()) : nlohmann::ordered_json()},
                              {"fraction_within", curve(e.within_max())},
                              {"fraction_within_mean_error", curve(e.within_mean())},
                              {"joints", joints}};
  return j;
}

nlohmann::ordered_json pixel_accuracy_json(const PixelAccuracy& a, const std::vector<std::string>& names) {
  nlohmann::ordered_json classes = nlohmann::ordered_json::array();
  for (int c = 0; c < a.classes(); ++c)
    classes.push_back({{"name", c < static_cast<int>(names.size()) ? names[c] : std::to_string(c)},
                       {"pixels", a.truth_pixels(c)},
                       {"accuracy", number(a.class_accuracy(c))}});
  return {{"mean_class_accuracy", number(a.mean_class_accuracy())},
          {"overall_accuracy", number(a.overall_accuracy())},
          {"classes", classes}};
}

}  // namespace handforge::estimator
