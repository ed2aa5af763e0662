#pragma once
// Latent Regression Forest (thesis Ch. 6, §6.5): a coarse-to-fine search for the hand's parts,
// guided by a latent tree model (LTM, latent_tree.h) of the hand topology.
//
// A latent regression tree (LRT, Fig. 6.8) has three node kinds, stored in one flat Tree:
//   split    (kSplit) — eq. 6.3: f_k(x) = I(x_k + u / I(x_0)) - I(x_k + v / I(x_0)), the probes
//                       around the current LTM vertex's position x_k, normalised by the centroid
//                       depth (never by x_k's, which would accumulate errors); chosen by eq. 6.4 on
//                       the 6-D offsets to the vertex's two children (lrf_objective.h);
//   division (kFork)  — the search splits into the two children of vertex k; the fork's payload is
//                       the two 3-D offsets (x_lc - x_k, x_rc - x_k), the mean-shift modes of the
//                       training offsets reaching it (the mode of its Hough space, §6.5.2);
//   leaf     (kLeaf)  — a part (an LTM leaf); its payload is the part's vertex id, its vote the
//                       position the division above it predicted (x_p(k) + (x_k - x_p(k))).
// Test time (Algorithm 7): the hand enters at its centroid x_0 (LTM root), every tree is descended,
// forking at each division; the T votes per part are clustered by mean shift and each part takes
// the mode closest to its "dependent vertex" (the observable vertex nearest in the geodesic
// distance matrix, resolved before it: dependency_order()).
//
// Training (Algorithm 6, lrf_trainer.cpp) grows each LRT stage by stage: the frames are split into
// as many disjoint random subsets as the LTM has stages; stage s trains on subsets 0..s; with the
// cascaded error regressor (§6.5.1) each stage's end is grown a few more split layers on subset
// s + 1 alone, whose positions come from the tree so far exactly as at test time, and its
// divisions store that subset's offsets.
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/shard.h"
#include "estimator/estimator.h"
#include "estimator/forest/forest.h"
#include "estimator/forest/split_search.h"
#include "estimator/lrf/latent_tree.h"
#include "estimator/model_file/binary_reader.h"
#include "estimator/training/training_frames.h"

namespace handforge::estimator {

enum class LrfTopology { kGeodesic, kEuclidean, kRandom };
// "geodesic" / "euclidean" / "random"; throws Error naming the value otherwise.
LrfTopology parse_lrf_topology(const std::string& name);
const char* lrf_topology_name(LrfTopology t);

// Where eq. 6.2's vertex distances are measured for CLNJ: at the parts themselves, or (thesis16)
// at the centres of the bones the thesis names its parts after (part_set.h phalanx_centres; the
// distances of Fig. 6.4-6.7 are between "P: proximal phalanx, I: intermediate phalanx, D: distal
// phalanx"). The forest regresses the parts either way; only the learnt tree differs.
enum class LrfTopologyPoints { kParts, kPhalanges };
// "parts" / "phalanges"; throws Error naming the value otherwise.
LrfTopologyPoints parse_lrf_topology_points(const std::string& name);
const char* lrf_topology_points_name(LrfTopologyPoints p);

struct LrfOptions {
  int trees = 16;                  // §6.6.1: "a reasonable choice ... is 16 trees"
  uint64_t seed = 0;
  int threads = 0;                 // 0 = all cores; the model does not depend on it
  bool progress = false;
  size_t frames_per_tree = 0;      // reservoir sample of the frames per tree (0 = all)
  ShardSpec shard;                 // grow only this shard's trees (forest_trainer.h)
  LrfTopology topology = LrfTopology::kGeodesic;
  uint64_t topology_seed = 1;      // random topology: its seed
  // nullopt: the bones' centres for thesis16, the parts themselves otherwise (topology_points_used()).
  std::optional<LrfTopologyPoints> topology_points;
  double merge_tolerance_m = 0.0;  // CLNJ: contract latent nodes closer than this to a neighbour
  std::string parts = "thesis16";  // part_set.h
  SplitSearchOptions search = default_search();
  double min_gain_m2 = 1e-4;       // §6.6: a stage stops splitting below (10 mm)^2 of eq. 6.4 gain
  int max_stage_depth = 12;        // split layers per stage at most
  int max_error_depth = 4;         // error-regressor layers per stage at most ("a few layers")
  int min_samples_leaf = 5;        // fewest frames on a side of a split
  int node_reservoir = 5000;       // frames a split search evaluates at most
  bool error_regressor = true;     // §6.5.1's cascaded error regressor
  // Algorithm 6's disjoint subsets (stage s learns from subsets 0..s); false: every stage learns
  // from all frames (no subset is left to validate, so no error regressor either).
  bool stage_subsets = true;
  // Not in the thesis: below each division into a part, a last stage of split layers on features
  // around the part's predicted position regresses its remaining offset; the leaf votes x + offset.
  bool refine_parts = false;
  float division_bandwidth_m = 0.02f;  // mean shift of the offsets at a division
  // Mean shift of the trees' votes per part: T = 16 votes are few, and a narrow kernel picks an
  // outlier as often as not (docs/reproduction/lrf.md: on held-out frames 30 mm gives 27.5 mm mean
  // error and 81.5 mm mean max error, 60 mm 26.2 / 72.0, 100 mm 26.4 / 67.4).
  float vote_bandwidth_m = 0.1f;
  void validate() const;               // throws Error naming the option
  LrfTopologyPoints topology_points_used() const;

