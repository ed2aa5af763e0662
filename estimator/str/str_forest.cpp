#include "estimator/str/str_forest.h"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "estimator/baselines/patch_forest.h"
#include "estimator/hand_centroid.h"
#include "estimator/model_file/binary_writer.h"
#include "estimator/model_file/forest_codec.h"
#include "estimator/model_file/model_file.h"
#include "estimator/str/viewpoint.h"
#include "generator/posedb/pose_database_file.h"

namespace handforge::estimator {

namespace {
constexpr uint32_t kStrVersion = 1;
}  // namespace

StrForestOptions StrOptions::default_forest() {
  StrForestOptions o;
  o.forest = PatchOptions::default_forest();  // the patch forest's trees: 3, depth 20, 100 x 10 candidates
  o.leaf = PatchOptions::default_leaf();
  return o;
}

VoteAggregation StrOptions::default_votes() { return PatchOptions::default_votes(); }

void StrOptions::validate() const {
  forest.validate();
  data.validate();
  if (votes.max_votes < 1) throw Error("votes per joint " + std::to_string(votes.max_votes) + ", expected >= 1");
  if (!(votes.mean_shift.bandwidth_m > 0))
    throw Error("vote bandwidth " + std::to_string(votes.mean_shift.bandwidth_m) + " m, expected > 0");
  if (test_stride < 1 || test_stride > 16) throw Error("test stride " + std::to_string(test_stride) + ", expected 1..16");
  refinement.validate();
}

int StrVotes::viewpoint() const {
  return static_cast<int>(std::max_element(viewpoints.begin(), viewpoints.end()) - viewpoints.begin());
}

StrForest::StrForest(Forest forest, PixelVoting voting, std::optional<KinematicModel> refinement,
                     std::string training_json)
    : forest_(std::move(forest)), voting_(voting), refinement_(std::move(refinement)),
      training_json_(std::move(training_json)) {}

StrVotes StrForest::votes(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera) const {
  StrVotes out;
  out.viewpoints.assign(kViewpoints, 0.0);
  voting_.for_each_leaf(forest_, depth_m, camera, [&](const Eigen::Vector3f& x, std::span<const float> payload) {
    if (refinement_)  // only the refinement reads the viewpoint (its GMMs are per viewpoint)
      for (int a = 0; a < kViewpoints; ++a) out.viewpoints[a] += payload[a];
    voting_.for_each_vote(payload, StrLeafLayout::votes_offset(), x,
                          [&](int k, const Eigen::Vector3f& at, float weight) { out.joints[k].push_back({at, weight}); });
  });
  return out;
}

JointEstimate StrForest::estimate(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera) const {
  const auto c = hand_centroid(depth_m, camera);
  if (!c) return {};
  StrVotes v = votes(depth_m, camera);
  const JointOffsets fallback = voting_.fallback(c->xyz_m);
  if (!refinement_) {
    JointVotes j;
    for (int k = 0; k < render::kJointCount; ++k)
      for (const WeightedPoint& p : v.joints[k]) j.add(k, p.xyz, p.weight);
    return j.resolve(voting_.votes, fallback);
  }
  std::array<VoteMixture, render::kJointCount> mixtures;
  for (int k = 0; k < render::kJointCount; ++k) {
    auto& votes = v.joints[k];
    if (static_cast<int>(votes.size()) > voting_.votes.max_votes) {  // the heaviest, as JointVotes keeps
      std::nth_element(votes.begin(), votes.begin() + voting_.votes.max_votes, votes.end(),
                       [](const WeightedPoint& a, const WeightedPoint& b) { return a.weight > b.weight; });
      votes.resize(voting_.votes.max_votes);
    }
    mixtures[k] = fit_vote_mixture(votes, voting_.votes.mean_shift);
  }
  return refinement_->refine(v.viewpoint(), mixtures, fallback);
}

void StrForest::set_refinement(std::optional<KinematicModel> refinement, const std::string& posedb) {
  nlohmann::json record = nlohmann::json::parse(training_json_, nullptr, false);
  if (!record.is_object()) throw Error("str model: its training record is not a JSON object, expected the one train writes");
  record["posedb"] = posedb;
  training_json_ = record.dump();
  refinement_ = std::move(refinement);
}

cv::Mat1b StrForest::classify(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera) const {
  return classify_parts(forest_, depth_m, camera, StrLeafLayout::part_offset());
}

std::vector<uint8_t> StrForest::encode() const {
  BinaryWriter w;
  w.u32(kStrVersion);
  w.str(training_json_);
  voting_.write(w);
  w.u8(refinement_ ? 1 : 0);
  if (refinement_) refinement_->write(w);
  write_forest(w, forest_);
  return std::move(w.bytes());
}

std::unique_ptr<StrForest> StrForest::decode(BinaryReader& r) {
  const uint32_t version = r.u32("str version");
  if (version != kStrVersion)
    r.fail("str model version " + std::to_string(version) + ", this build reads " + std::to_string(kStrVersion));
  std::string training = r.str("training record");
  const PixelVoting voting = PixelVoting::read(r);
  std::optional<KinematicModel> refinement;
  if (r.in_range(r.u8("refinement flag"), 0, 1, "refinement flag")) refinement = KinematicModel::read(r);
  Forest forest = read_forest(r, StrLeafLayout::size(voting.leaf.mean_shift.max_modes));
  r.expect_end();
  return std::make_unique<StrForest>(std::move(forest), voting, std::move(refinement), std::move(training));
}

void StrForest::save(const std::string& path) const { write_model_file(path, kind(), encode()); }

namespace {

// Fallback offsets from the hand centre: the mean offset of the labelled patches' votes.
JointOffsets mean_vote_offsets(const StrTrainingSet& d) {
  JointOffsets mean;
  mean.fill(Eigen::Vector3d::Zero());
  std::vector<float> t(d.set.target_dims());
  double n = 0;
  for (uint32_t s = 0; s < d.set.samples.size(); ++s) {
    if (!d.labelled(s)) continue;
    d.set.target(s, t.data());
    for (int k = 0; k < render::kJointCount; ++k) mean[k] += Eigen::Vector3d(t[3 * k], t[3 * k + 1], t[3 * k + 2]);
    ++n;
  }
  if (n > 0)
    for (auto& m : mean) m /= n;
  return mean;
}

}  // namespace

std::unique_ptr<StrForest> train_str(const std::string& synthetic_dir, const std::string& real_dir,
                                     const std::string& pairs_dir, const StrOptions& o, StrSummary* summary) {
  o.validate();
  std::optional<generator::PoseDatabase> database;
  if (!o.posedb.empty()) database = generator::read_pose_database(o.posedb);  // read first: a bad file fails at once
  StrDataOptions data_options = o.data;
  data_options.seed = o.forest.forest.seed;
  data_options.threads = o.forest.forest.threads;
  const StrData data = read_str_data(synthetic_dir, real_dir, pairs_dir, data_options);
  StrForestOptions fo = o.forest;
  if (fo.forest.progress_label == "train") fo.forest.progress_label = "train str";
  StrSummary s;
  Forest forest = train_str_forest(data.data, fo, &s.forest, &s.tasks);
  std::optional<KinematicModel> refinement;
  if (database) refinement = KinematicModel::fit(*database, o.refinement);
  const nlohmann::json record = {{"synthetic", synthetic_dir},
                                 {"real", real_dir},
                                 {"pairs", pairs_dir},
                                 {"depth", depth_source_name(o.data.synthetic_depth)},
                                 {"synthetic_frames", data.summary.synthetic_frames},
                                 {"paired_frames", data.summary.pairs},
                                 {"unlabelled_frames", data.summary.unlabelled_frames},
                                 {"pixels_per_frame", o.data.pixels_per_frame},
                                 {"tss_probability", o.forest.quality.tss_probability},
                                 {"t_alpha", o.forest.quality.t_alpha},
                                 {"t_beta", o.forest.quality.t_beta},
                                 {"omega", o.forest.quality.omega},
                                 {"unsupervised", o.forest.quality.unsupervised},
                                 {"labelled_share_votes", o.forest.labelled_share_votes},
                                 {"real_weight", o.data.real_weight},
                                 {"posedb", o.posedb},
                                 {"seed", fo.forest.seed},
                                 {"trees", fo.forest.trees},
                                 {"max_depth", fo.forest.tree.max_depth}};
  s.data = data.summary;
  s.refinement = refinement.has_value();
  s.pose_database = database ? database->size() : 0;
  if (summary) *summary = s;
  return std::make_unique<StrForest>(std::move(forest),
                                     PixelVoting{mean_vote_offsets(data.data), o.forest.leaf, o.votes, o.test_stride},
                                     std::move(refinement), record.dump());
}

}  // namespace handforge::estimator
