#include "estimator/str/kinematic_refinement.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/error.h"
#include "estimator/str/viewpoint.h"
#include "generator/posedb/similarity_alignment.h"

namespace handforge::estimator {

void RefinementOptions::validate() const {
  if (components < 1 || components > 4096) throw Error("GMM components " + std::to_string(components) + ", expected 1..4096");
  if (kmeans_iterations < 1 || kmeans_iterations > 1000)
    throw Error("k-means iterations " + std::to_string(kmeans_iterations) + ", expected 1..1000");
  if (!(confident_distance_m > 0) || !std::isfinite(confident_distance_m))
    throw Error("t_q " + std::to_string(confident_distance_m) + " m, expected a finite value > 0");
  if (!(reject_sigma > 0) || !std::isfinite(reject_sigma))
    throw Error("rejection threshold " + std::to_string(reject_sigma) + " sigma, expected a finite value > 0");
  if (!(bone_tolerance > 0) || !std::isfinite(bone_tolerance))
    throw Error("bone length tolerance " + std::to_string(bone_tolerance) + ", expected a finite value > 0");
  if (!(min_sigma_m > 0) || !std::isfinite(min_sigma_m))
    throw Error("minimum sigma " + std::to_string(min_sigma_m) + " m, expected a finite value > 0");
}

namespace {

constexpr int kMixtureSteps = 5;
constexpr double kMinVoteVariance = 1e-6;  // (1 mm)^2

using CanonicalPose = std::array<Eigen::Vector3d, render::kJointCount>;

// The k-means' inner loop: the 21 joints as 63 contiguous doubles (Eigen's per-joint expressions
// are not inlined in the sanitizers' -O1 build, where they took most of a refinement fit).
double pose_distance2(const CanonicalPose& a, const CanonicalPose& b) {
  static_assert(sizeof(CanonicalPose) == 3 * render::kJointCount * sizeof(double));
  const double *x = a[0].data(), *y = b[0].data();
  double d = 0;
  for (int i = 0; i < 3 * render::kJointCount; ++i) d += (x[i] - y[i]) * (x[i] - y[i]);
  return d;
}

// One weighted EM step of two isotropic 3-D Gaussians whose means stay at the votes' modes: only
// the weights and variances move. Free means drift toward outlying votes (an isotropic Gaussian has
// no tail to explain them) and off the mode the forest alone reports: on the thesis-scale stand-in
// every joint kept as high-confidence scored 33.4 mm with free means against the modes' 32.4 mm
// (docs/reproduction/str.md, "The vote mixtures").
void mixture_step(const std::vector<WeightedPoint>& votes, VoteMixture& m) {
  const int k = m.weight[1] > 0 ? 2 : 1;
  std::array<double, 2> w{0, 0}, spread{0, 0};
  std::array<double, 2> norm{};
  for (int c = 0; c < k; ++c) norm[c] = m.weight[c] / std::pow(m.variance[c], 1.5);
  for (const WeightedPoint& p : votes) {
    const Eigen::Vector3d x = p.xyz.cast<double>();
    std::array<double, 2> d2{(x - m.mean[0]).squaredNorm(), (x - m.mean[1]).squaredNorm()};
    std::array<double, 2> r{1, 0};
    if (k == 2) {
      for (int c = 0; c < 2; ++c) r[c] = norm[c] * std::exp(-0.5 * d2[c] / m.variance[c]);
      const double t = r[0] + r[1];
      r = t > 0 ? std::array<double, 2>{r[0] / t, r[1] / t} : std::array<double, 2>{0.5, 0.5};
    }
    for (int c = 0; c < k; ++c) {
      w[c] += p.weight * r[c];
      spread[c] += p.weight * r[c] * d2[c];
    }
  }
  const double total = w[0] + w[1];
  for (int c = 0; c < k; ++c) {
    if (!(w[c] > 0)) {
      m.weight[c] = 0;
      continue;
    }
    m.variance[c] = std::max(kMinVoteVariance, spread[c] / w[c] / 3);
    m.weight[c] = w[c] / total;
  }
}

struct NearestComponent {
  int component = -1;
  generator::SimilarityTransform transform;
  std::array<JointGaussian, render::kJointCount> gaussians;
};

NearestComponent nearest_component(const KinematicModel& model, int viewpoint, const CanonicalPose& observed,
                                   const std::array<bool, render::kJointCount>& use) {
  std::vector<Eigen::Vector3d> obs;
  for (int j = 0; j < render::kJointCount; ++j)
    if (use[j]) obs.push_back(observed[j]);
  NearestComponent best;
  double best_residual = 0;
  for (int c = 0; c < model.components(); ++c) {
    auto g = model.component(viewpoint, c);
    std::vector<Eigen::Vector3d> mod;
    for (int j = 0; j < render::kJointCount; ++j)
      if (use[j]) mod.push_back(g[j].mean);
    const generator::Alignment a = generator::align_similarity(obs, mod, generator::ScaleMode::kFree);
    if (best.component < 0 || a.residual_m2 < best_residual) {
      best_residual = a.residual_m2;
      best = {c, a.transform, g};
    }
  }
  return best;
}

Eigen::Vector3d to_model(const generator::SimilarityTransform& t, const Eigen::Vector3d& y) {
  return t.rotation.transpose() * (y - t.translation) / t.scale;
}

// Eq. 5.14 + 5.15 in the model frame: the vote component nearer mu_nn[j], merged with it.
Eigen::Vector3d merge_low_confidence(const VoteMixture& v, const JointGaussian& nn, const generator::SimilarityTransform& t) {
  if (v.empty()) return nn.mean;
  int pick = 0;
  if (v.weight[1] > 0 && (to_model(t, v.mean[1]) - nn.mean).squaredNorm() < (to_model(t, v.mean[0]) - nn.mean).squaredNorm())
    pick = 1;
  const Eigen::Vector3d mu = to_model(t, v.mean[pick]);
  const double var = v.variance[pick] / (t.scale * t.scale);
  Eigen::Vector3d out;
  for (int k = 0; k < 3; ++k) out[k] = (nn.variance[k] * mu[k] + var * nn.mean[k]) / (nn.variance[k] + var);
  return out;
}

// How impossible a detection is, > 1 meaning no hand can make it: its bone from the
// (high-confidence) parent joint longer or shorter than the nearest pose's by more than the
// tolerance (the database's bones are rigid), or a coordinate further than `reject_sigma`
// standard deviations from the nearest pose's joint.
double impossibility(const JointEstimate& e, const std::array<bool, render::kJointCount>& use, int j,
                     const NearestComponent& nn, const RefinementOptions& o) {
  const Eigen::Vector3d m = to_model(nn.transform, e.xyz_m[j]);
  const JointGaussian& g = nn.gaussians[j];
  double score = 0;
  for (int k = 0; k < 3; ++k) score = std::max(score, std::abs(m[k] - g.mean[k]) / (o.reject_sigma * std::sqrt(g.variance[k])));
  const int parent = render::joint_parent(j);
  if (parent < 0 || !use[parent]) return score;
  const double bone = (nn.gaussians[j].mean - nn.gaussians[parent].mean).norm() * nn.transform.scale;
  return std::max(score, std::abs((e.xyz_m[j] - e.xyz_m[parent]).norm() - bone) / (o.bone_tolerance * bone));
}

// A discarded detection rebuilt from its parent with the nearest pose's bone (scaled and rotated by
// T), so the corrected joint keeps a length and direction the hand can have.
Eigen::Vector3d rebuilt_joint(const JointEstimate& e, int j, const NearestComponent& nn) {
  const int parent = render::joint_parent(j);
  if (parent < 0) return nn.transform.apply(nn.gaussians[j].mean);
  const Eigen::Vector3d bone = nn.gaussians[j].mean - nn.gaussians[parent].mean;
  return e.xyz_m[parent] + nn.transform.scale * (nn.transform.rotation * bone);
}

}  // namespace

VoteMixture fit_vote_mixture(const std::vector<WeightedPoint>& votes, const MeanShiftOptions& seeds) {
  VoteMixture m;
  if (votes.empty()) return m;
  MeanShiftOptions ms = seeds;
  ms.max_modes = 2;
  const float bandwidth_m = ms.bandwidth_m;
  const std::vector<Mode> modes = mean_shift_modes(votes, ms);
  if (modes.empty()) return m;
  for (size_t c = 0; c < modes.size() && c < 2; ++c) {
    m.mean[c] = modes[c].xyz.cast<double>();
    m.variance[c] = static_cast<double>(bandwidth_m) * bandwidth_m;
    m.weight[c] = 1.0;
  }
  for (int i = 0; i < kMixtureSteps; ++i) mixture_step(votes, m);
  if (m.weight[1] > m.weight[0]) {
    std::swap(m.mean[0], m.mean[1]);
    std::swap(m.variance[0], m.variance[1]);
    std::swap(m.weight[0], m.weight[1]);
  }
  return m;
}

KinematicModel KinematicModel::fit(const generator::PoseDatabase& db, const RefinementOptions& o) {
  o.validate();
  if (db.size() < 1) throw Error("pose database: no poses to fit the kinematic model to");
  std::vector<CanonicalPose> poses(db.size());
  for (int i = 0; i < db.size(); ++i) poses[i] = db.joints(i);
  const int n = std::min(o.components, db.size());
  std::vector<CanonicalPose> centres(n);
  for (int c = 0; c < n; ++c) centres[c] = poses[static_cast<size_t>(c) * poses.size() / n];
  std::vector<int> owner(poses.size(), 0);
  for (int it = 0; it < o.kmeans_iterations; ++it) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, poses.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t i = r.begin(); i != r.end(); ++i) {
        int best = 0;
        double best_d = pose_distance2(poses[i], centres[0]);
        for (int c = 1; c < n; ++c) {
          const double d = pose_distance2(poses[i], centres[c]);
          if (d < best_d) best = c, best_d = d;
        }
        owner[i] = best;
      }
    });
    std::vector<CanonicalPose> sums(n);
    std::vector<int> counts(n, 0);
    for (auto& s : sums) s.fill(Eigen::Vector3d::Zero());
    for (size_t i = 0; i < poses.size(); ++i) {
      ++counts[owner[i]];
      for (int j = 0; j < render::kJointCount; ++j) sums[owner[i]][j] += poses[i][j];
    }
    for (int c = 0; c < n; ++c)
      if (counts[c] > 0)
        for (int j = 0; j < render::kJointCount; ++j) centres[c][j] = sums[c][j] / counts[c];
  }
  KinematicModel m;
  m.options_ = o;
  m.clusters_.resize(n);
  std::vector<int> counts(n, 0);
  for (int c = 0; c < n; ++c) {
    m.clusters_[c].mean = centres[c];
    m.clusters_[c].covariance.fill(Eigen::Matrix3d::Zero());
  }
  for (size_t i = 0; i < poses.size(); ++i) {
    Cluster& k = m.clusters_[owner[i]];
    ++counts[owner[i]];
    for (int j = 0; j < render::kJointCount; ++j) {
      const Eigen::Vector3d d = poses[i][j] - k.mean[j];
      k.covariance[j] += d * d.transpose();
    }
  }
  const Eigen::Matrix3d floor = o.min_sigma_m * o.min_sigma_m * Eigen::Matrix3d::Identity();
  for (int c = 0; c < n; ++c)
    for (auto& cov : m.clusters_[c].covariance) cov = (counts[c] > 0 ? Eigen::Matrix3d(cov / counts[c]) : Eigen::Matrix3d::Zero()) + floor;
  return m;
}

