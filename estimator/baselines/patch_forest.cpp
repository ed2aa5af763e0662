#include "estimator/baselines/patch_forest.h"

#include <algorithm>
#include <chrono>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "estimator/forest/class_histogram_leaf.h"
#include "estimator/forest/concatenated_leaf.h"
#include "estimator/forest/quality_function.h"
#include "estimator/forest/reservoir.h"
#include "estimator/hand_centroid.h"
#include "estimator/model_file/binary_writer.h"
#include "estimator/model_file/forest_codec.h"
#include "estimator/model_file/model_file.h"
#include "estimator/training/segmented_hands.h"
#include "generator/sampling/random.h"

namespace handforge::estimator {

namespace {
constexpr uint32_t kPatchVersion = 1;
size_t patch_payload_size(int modes) { return kHandParts + offset_modes_payload_size(render::kJointCount, modes); }
}  // namespace

void PatchOptions::validate() const {
  forest.validate();
  leaf.validate();
  if (votes.max_votes < 1) throw Error("votes per joint " + std::to_string(votes.max_votes) + ", expected >= 1");
  if (!(votes.mean_shift.bandwidth_m > 0))
    throw Error("vote bandwidth " + std::to_string(votes.mean_shift.bandwidth_m) + " m, expected > 0");
  if (pixels_per_frame < 1) throw Error("pixels per frame " + std::to_string(pixels_per_frame) + ", expected >= 1");
  if (test_stride < 1 || test_stride > 16) throw Error("test stride " + std::to_string(test_stride) + ", expected 1..16");
}

PatchForest::PatchForest(Forest forest, PixelVoting voting, std::string training_json)
    : forest_(std::move(forest)), voting_(voting), training_json_(std::move(training_json)) {}

JointEstimate PatchForest::estimate(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera) const {
  const auto c = hand_centroid(depth_m, camera);
  if (!c) return {};
  JointVotes votes;
  voting_.for_each_leaf(forest_, depth_m, camera, [&](const Eigen::Vector3f& x, std::span<const float> payload) {
    voting_.for_each_vote(payload, kHandParts, x,
                          [&](int k, const Eigen::Vector3f& at, float weight) { votes.add(k, at, weight); });
  });
  return votes.resolve(voting_.votes, voting_.fallback(c->xyz_m));
}

cv::Mat1b PatchForest::classify(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera) const {
  return classify_parts(forest_, depth_m, camera, 0);
}

std::vector<uint8_t> PatchForest::encode() const {
  BinaryWriter w;
  w.u32(kPatchVersion);
  w.str(training_json_);
  voting_.write(w);
  write_forest(w, forest_);
  return std::move(w.bytes());
}

std::unique_ptr<PatchForest> PatchForest::decode(BinaryReader& r) {
  const uint32_t version = r.u32("patch version");
  if (version != kPatchVersion)
    r.fail("patch model version " + std::to_string(version) + ", this build reads " + std::to_string(kPatchVersion));
  std::string training = r.str("training record");
  const PixelVoting voting = PixelVoting::read(r);
  Forest forest = read_forest(r, patch_payload_size(voting.leaf.mean_shift.max_modes));
  r.expect_end();
  return std::make_unique<PatchForest>(std::move(forest), voting, std::move(training));
}

void PatchForest::save(const std::string& path) const { write_model_file(path, kind(), encode()); }

std::unique_ptr<PatchForest> train_patch(const TrainingFrames& frames, const PatchOptions& options,
                                         PatchSummary* summary) {
  options.validate();
  const auto start = std::chrono::steady_clock::now();
  const render::CameraIntrinsics& camera = frames.camera();

  struct Pixel {
    int u, v;
    float z;
    uint8_t part;
  };
  struct Kept {
    DepthCrop crop;
    std::vector<Pixel> pixels;
    HandCentroid centroid;
    std::array<Eigen::Vector3d, render::kJointCount> joints;
  };
  TrainingSet data;
  data.label_count = kHandParts;
  data.target_points = render::kJointCount;
  data.reserve(frames.size(), frames.size() * static_cast<size_t>(options.pixels_per_frame));
  JointOffsets mean;
  mean.fill(Eigen::Vector3d::Zero());
  size_t used = 0;
  stream_segmented_hands<Kept>(
      frames, options.forest.threads,
      [&](const LoadedFrame& f, const cv::Mat1f& hand, const HandCentroid& c) {
        // Pixels: a uniform sample (Algorithm R) of the frame's hand pixels, seeded by (seed, frame, copy).
        generator::Rng rng(f.seed(options.forest.seed, 5));
        Reservoir<Pixel> pick(options.pixels_per_frame, rng);
        for (int v = 0; v < hand.rows; ++v)
          for (int u = 0; u < hand.cols; ++u)
            if (hand(v, u) > 0) pick.add({u, v, hand(v, u), f.labels(v, u)});
        return Kept{DepthCrop::from_depth(hand), std::move(pick.items()), c, f.joints_xyz()};
      },
      [&](Kept&& s) {
        ++used;
        const uint32_t image = static_cast<uint32_t>(data.images.size());
        data.images.push_back(std::move(s.crop));
        for (int k = 0; k < render::kJointCount; ++k) {
          for (int d = 0; d < 3; ++d) data.image_points.push_back(static_cast<float>(s.joints[k][d]));
          mean[k] += s.joints[k] - s.centroid.xyz_m;
        }
        for (const Pixel& p : s.pixels) {
          data.samples.push_back({image, feature_point(p.u, p.v, p.z, camera)});
          data.labels.push_back(static_cast<uint16_t>(p.part - 1));
          const Eigen::Vector3d x = camera.unproject(p.u, p.v, p.z);
          for (int d = 0; d < 3; ++d) data.sample_xyz.push_back(static_cast<float>(x[d]));
        }
      });
  const double read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (used == 0) throw Error(frames.dir() + ": no frame has hand pixels (labels 1..16) to train from");
  for (auto& m : mean) m /= static_cast<double>(used);

  ForestSummary fs;
  ForestOptions fo = options.forest;
  if (fo.progress_label == "train") fo.progress_label = "train patch";
  const InformationGain parts;
  const CovarianceTrace offsets;
  const QualityFunction& quality =
      options.objective == PatchObjective::kParts ? static_cast<const QualityFunction&>(parts) : offsets;
  const ClassHistogramLeaf histogram;
  const OffsetModesLeaf votes(options.leaf);
  const ConcatenatedLeaf leaf({&histogram, &votes});
  Forest forest = train_forest(data, quality, leaf, fo, &fs);

  const nlohmann::json record = {{"data", frames.dir()},
                                 {"depth", depth_source_name(frames.depth_source())},
                                 {"frames", used},
                                 {"pixels_per_frame", options.pixels_per_frame},
                                 {"objective", options.objective == PatchObjective::kParts ? "parts" : "offsets"},
                                 {"seed", fo.seed},
                                 {"trees", fo.trees},
                                 {"max_depth", fo.tree.max_depth}};
  if (summary) {
    summary->forest = fs;
    summary->frames = used;
    summary->skipped = frames.size() - used;
    summary->read_seconds = read_seconds;
  }
  return std::make_unique<PatchForest>(std::move(forest), PixelVoting{mean, options.leaf, options.votes, options.test_stride},
                                       record.dump());
}

}  // namespace handforge::estimator
