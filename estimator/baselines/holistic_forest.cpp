#include "estimator/baselines/holistic_forest.h"

#include <chrono>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "estimator/baselines/model_codec.h"
#include "estimator/hand_centroid.h"
#include "estimator/model_file/binary_writer.h"
#include "estimator/model_file/forest_codec.h"
#include "estimator/model_file/model_file.h"
#include "estimator/training/segmented_hands.h"

namespace handforge::estimator {

namespace {
constexpr uint32_t kHolisticVersion = 1;
}

void HolisticOptions::validate() const {
  forest.validate();
  leaf.validate();
  if (votes.max_votes < 1) throw Error("votes per joint " + std::to_string(votes.max_votes) + ", expected >= 1");
  if (!(votes.mean_shift.bandwidth_m > 0))
    throw Error("vote bandwidth " + std::to_string(votes.mean_shift.bandwidth_m) + " m, expected > 0");
}

HolisticForest::HolisticForest(Forest forest, JointOffsets mean_offsets, OffsetModesOptions leaf,
                               VoteAggregation votes, std::string training_json)
    : forest_(std::move(forest)), mean_offsets_(mean_offsets), leaf_(leaf), votes_(votes),
      training_json_(std::move(training_json)) {}

JointEstimate HolisticForest::estimate(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera) const {
  const auto c = hand_centroid(depth_m, camera);
  if (!c) return {};
  const DepthMatView image(depth_m);
  const FeaturePoint point = feature_point(c->u, c->v, c->xyz_m.z(), camera);  // eq. 6.3
  const Eigen::Vector3f x0 = c->xyz_m.cast<float>();
  const int modes = leaf_.mean_shift.max_modes;
  JointVotes votes;
  for (const Tree& tree : forest_.trees) {
    const OffsetModesView leaf(tree.payload(tree.leaf(image, point).payload), render::kJointCount, modes);
    for (int k = 0; k < render::kJointCount; ++k)
      for (int m = 0; m < modes; ++m) {
        const float* v = leaf.mode(k, m);
        votes.add(k, x0 + Eigen::Vector3f(v[0], v[1], v[2]), v[3]);
      }
  }
  JointOffsets fallback;
  for (int k = 0; k < render::kJointCount; ++k) fallback[k] = c->xyz_m + mean_offsets_[k];
  return votes.resolve(votes_, fallback);
}

std::vector<uint8_t> HolisticForest::encode() const {
  BinaryWriter w;
  w.u32(kHolisticVersion);
  w.str(training_json_);
  write_joint_offsets(w, mean_offsets_);
  write_offset_modes_options(w, leaf_);
  write_vote_aggregation(w, votes_);
  write_forest(w, forest_);
  return std::move(w.bytes());
}

std::unique_ptr<HolisticForest> HolisticForest::decode(BinaryReader& r) {
  const uint32_t version = r.u32("holistic version");
  if (version != kHolisticVersion)
    r.fail("holistic model version " + std::to_string(version) + ", this build reads " +
           std::to_string(kHolisticVersion));
  std::string training = r.str("training record");
  const JointOffsets mean = read_joint_offsets(r);
  const OffsetModesOptions leaf = read_offset_modes_options(r);
  const VoteAggregation votes = read_vote_aggregation(r);
  Forest forest = read_forest(r, offset_modes_payload_size(render::kJointCount, leaf.mean_shift.max_modes));
  r.expect_end();
  return std::make_unique<HolisticForest>(std::move(forest), mean, leaf, votes, std::move(training));
}

void HolisticForest::save(const std::string& path) const { write_model_file(path, kind(), encode()); }

std::unique_ptr<HolisticForest> train_holistic(const TrainingFrames& frames, const HolisticOptions& options,
                                               HolisticSummary* summary) {
  options.validate();
  const auto start = std::chrono::steady_clock::now();
  const render::CameraIntrinsics& camera = frames.camera();

  // One sample per image at the centroid (§6.3.1); targets: the 21 joints, offsets from x0.
  struct Kept {
    DepthCrop crop;
    HandCentroid centroid;
    std::array<Eigen::Vector3d, render::kJointCount> joints;
  };
  TrainingSet data;
  data.target_points = render::kJointCount;
  data.reserve(frames.size(), frames.size());
  JointOffsets mean;
  mean.fill(Eigen::Vector3d::Zero());
  stream_segmented_hands<Kept>(
      frames, options.forest.threads,
      [](const LoadedFrame& f, const cv::Mat1f& hand, const HandCentroid& c) {
        return Kept{DepthCrop::from_depth(hand), c, f.joints_xyz()};
      },
      [&](Kept&& s) {
        const uint32_t image = static_cast<uint32_t>(data.images.size());
        data.images.push_back(std::move(s.crop));
        data.samples.push_back({image, feature_point(s.centroid.u, s.centroid.v, s.centroid.xyz_m.z(), camera)});
        for (int k = 0; k < render::kJointCount; ++k) {
          for (int d = 0; d < 3; ++d) data.image_points.push_back(static_cast<float>(s.joints[k][d]));
          mean[k] += s.joints[k] - s.centroid.xyz_m;
        }
        for (int d = 0; d < 3; ++d) data.sample_xyz.push_back(static_cast<float>(s.centroid.xyz_m[d]));
      });
  const double read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (data.samples.empty()) throw Error(frames.dir() + ": no frame has hand pixels (labels 1..16) to train from");
  for (auto& m : mean) m /= static_cast<double>(data.samples.size());

  ForestSummary fs;
  ForestOptions fo = options.forest;
  if (fo.progress_label == "train") fo.progress_label = "train holistic";
  const CovarianceTrace quality;
  const OffsetModesLeaf leaf(options.leaf);
  Forest forest = train_forest(data, quality, leaf, fo, &fs);

  const nlohmann::json record = {{"data", frames.dir()},
                                 {"depth", depth_source_name(frames.depth_source())},
                                 {"frames", data.samples.size()},
                                 {"seed", fo.seed},
                                 {"trees", fo.trees},
                                 {"max_depth", fo.tree.max_depth}};  // no times: bytes depend on the seed only
  if (summary) {
    summary->forest = fs;
    summary->frames = data.samples.size();
    summary->skipped = frames.size() - data.samples.size();
    summary->read_seconds = read_seconds;
  }
  return std::make_unique<HolisticForest>(std::move(forest), mean, options.leaf, options.votes, record.dump());
}

}  // namespace handforge::estimator