std::array<JointGaussian, render::kJointCount> KinematicModel::component(int viewpoint, int c) const {
  const Eigen::Matrix3d R = viewpoint_rotation(viewpoint);
  std::array<JointGaussian, render::kJointCount> out;
  for (int j = 0; j < render::kJointCount; ++j) {
    out[j].mean = R * clusters_[c].mean[j];
    out[j].variance = (R * clusters_[c].covariance[j] * R.transpose()).diagonal();
  }
  return out;
}

JointEstimate KinematicModel::refine(int viewpoint, const std::array<VoteMixture, render::kJointCount>& votes,
                                     const std::array<Eigen::Vector3d, render::kJointCount>& fallback) const {
  JointEstimate e;
  e.found = true;
  e.xyz_m = fallback;
  std::array<bool, render::kJointCount> confident{};
  int confident_count = 0;
  for (int j = 0; j < render::kJointCount; ++j) {
    if (votes[j].empty()) continue;
    e.xyz_m[j] = votes[j].mean[0];  // eq. 5.13: the heavier mean (mixtures are sorted by weight)
    e.confidence[j] = votes[j].weight[0];
    confident[j] = votes[j].weight[1] <= 0 || (votes[j].mean[0] - votes[j].mean[1]).norm() < options_.confident_distance_m;
    confident_count += confident[j];
  }
  if (confident_count < 3) return e;
  // The most impossible detection leaves the match, which is redone without it, until every
  // remaining one is possible (one at a time: a bad joint biases the match of the others).
  std::array<bool, render::kJointCount> use = confident, rejected{};
  NearestComponent nn = nearest_component(*this, viewpoint, e.xyz_m, use);
  for (int kept = confident_count; kept > 3; --kept) {
    int worst = -1;
    double worst_score = 1.0;
    for (int j = 0; j < render::kJointCount; ++j)
      if (use[j]) {
        const double score = impossibility(e, use, j, nn, options_);
        if (score > worst_score) worst = j, worst_score = score;
      }
    if (worst < 0) break;
    use[worst] = false;
    rejected[worst] = true;
    nn = nearest_component(*this, viewpoint, e.xyz_m, use);
  }
  // Parents come before their children in joint order, so a rejected joint hangs off its final parent.
  for (int j = 0; j < render::kJointCount; ++j) {
    if (confident[j] && !rejected[j]) continue;
    if (rejected[j]) {
      e.xyz_m[j] = rebuilt_joint(e, j, nn);
      e.confidence[j] = 0.0;
    } else {
      e.xyz_m[j] = nn.transform.apply(merge_low_confidence(votes[j], nn.gaussians[j], nn.transform));
    }
  }
  return e;
}

