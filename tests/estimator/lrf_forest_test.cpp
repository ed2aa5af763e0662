// Latent Regression Forest (thesis Ch. 6) on the tiny generated corpus: beats the mean pose on
// held-out frames, every tree follows its LTM, save -> load predicts bit-identically, the bytes do
// not depend on the thread count, the error regressor changes the model, and corrupt models are
// refused.
#include <gtest/gtest.h>

#include "core/error.h"
#include "estimator/baselines/mean_pose.h"
#include "estimator/lrf/latent_regression_forest.h"
#include "estimator/lrf/part_set.h"
#include "estimator/model_file/binary_reader.h"
#include "estimator/registry/load_estimator.h"
#include "estimator/training/heldout_error.h"
#include "estimator/training/label_segmentation.h"
#include "tests/estimator/corpus_fixture.h"

namespace handforge::estimator {
namespace {

LrfOptions small_lrf() {
  LrfOptions o;
  o.trees = 8;
  o.search.candidate_features = 60;
  o.min_samples_leaf = 3;
  o.seed = 4;
  return o;
}

TEST(LatentRegressionForest, BeatsTheMeanPoseOnHeldOutFrames) {
  const TrainingFrames train = testing::corpus_frames(true), test = testing::corpus_frames(false);
  const auto forest = train_lrf(train, small_lrf());
  const auto mean = train_mean_pose(train);
  const HeldoutError f = heldout_error(*forest, test), m = heldout_error(*mean, test);
  ASSERT_EQ(f.frames, testing::kCorpusTest);
  EXPECT_LT(f.mean_mm, 0.9 * m.mean_mm) << "lrf " << brief(f) << " vs mean pose " << brief(m);
  // One division per internal LTM vertex and one leaf per part, on every path of every tree.
  const LatentTree& ltm = forest->latent_tree();
  EXPECT_EQ(ltm.parts(), 16);
  for (const Tree& t : forest->forest().trees) {
    const Tree::Shape s = t.shape();
    EXPECT_GE(s.forks, static_cast<uint32_t>(ltm.parts() - 1));
    EXPECT_GE(s.leaves, static_cast<uint32_t>(ltm.parts()));
  }
}

TEST(LatentRegressionForest, SaveLoadPredictsIdentically) {
  const TrainingFrames train = testing::corpus_frames(true), test = testing::corpus_frames(false);
  const auto forest = train_lrf(train, small_lrf());
  handforge::testing::TempDir tmp;
  forest->save(tmp / "l.model");
  const auto loaded = load_estimator(tmp / "l.model");
  ASSERT_EQ(loaded->kind(), "lrf");
  int compared = 0;
  test.for_each([&](size_t, const LoadedFrame& f) {
    const cv::Mat1f hand = segment_by_labels(f.depth_m, f.labels);
    const JointEstimate a = forest->estimate(hand, test.camera()), b = loaded->estimate(hand, test.camera());
    ASSERT_EQ(a.found, b.found);
    for (int k = 0; k < render::kJointCount; ++k) ASSERT_EQ(a.xyz_m[k], b.xyz_m[k]);
    const auto parts = forest->search_parts(hand, test.camera());
    ASSERT_EQ(parts.size(), 16u);
    for (const Eigen::Vector3d& x : parts) ASSERT_GT(x.z(), 0.1);  // in front of the camera
    ++compared;
  });
  EXPECT_EQ(compared, static_cast<int>(testing::kCorpusTest));
}

TEST(LatentRegressionForest, ModelBytesDoNotDependOnThreadsAndTheOptionsMatter) {
  const TrainingFrames train = testing::corpus_frames(true);
  LrfOptions o = small_lrf();
  o.trees = 3;
  o.threads = 1;
  const auto one = train_lrf(train, o)->encode();
  o.threads = 2;
  const auto two = train_lrf(train, o)->encode();
  EXPECT_TRUE(one == two) << "model bytes differ between 1 and 2 threads";
  o.error_regressor = false;
  EXPECT_FALSE(train_lrf(train, o)->encode() == two);
  o.error_regressor = true;
  o.stage_subsets = false;
  EXPECT_FALSE(train_lrf(train, o)->encode() == two);
  o.stage_subsets = true;
  // Refined parts: split nodes below the parts and 4-float leaves, which the decoder accepts.
  o.refine_parts = true;
  const auto refined = train_lrf(train, o)->encode();
  EXPECT_FALSE(refined == two);
  BinaryReader r(refined, "refined.model");
  EXPECT_TRUE(LatentRegressionForest::decode(r)->encode() == refined);
  o.refine_parts = false;
  o.topology = LrfTopology::kRandom;
  const auto random = train_lrf(train, o);
  EXPECT_FALSE(random->latent_tree() == train_lrf(train, small_lrf())->latent_tree());
}

TEST(LatentRegressionForest, DecodeRefusesATreeThatDoesNotFollowItsLtm) {
  const TrainingFrames train = testing::corpus_frames(true);
  LrfOptions o = small_lrf();
  o.trees = 1;
  const auto forest = train_lrf(train, o);
  // Turn the first division into a leaf naming a part: the tree no longer matches the LTM.
  Forest broken = forest->forest();
  for (TreeNode& n : broken.trees[0].nodes)
    if (n.kind == NodeKind::kFork) {
      n.kind = NodeKind::kLeaf;
      break;
    }
  const LatentRegressionForest bad(forest->parts(), forest->latent_tree(), forest->geodesic_distances(), broken, 0.03f, "{}");
  const std::vector<uint8_t> bytes = bad.encode();
  BinaryReader r(bytes, "bad.model");
  try {
    LatentRegressionForest::decode(r);
    FAIL() << "decoded a tree that does not follow its LTM";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.model tree 0"), std::string::npos) << e.what();
  }
  // Truncation anywhere is refused with the reason.
  for (size_t cut : {size_t{3}, bytes.size() / 2, bytes.size() - 1}) {
    const std::vector<uint8_t> part(bytes.begin(), bytes.begin() + static_cast<long>(cut));
    BinaryReader t(part, "cut.model");
    EXPECT_THROW(LatentRegressionForest::decode(t), Error) << cut;
  }
}

TEST(LatentRegressionForest, CliTrainsWritesTheTreePictureAndRefusesBadOptions) {
  const std::string data = testing::tiny_corpus();
  handforge::testing::TempDir tmp;
  const auto r = handforge::testing::run_cli("train --method lrf --data " + data +
                                             " --frames 100 --trees 2 --features 40 --topology euclidean --out " + (tmp / "e.model"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("trained latent regression forest: 2 trees"), std::string::npos) << r.out;
  EXPECT_GT(handforge::testing::slurp(tmp / "e.model.ltm.png").size(), 1000u);
  handforge::testing::expect_error(
      handforge::testing::run_cli("train --kind lrf --data " + data + " --topology-seed 3 --out " + (tmp / "x.model")),
      "--topology-seed applies to --topology random only");
  EXPECT_FALSE(std::filesystem::exists(tmp / "x.model"));
  handforge::testing::expect_error(
      handforge::testing::run_cli("train --kind lrf --data " + data + " --parts canonical21 --topology-points phalanges --out " +
                                  (tmp / "x.model")),
      "topology points phalanges: defined for the thesis16 parts");
  EXPECT_FALSE(std::filesystem::exists(tmp / "x.model"));
}

}  // namespace
}  // namespace handforge::estimator

namespace handforge::estimator {
namespace {

// Fingers (thesis16: vertex 2 + 3 f .. 4 + 3 f) whose three parts are exactly the parts below one
// latent vertex (thesis Fig. 6.7b).
int fingers_grouped(const LatentTree& t) {
  int grouped = 0;
  for (int f = 0; f < 5; ++f)
    for (int v = t.observable; v < t.vertex_count(); ++v)
      if (t.parts_below(v) == std::vector<int>{2 + 3 * f, 3 + 3 * f, 4 + 3 * f}) ++grouped;
  return grouped;
}

TEST(LatentRegressionForest, GeodesicTopologyGroupsFingersBetterThanEuclidean) {
  const TrainingFrames train = testing::corpus_frames(true);
  LrfOptions o = small_lrf();
  o.trees = 1;
  // Distances between the bones' centres (the parts Fig. 6.4-6.7 name, the default): every finger
  // under its own latent vertex, as Fig. 6.7b.
  ASSERT_EQ(o.topology_points_used(), LrfTopologyPoints::kPhalanges);
  const int phalanges = fingers_grouped(train_lrf(train, o)->latent_tree());
  o.topology_points = LrfTopologyPoints::kParts;
  const int joints = fingers_grouped(train_lrf(train, o)->latent_tree());
  o.topology = LrfTopology::kEuclidean;
  o.topology_points = LrfTopologyPoints::kPhalanges;
  const int euclidean = fingers_grouped(train_lrf(train, o)->latent_tree());
  EXPECT_EQ(phalanges, 5) << "at the joints " << joints << ", euclidean " << euclidean;
  EXPECT_GE(joints, 3);
  EXPECT_GT(phalanges, euclidean);
}

TEST(LatentRegressionForest, PhalanxCentresAreTheBonesMidpoints) {
  CanonicalXyz j;
  for (int k = 0; k < render::kJointCount; ++k) j[k] = Eigen::Vector3d(k, 2.0 * k, -k);
  const std::vector<Eigen::Vector3d> c = phalanx_centres(j);
  ASSERT_EQ(c.size(), 16u);
  EXPECT_EQ(c[0], parts_from_joints("thesis16", j)[0]);
  EXPECT_EQ(c[1], 0.5 * (j[render::kThumbCmc] + j[render::kThumbMcp]));   // thumb metacarpal
  EXPECT_EQ(c[3], 0.5 * (j[render::kThumbIp] + j[render::kThumbTip]));    // thumb distal phalanx
  EXPECT_EQ(c[4], 0.5 * (j[render::kIndexMcp] + j[render::kIndexPip]));   // index proximal
  EXPECT_EQ(c[9], 0.5 * (j[render::kMiddleDip] + j[render::kMiddleTip]));  // middle distal
  EXPECT_EQ(c[15], 0.5 * (j[render::kLittleDip] + j[render::kLittleTip]));  // little distal
  LrfOptions o;
  o.parts = "canonical21";
  EXPECT_EQ(o.topology_points_used(), LrfTopologyPoints::kParts);  // the default follows the parts
  EXPECT_NO_THROW(o.validate());
  o.topology_points = LrfTopologyPoints::kPhalanges;
  EXPECT_THROW(o.validate(), Error);  // phalanx centres are thesis16's
}

}  // namespace
}  // namespace handforge::estimator
