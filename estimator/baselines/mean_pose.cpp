#include "estimator/baselines/mean_pose.h"

#include <chrono>
#include <cmath>
#include <optional>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "estimator/baselines/model_codec.h"
#include "estimator/hand_centroid.h"
#include "estimator/model_file/binary_writer.h"
#include "estimator/model_file/model_file.h"
#include "estimator/training/label_segmentation.h"

namespace handforge::estimator {

namespace {
constexpr uint32_t kMeanPoseVersion = 1;
}

JointEstimate MeanPoseEstimator::estimate(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera) const {
  JointEstimate e;
  const auto c = hand_centroid(depth_m, camera);
  if (!c) return e;
  e.found = true;
  for (int k = 0; k < render::kJointCount; ++k) {
    e.xyz_m[k] = c->xyz_m + offsets_[k];
    e.confidence[k] = 0.0;  // a constant guess carries no evidence
  }
  return e;
}

std::vector<uint8_t> MeanPoseEstimator::encode() const {
  BinaryWriter w;
  w.u32(kMeanPoseVersion);
  w.str(training_json_);
  write_joint_offsets(w, offsets_);
  return std::move(w.bytes());
}

std::unique_ptr<MeanPoseEstimator> MeanPoseEstimator::decode(BinaryReader& r) {
  const uint32_t version = r.u32("mean-pose version");
  if (version != kMeanPoseVersion)
    r.fail("mean-pose model version " + std::to_string(version) + ", this build reads " +
           std::to_string(kMeanPoseVersion));
  std::string training = r.str("training record");
  const JointOffsets o = read_joint_offsets(r);
  r.expect_end();
  return std::make_unique<MeanPoseEstimator>(o, std::move(training));
}

void MeanPoseEstimator::save(const std::string& path) const { write_model_file(path, kind(), encode()); }

std::unique_ptr<MeanPoseEstimator> train_mean_pose(const TrainingFrames& frames, MeanPoseSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::optional<JointOffsets>> per_frame(frames.size());
  frames.for_each([&](size_t i, const LoadedFrame& f) {
    const auto c = hand_centroid(segment_by_labels(f.depth_m, f.labels), frames.camera());
    if (!c) return;
    JointOffsets o;
    for (int k = 0; k < render::kJointCount; ++k) o[k] = f.joints_xyz()[k] - c->xyz_m;
    per_frame[i] = o;
  });
  JointOffsets mean;
  mean.fill(Eigen::Vector3d::Zero());
  size_t used = 0;
  for (const auto& o : per_frame)  // frame order: a deterministic sum
    if (o) {
      for (int k = 0; k < render::kJointCount; ++k) mean[k] += (*o)[k];
      ++used;
    }
  if (used == 0) throw Error(frames.dir() + ": no frame has hand pixels (labels 1..16) to train from");
  for (auto& m : mean) m /= static_cast<double>(used);
  const nlohmann::json j = {{"data", frames.dir()}, {"depth", depth_source_name(frames.depth_source())}, {"frames", used}};
  if (summary) {
    summary->frames = used;
    summary->skipped = per_frame.size() - used;
    summary->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return std::make_unique<MeanPoseEstimator>(mean, j.dump());
}

}  // namespace handforge::estimator
