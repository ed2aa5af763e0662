// STR forest quality terms (thesis eq. 5.3-5.9) on hand-computed toy splits, and the transductive
// term keeping a real-synthetic pair together where the patch (Hough) forest's information gain
// splits it.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "estimator/forest/quality_function.h"
#include "estimator/str/str_split.h"
#include "estimator/str/viewpoint.h"

namespace handforge::estimator {
namespace {

TEST(StrQuality, InformationGainOfAPerfectBinarySplitIsLn2) {
  const double parent[] = {2, 2}, left[] = {2, 0}, right[] = {0, 2};
  EXPECT_NEAR(information_gain(parent, left, right, 2), std::log(2.0), 1e-12);
  const double mixed_l[] = {1, 1}, mixed_r[] = {1, 1};
  EXPECT_NEAR(information_gain(parent, mixed_l, mixed_r, 2), 0.0, 1e-12);
}

TEST(StrQuality, VarianceReductionOfTwoClusters) {
  // 1-D values {0, 0 | 2, 2}: SSE(parent) = 8 - 16 / 4 = 4, children 0, gain 4 / 4 = 1 (eq. 3.3, 5.4).
  const double parent[] = {4, 4, 8}, left[] = {2, 0, 0}, right[] = {2, 4, 8};
  EXPECT_NEAR(variance_reduction(parent, left, right, 1), 1.0, 1e-12);
  // {0, 2 | 0, 2}: nothing separated.
  const double l2[] = {2, 2, 4}, r2[] = {2, 2, 4};
  EXPECT_NEAR(variance_reduction(parent, l2, r2, 1), 0.0, 1e-12);
}

TEST(StrQuality, TransductiveTermIsTheFractionOfPairsKept) {
  EXPECT_DOUBLE_EQ(transductive_term(4, 1), 0.75);  // eq. 5.5
  EXPECT_DOUBLE_EQ(transductive_term(4, 4), 0.0);
  EXPECT_DOUBLE_EQ(transductive_term(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(tss_quality(0.5, 2.0, 2.0), 0.5);  // Q_t^w Q_u
  EXPECT_DOUBLE_EQ(tss_quality(0.5, 2.0, 0.0), 2.0);
}

TEST(StrQuality, HybridWeightsSelectTheTerm) {
  EXPECT_DOUBLE_EQ(apj_quality(1, 0, 1, 2, 4), 1);  // eq. 5.3: a = 1 is Q_a
  EXPECT_DOUBLE_EQ(apj_quality(0, 1, 1, 2, 4), 2);  // a = 0, b = 1 is Q_p
  EXPECT_DOUBLE_EQ(apj_quality(0, 0, 1, 2, 4), 4);  // Q_j
  EXPECT_DOUBLE_EQ(apj_quality(0.5, 0.5, 1, 2, 4), 0.5 + 0.25 * 2 + 0.25 * 4);
}

TEST(StrQuality, MarginsAndSwitching) {
  const std::vector<double> h{6, 3, 1}, pure{5, 0}, even{1, 1}, empty{0, 0};
  EXPECT_NEAR(class_margin(h), 0.3, 1e-12);  // eq. 5.6: 0.6 - 0.3
  EXPECT_DOUBLE_EQ(class_margin(pure), 1.0);
  EXPECT_DOUBLE_EQ(class_margin(even), 0.0);
  EXPECT_DOUBLE_EQ(class_margin(empty), 0.0);
  EXPECT_EQ(switch_weight(0.3, 0.5), 1.0);  // eq. 5.8: not yet classified
  EXPECT_EQ(switch_weight(0.7, 0.5), 0.0);

  StrQualityOptions o;
  const StrPhase top = StrPhase::kViewpoint;
  EXPECT_EQ(node_phase(o, top, even, even), StrPhase::kViewpoint);
  EXPECT_EQ(node_phase(o, top, pure, even), StrPhase::kPart);
  EXPECT_EQ(node_phase(o, top, pure, pure), StrPhase::kRegression);
  EXPECT_EQ(node_phase(o, top, even, pure), StrPhase::kViewpoint);  // parts wait for the viewpoints
  o.tss_probability = 0;  // Q_apj only: the task is the phase's term
  generator::Rng rng(1);
  EXPECT_EQ(choose_task(o, StrPhase::kViewpoint, true, rng), StrTask::kViewpoint);
  EXPECT_EQ(choose_task(o, StrPhase::kPart, true, rng), StrTask::kPart);
  EXPECT_EQ(choose_task(o, StrPhase::kRegression, true, rng), StrTask::kRegression);
  o.tss_probability = 1;
  EXPECT_EQ(choose_task(o, StrPhase::kViewpoint, true, rng), StrTask::kTransductive);
  EXPECT_EQ(choose_task(o, StrPhase::kPart, false, rng), StrTask::kPart);  // Q_tss impossible: Q_apj
}

// Algorithm 3 passes a and b down: a child whose labelled patches mix viewpoints again (a part
// split regroups them) keeps classifying parts, and a regressing branch keeps regressing.
TEST(StrQuality, ABranchNeverReturnsToAnEarlierPhase) {
  const std::vector<double> pure{5, 0}, even{1, 1};
  const StrQualityOptions o;
  EXPECT_EQ(node_phase(o, StrPhase::kPart, even, even), StrPhase::kPart);
  EXPECT_EQ(node_phase(o, StrPhase::kPart, even, pure), StrPhase::kRegression);
  EXPECT_EQ(node_phase(o, StrPhase::kRegression, even, even), StrPhase::kRegression);
}

// A node of 11 patches: real r0 paired with its synthetic twin y0 (both part A), synthetic a1, a2
// (part A) and b1..b4 (part B), unlabelled real u1, u2, u3 of distinct appearance.
struct ToyNode {
  StrTrainingSet data;
  enum : uint32_t { r0, y0, a1, a2, b1, b2, b3, b4, u1, u2, u3, count };

  ToyNode() {
    cv::Mat1f depth(4, 4, 0.3f);
    data.set.images.push_back(DepthCrop::from_depth(depth));
    data.set.label_count = 16;
    data.set.target_points = render::kJointCount;
    data.set.image_points.assign(3 * render::kJointCount, 0.0f);
    const StrDomain S = StrDomain::kSynthetic, L = StrDomain::kRealLabelled, U = StrDomain::kRealUnlabelled;
    const StrDomain domains[count] = {L, S, S, S, S, S, S, S, U, U, U};
    const uint16_t parts[count] = {0, 0, 0, 0, 1, 1, 1, 1, 0, 0, 0};
    for (uint32_t s = 0; s < count; ++s) {
      data.set.samples.push_back({0, feature_point(1, 1, 0.3, render::CameraIntrinsics{})});
      data.set.labels.push_back(parts[s]);
      data.set.weights.push_back(domains[s] == U ? 0.0f : 1.0f);
      data.set.sample_xyz.insert(data.set.sample_xyz.end(), {0.0f, 0.0f, 0.3f});
      data.domain.push_back(domains[s]);
      data.viewpoint.push_back(0);
      data.partner.push_back(kNoPartner);
      for (int d = 0; d < kAppearanceDims; ++d) data.appearance.push_back(s == u3 ? 0.05f : 0.0f);
    }
    data.partner[r0] = y0;
    data.partner[y0] = r0;
    data.validate();
  }

  // The patch forest's split quality (information gain of the parts, eq. 3.1) of a partition.
  double hough_gain(const std::vector<uint32_t>& left, const std::vector<uint32_t>& right) const {
    InformationGain ig;
    std::vector<uint32_t> all(left);
    all.insert(all.end(), right.begin(), right.end());
    generator::Rng rng(1);
    const auto objective = ig.objective(data.set, all, rng);
    const int w = objective->row_size();
    std::vector<double> p(w, 0.0), l(w, 0.0), r(w, 0.0), row(w);
    for (uint32_t s : left) {
      objective->row(data.set, s, row.data());
      for (int k = 0; k < w; ++k) l[k] += row[k], p[k] += row[k];
    }
    for (uint32_t s : right) {
      objective->row(data.set, s, row.data());
      for (int k = 0; k < w; ++k) r[k] += row[k], p[k] += row[k];
    }
    return objective->gain(p.data(), l.data(), r.data());
  }
};

TEST(StrQuality, TransductiveTermKeepsThePairTheHoughForestSplits) {
  const ToyNode t;
  // X cuts the pair: {r0 a1 a2 | y0 b1 b2 b3 b4}: left pure A, right 1 A + 4 B.
  // Y keeps it:      {r0 y0 a1 a2 b1 b2 | b3 b4}: left 4 A + 2 B, right pure B.
  // u1, u2 go left and u3 right in both, so Q_u is the same for both.
  const std::vector<uint32_t> x_left{ToyNode::r0, ToyNode::a1, ToyNode::a2, ToyNode::u1, ToyNode::u2};
  const std::vector<uint32_t> x_right{ToyNode::y0, ToyNode::b1, ToyNode::b2, ToyNode::b3, ToyNode::b4, ToyNode::u3};
  const std::vector<uint32_t> y_left{ToyNode::r0, ToyNode::y0, ToyNode::a1, ToyNode::a2, ToyNode::b1, ToyNode::b2,
                                     ToyNode::u1, ToyNode::u2};
  const std::vector<uint32_t> y_right{ToyNode::b3, ToyNode::b4, ToyNode::u3};

  // Hand-computed: H(4A, 4B over L = 8) = ln 2; X: 5/8 H(1/5, 4/5); Y: 6/8 H(4/6, 2/6).
  const auto h = [](double p) { return -p * std::log(p) - (1 - p) * std::log(1 - p); };
  const double x_ig = std::log(2.0) - 5.0 / 8 * h(0.2), y_ig = std::log(2.0) - 6.0 / 8 * h(4.0 / 6);
  EXPECT_NEAR(t.hough_gain(x_left, x_right), x_ig, 1e-9);
  EXPECT_NEAR(t.hough_gain(y_left, y_right), y_ig, 1e-9);
  EXPECT_GT(t.hough_gain(x_left, x_right), t.hough_gain(y_left, y_right)) << "the Hough forest prefers the cut";
  const StrQualityOptions o;
  EXPECT_NEAR(str_partition_gain(t.data, StrTask::kPart, o, x_left, x_right), x_ig, 1e-9);  // Q_p is eq. 3.1 on L

  // Q_u: real patches r0, u1, u2 (appearance 0) left, u3 (0.05 in 16 dims) right: all of the
  // variance is between the sides, SSE(R) = 16 * 0.05^2 * 3 / 4, gain = that / 4.
  const double q_u = 16 * 0.05 * 0.05 * 3.0 / 4.0 / 4.0;
  EXPECT_NEAR(str_partition_gain(t.data, StrTask::kTransductive, o, y_left, y_right), q_u, 1e-9);  // Q_t = 1
  EXPECT_NEAR(str_partition_gain(t.data, StrTask::kTransductive, o, x_left, x_right), 0.0, 1e-12);  // Q_t = 0
  StrQualityOptions transductive_only = o;
  transductive_only.unsupervised = false;  // Q_u fixed to 1
  EXPECT_DOUBLE_EQ(str_partition_gain(t.data, StrTask::kTransductive, transductive_only, y_left, y_right), 1.0);
  EXPECT_DOUBLE_EQ(str_partition_gain(t.data, StrTask::kTransductive, transductive_only, x_left, x_right), 0.0);
}

TEST(StrQuality, ViewpointLabelsRoundTripThroughTheirRotations) {
  for (int a = 0; a < kViewpoints; ++a) EXPECT_EQ(viewpoint_of_rotation(viewpoint_rotation(a)), a) << a;
  EXPECT_EQ(viewpoint_of_rotation(Eigen::Matrix3d::Identity()), (1 * kPitchSteps + 2) * kYawSteps + 4);  // the frontal view
}

}  // namespace
}  // namespace handforge::estimator