void KinematicModel::write(BinaryWriter& w) const {
  w.u32(static_cast<uint32_t>(options_.components));
  w.u32(static_cast<uint32_t>(options_.kmeans_iterations));
  w.f64(options_.confident_distance_m);
  w.f64(options_.reject_sigma);
  w.f64(options_.bone_tolerance);
  w.f64(options_.min_sigma_m);
  w.u32(static_cast<uint32_t>(clusters_.size()));
  for (const Cluster& c : clusters_)
    for (int j = 0; j < render::kJointCount; ++j) {
      for (int k = 0; k < 3; ++k) w.f64(c.mean[j][k]);
      for (int k = 0; k < 9; ++k) w.f64(c.covariance[j](k / 3, k % 3));
    }
}

KinematicModel KinematicModel::read(BinaryReader& r) {
  KinematicModel m;
  RefinementOptions& o = m.options_;
  o.components = static_cast<int>(r.in_range(r.u32("GMM components"), 1, 4096, "GMM components"));
  o.kmeans_iterations = static_cast<int>(r.in_range(r.u32("k-means iterations"), 1, 1000, "k-means iterations"));
  o.confident_distance_m = r.f64("t_q");
  o.reject_sigma = r.f64("rejection threshold");
  o.bone_tolerance = r.f64("bone length tolerance");
  o.min_sigma_m = r.f64("minimum sigma");
  try {
    o.validate();
  } catch (const Error& e) {
    r.fail(e.what());
  }
  const uint64_t n = r.counted(r.in_range(r.u32("GMM clusters"), 1, static_cast<uint64_t>(o.components), "GMM clusters"),
                               render::kJointCount * 12 * 8, "GMM clusters");
  m.clusters_.resize(n);
  for (Cluster& c : m.clusters_)
    for (int j = 0; j < render::kJointCount; ++j) {
      for (int k = 0; k < 3; ++k) c.mean[j][k] = r.f64("GMM mean");
      for (int k = 0; k < 9; ++k) c.covariance[j](k / 3, k % 3) = r.f64("GMM covariance");
      if (!c.mean[j].allFinite() || !c.covariance[j].allFinite() || !(c.covariance[j].diagonal().minCoeff() > 0))
        r.fail("GMM cluster with a non-finite mean or a covariance that is not positive, expected a fitted model");
    }
  return m;
}

}  // namespace handforge::estimator
