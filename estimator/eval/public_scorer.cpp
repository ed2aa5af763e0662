#include "estimator/eval/public_scorer.h"

#include <chrono>

#include "core/error.h"
#include "estimator/eval/uvd_file_reader.h"
#include "render/hand/joint_sets.h"

namespace handforge::estimator {
namespace {

std::vector<std::string> joint_names_of(const PublicFormat& format) {
  std::vector<std::string> names;
  for (const auto& j : render::joint_set(format.joint_set).joints) names.emplace_back(j.name);
  return names;
}

}  // namespace

void PublicScoreOptions::validate() const {
  public_format(format);
  if (max_threshold_mm < 0 || max_threshold_mm > 10000)
    throw Error("max_threshold_mm " + std::to_string(max_threshold_mm) + ", expected 0..10000");
}

PublicScore score_public_files(const std::string& truth_path, const std::string& prediction_path,
                               const PublicScoreOptions& options) {
  options.validate();
  const auto start = std::chrono::steady_clock::now();
  const PublicFormat& format = public_format(options.format);
  PublicScore score{format, truth_path, prediction_path,
                    PoseErrorAccumulator(joint_names_of(format), options.max_threshold_mm)};
  UvdFileReader truth(truth_path, format.joints), pred(prediction_path, format.joints);
  UvdLine t, p;
  std::vector<Eigen::Vector3d> t_xyz(format.joints), p_xyz(format.joints);
  for (;;) {
    const bool has_t = truth.next(t);
    const bool has_p = pred.next(p);
    if (!has_t && !has_p) break;
    if (has_t != has_p) {
      const UvdFileReader& longer = has_t ? truth : pred;
      const UvdFileReader& shorter = has_t ? pred : truth;
      throw Error(longer.path() + ":" + std::to_string(longer.line()) + ": frame " +
                  std::to_string(longer.frames()) + " has no line in " + shorter.path() + " (" +
                  std::to_string(shorter.frames()) + " frames): expected the same number of frames");
    }
    if (t.name && p.name && *t.name != *p.name)
      throw Error(prediction_path + ":" + std::to_string(pred.line()) + ": frame '" + *p.name +
                  "', but " + truth_path + ":" + std::to_string(truth.line()) + " is '" + *t.name +
                  "': expected the frames in the same order");
    for (int j = 0; j < format.joints; ++j) {
      t_xyz[j] = public_uvd_to_xyz_mm(format, t.uvd[j]);
      p_xyz[j] = public_uvd_to_xyz_mm(format, p.uvd[j]);
    }
    score.errors.add(frame_error(p_xyz, t_xyz, 1.0));
  }
  if (score.errors.frames() == 0) throw Error(truth_path + ": no frames, expected at least one line");
  score.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return score;
}

}  // namespace handforge::estimator