  // §6.6: "we train each LRF by evaluating 2000 splitting candidates at each node".
  static SplitSearchOptions default_search() {
    SplitSearchOptions s;
    s.candidate_features = 200;
    s.candidate_thresholds = 10;
    s.offset_radius_m = 0.12;
    return s;
  }
};

class LatentRegressionForest final : public Estimator {
 public:
  LatentRegressionForest(std::string parts, LatentTree tree, Eigen::MatrixXd geodesic, Forest forest,
                         float vote_bandwidth_m, std::string training_json);
  std::string kind() const override { return "lrf"; }
  // depth_m: the segmented hand (every pixel > 0 is hand), H x W, m.
  JointEstimate estimate(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera) const override;
  // The parts' positions (observable vertices 1..P, m) before the 21-joint conversion; empty when
  // the frame has no hand pixel.
  std::vector<Eigen::Vector3d> search_parts(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera) const;

  const LatentTree& latent_tree() const { return tree_; }
  const Eigen::MatrixXd& geodesic_distances() const { return geodesic_; }
  const Forest& forest() const { return forest_; }
  const std::string& parts() const { return parts_; }
  const std::string& training_json() const { return training_json_; }
  // A copy that uses only the first `trees` trees (the error-vs-trees study, Fig. 6.12).
  std::unique_ptr<LatentRegressionForest> first_trees(int trees) const;

  std::vector<uint8_t> encode() const;
  static std::unique_ptr<LatentRegressionForest> decode(BinaryReader& r);
  void save(const std::string& path) const;

 private:
  std::string parts_;
  LatentTree tree_;
  Eigen::MatrixXd geodesic_;  // observable x observable, m (eq. 6.2)
  std::vector<std::pair<int, int>> order_;  // (part, dependent vertex)
  Forest forest_;
  float vote_bandwidth_m_;
  std::string training_json_;
};

struct LrfSummary {
  size_t frames = 0, skipped = 0;  // skipped: frames without hand pixels
  int threads = 0, stages = 0;
  Forest::Shape shape;
  double read_seconds = 0, train_seconds = 0;
};

// Frames are segmented with their label maps (hand parts 1..16) before training.
std::unique_ptr<LatentRegressionForest> train_lrf(const TrainingFrames& frames, const LrfOptions& options,
                                                  LrfSummary* summary = nullptr);

}  // namespace handforge::estimator
