// Forest core: a tree learns a separable problem exactly, regression recovers a known offset
// field, split statistics match brute force, fork nodes visit both branches, the same seed gives
// the same bytes at 1 and 2 threads.
#include <gtest/gtest.h>

#include <numeric>

#include "estimator/forest/class_histogram_leaf.h"
#include "estimator/forest/forest_trainer.h"
#include "estimator/forest/offset_modes_leaf.h"
#include "estimator/forest/quality_function.h"
#include "estimator/model_file/forest_codec.h"
#include "tests/estimator/forest_fixtures.h"

namespace handforge::estimator {
namespace {

using testing::centre_sample;

ForestOptions small_forest(int trees, int depth) {
  ForestOptions o;
  o.trees = trees;
  o.seed = 7;
  o.tree.max_depth = depth;
  o.tree.min_samples_leaf = 1;
  o.tree.search.candidate_features = 50;
  o.tree.search.candidate_thresholds = 10;
  o.tree.search.offset_radius_m = 0.15;
  return o;
}

int predicted_label(const Tree& t, const DepthCrop& image, const FeaturePoint& p) {
  const auto h = t.payload(t.leaf(image, p).payload);
  return h[1] > h[0] ? 1 : 0;
}

TEST(ForestCore, TreeLearnsSeparableProblemExactly) {
  const TrainingSet train = testing::left_right_squares(200, 1);
  const Forest f = train_forest(train, InformationGain(), ClassHistogramLeaf(), small_forest(1, 6));
  const Tree& t = f.trees[0];
  for (size_t s = 0; s < train.samples.size(); ++s)
    ASSERT_EQ(predicted_label(t, train.images[s], train.samples[s].point), train.labels[s]) << "training sample " << s;
  const TrainingSet test = testing::left_right_squares(100, 2);
  for (size_t s = 0; s < test.samples.size(); ++s)
    EXPECT_EQ(predicted_label(t, test.images[s], test.samples[s].point), test.labels[s]) << "held-out sample " << s;
  // A pure split exists at the root; the tree needs only a few leaves, each pure.
  for (const TreeNode& n : t.nodes)
    if (n.kind == NodeKind::kLeaf) {
      const auto h = t.payload(n.payload);
      EXPECT_TRUE(h[0] == 1.0f || h[1] == 1.0f);
    }
}

TEST(ForestCore, RegressionRecoversKnownOffsetField) {
  const TrainingSet train = testing::step_edges(400, 3);
  OffsetModesOptions leaf;
  leaf.mean_shift.bandwidth_m = 0.004f;
  leaf.mean_shift.max_modes = 1;
  ForestOptions o = small_forest(1, 12);
  o.tree.search.candidate_features = 200;
  const Forest f = train_forest(train, CovarianceTrace(), OffsetModesLeaf(leaf), o);
  const Tree& t = f.trees[0];
  double worst = 0, sum = 0;
  for (int edge = 8; edge <= 32; ++edge) {
    const DepthCrop image = DepthCrop::from_depth(testing::step_image(edge));
    const OffsetModesView v(t.payload(t.leaf(image, centre_sample(0).point).payload), 1, 1);
    const double e = std::abs(v.mode(0, 0)[0] - (edge - 20) / 100.0);
    worst = std::max(worst, e);
    sum += e;
    EXPECT_NEAR(v.mode(0, 0)[1], 0.0, 1e-6);
  }
  // Every edge position 8..32 occurs in training and a probe resolves single pixels: the field is
  // recovered exactly almost everywhere, and never off by more than one pixel (0.01 m).
  EXPECT_LT(sum / 25, 0.0015) << "mean error over the 25 edge positions";
  EXPECT_LT(worst, 0.0101);
}

TEST(ForestCore, InformationGainMatchesBruteForce) {
  TrainingSet data = testing::left_right_squares(20, 4);
  std::vector<uint32_t> all(20);
  std::iota(all.begin(), all.end(), 0u);
  generator::Rng rng(1);
  const auto obj = InformationGain().objective(data, all, rng);
  // Split: first 8 samples left.
  std::vector<double> p(obj->row_size(), 0.0), l = p, r = p, row(obj->row_size());
  int nl[2] = {0, 0}, nr[2] = {0, 0};
  for (uint32_t s = 0; s < 20; ++s) {
    obj->row(data, s, row.data());
    for (int k = 0; k < obj->row_size(); ++k) (s < 8 ? l : r)[k] += row[k], p[k] += row[k];
    (s < 8 ? nl : nr)[data.labels[s]]++;
  }
  const auto H = [](int a, int b) {
    double h = 0, n = a + b;
    for (int c : {a, b})
      if (c) h -= c / n * std::log(c / n);
    return h;
  };
  const double expected = H(nl[0] + nr[0], nl[1] + nr[1]) - 8.0 / 20 * H(nl[0], nl[1]) - 12.0 / 20 * H(nr[0], nr[1]);
  EXPECT_NEAR(obj->gain(p.data(), l.data(), r.data()), expected, 1e-12);
}

TEST(ForestCore, CovarianceTraceMatchesBruteForce) {
  TrainingSet data = testing::step_edges(30, 5);
  std::vector<uint32_t> all(30);
  std::iota(all.begin(), all.end(), 0u);
  generator::Rng rng(1);
  const auto obj = CovarianceTrace().objective(data, all, rng);
  std::vector<double> p(obj->row_size(), 0.0), l = p, r = p, row(obj->row_size());
  std::vector<double> xs_l, xs_r;
  for (uint32_t s = 0; s < 30; ++s) {
    obj->row(data, s, row.data());
    for (int k = 0; k < obj->row_size(); ++k) (s < 10 ? l : r)[k] += row[k], p[k] += row[k];
    float t[3];
    data.target(s, t);
    (s < 10 ? xs_l : xs_r).push_back(t[0]);
  }
  const auto var = [](const std::vector<double>& x) {
    double m = 0, v = 0;
    for (double a : x) m += a / x.size();
    for (double a : x) v += (a - m) * (a - m) / x.size();
    return v;
  };
  std::vector<double> all_x = xs_l;
  all_x.insert(all_x.end(), xs_r.begin(), xs_r.end());
  // eq. 3.3 with tr cov = per-sample variance (y, z targets are 0).
  const double expected = var(all_x) - 10.0 / 30 * var(xs_l) - 20.0 / 30 * var(xs_r);
  EXPECT_NEAR(obj->gain(p.data(), l.data(), r.data()), expected, 1e-12);
}

TEST(ForestCore, DepthFirstLayoutKeepsEveryPath) {
  // Breadth-first, as trees are grown: 0 split -> 1, 2; 1 split -> 3, 4; 2 fork -> 5, 6.
  Tree t;
  t.nodes.resize(7);
  for (uint32_t i : {0u, 1u}) {
    t.nodes[i].kind = NodeKind::kSplit;
    t.nodes[i].feature = {0.01f * (i + 1), 0.0f, 0.0f, 0.0f};
    t.nodes[i].left = 2 * i + 1;
    t.nodes[i].right = 2 * i + 2;
  }
  t.nodes[2].kind = NodeKind::kFork;
  t.nodes[2].left = 5;
  t.nodes[2].right = 6;
  t.nodes[2].payload = t.add_payload(std::vector<float>{2.0f});
  for (uint32_t i = 3; i < 7; ++i) t.nodes[i].payload = t.add_payload(std::vector<float>{static_cast<float>(i)});
  t.validate("bfs tree");
  const Tree d = t.depth_first();
  d.validate("depth-first tree");
  // Pre-order, left first: 0, 1, 3, 4, 2, 5, 6.
  const std::vector<uint32_t> order = {0, 1, 3, 4, 2, 5, 6};
  ASSERT_EQ(d.nodes.size(), order.size());
  for (size_t k = 0; k < order.size(); ++k) {
    const TreeNode& a = d.nodes[k];
    const TreeNode& b = t.nodes[order[k]];
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.feature, b.feature);
    EXPECT_EQ(a.payload, b.payload);
    if (a.kind != NodeKind::kLeaf) {  // children point at the same old nodes
      EXPECT_EQ(order[a.left], b.left);
      EXPECT_EQ(order[a.right], b.right);
    }
  }
  EXPECT_EQ(d.nodes[0].left, 1u);  // a left step reads the next node
  EXPECT_EQ(d.shape().forks, 1u);
  EXPECT_EQ(d.shape().leaves, 4u);
}

TEST(ForestCore, ValidateRefusesBackwardChildren) {
  Tree t;
  t.nodes.resize(2);
  t.nodes[0].kind = NodeKind::kSplit;
  t.nodes[0].left = 0;
  t.nodes[0].right = 1;
  t.nodes[1].payload = t.add_payload(std::vector<float>{1.0f});
  EXPECT_THROW(t.validate("t"), Error);
}

std::vector<uint8_t> forest_bytes(const Forest& f) {
  BinaryWriter w;
  write_forest(w, f);
  return w.bytes();
}

TEST(ForestCore, SameSeedSameBytesAtOneAndTwoThreads) {
  const TrainingSet data = testing::step_edges(600, 6);
  OffsetModesOptions leaf;
  leaf.mean_shift.max_modes = 2;
  ForestOptions o = small_forest(3, 10);
  o.tree.node_reservoir = 200;  // exercise the per-node reservoir
  o.samples_per_tree = 400;     // and the per-tree one
  o.threads = 1;
  const auto a = forest_bytes(train_forest(data, CovarianceTrace(), OffsetModesLeaf(leaf), o));
  o.threads = 2;
  const auto b = forest_bytes(train_forest(data, CovarianceTrace(), OffsetModesLeaf(leaf), o));
  EXPECT_EQ(a, b);
  o.seed = 8;
  const auto c = forest_bytes(train_forest(data, CovarianceTrace(), OffsetModesLeaf(leaf), o));
  EXPECT_NE(a, c) << "the seed must matter";
}

TEST(ForestCore, OptionsValidateNameTheOption) {
  ForestOptions o;
  o.trees = 0;
  EXPECT_THROW(o.validate(), Error);
  o = ForestOptions();
  o.tree.search.candidate_features = 0;
  try {
    o.validate();
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("candidate_features"), std::string::npos);
  }
}

}  // namespace
}  // namespace handforge::estimator
