#include "annotator/fit/ik_fit.h"

#include <tbb/parallel_for.h>

#include <Eigen/Cholesky>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "annotator/fit/pose_vector.h"
#include "core/error.h"
#include "core/units.h"
#include "generator/posedb/similarity_alignment.h"
#include "generator/sampling/random.h"
#include "render/hand/joint_limits.h"
#include "render/hand/postures.h"

namespace handforge::annotator {
namespace {

constexpr int kPalmJoints[] = {render::kWrist, render::kThumbCmc, render::kIndexMcp,
                               render::kMiddleMcp, render::kRingMcp, render::kLittleMcp};
constexpr int kShapeParams = 9;  // length, width, 5 finger deltas, palm width, palm height

std::array<double, kShapeParams> shape_to_array(const render::HandShape& s) {
  return {s.hand_length, s.hand_width, s.finger_length_delta[0], s.finger_length_delta[1], s.finger_length_delta[2],
          s.finger_length_delta[3], s.finger_length_delta[4], s.palm_width_delta, s.palm_height_delta};
}

render::HandShape shape_from(const double* v, int count, render::HandShape base) {
  if (count >= 2) base.hand_length = v[0], base.hand_width = v[1];
  if (count >= kShapeParams) {
    for (int f = 0; f < render::kFingerCount; ++f) base.finger_length_delta[f] = v[2 + f];
    base.palm_width_delta = v[7], base.palm_height_delta = v[8];
  }
  return base;
}

void shape_bounds(int count, Eigen::VectorXd& lo, Eigen::VectorXd& hi, int at) {
  const render::ShapeRange r[kShapeParams] = {render::kHandLengthRange, render::kHandWidthRange,
                                              render::kFingerLengthDeltaRange, render::kFingerLengthDeltaRange,
                                              render::kFingerLengthDeltaRange, render::kFingerLengthDeltaRange,
                                              render::kFingerLengthDeltaRange, render::kPalmDeltaRange,
                                              render::kPalmDeltaRange};
  for (int k = 0; k < count; ++k) lo(at + k) = r[k].min, hi(at + k) = r[k].max;
}

// Adds the distances of `fitted` to the target's `joints` to the summary's mean (over `total`
// joints) and max; returns their weighted sum of squares.
double add_joint_errors(IkSummary& s, const std::array<Eigen::Vector3d, render::kJointCount>& fitted,
                        const IkTarget& target, const std::vector<int>& joints, size_t total) {
  double wsq = 0.0;
  for (int j : joints) {
    const double e = (fitted[j] - *target.joints[j]).norm();
    s.mean_error_m += e / total;
    s.max_error_m = std::max(s.max_error_m, e);
    wsq += target.weight[j] * e * e;
  }
  return wsq;
}

// The problem: pose (and shape) parameters -> weighted joint residuals.
struct IkProblem {
  const IkTarget& target;
  const IkOptions& o;
  std::optional<render::RestSkeleton> fixed_skeleton;  // rigs, or a shape that is not fitted
  render::HandShape base_shape;
  PoseVector space;
  int shape_count = 0;  // 0, 2 or 9 shape parameters after the pose ones
  std::vector<int> joints;
  double weight_sum = 0.0;
  std::atomic<int64_t>* evaluations;

  int dimension() const { return space.dimension() + shape_count; }
  int residual_count() const { return 3 * static_cast<int>(joints.size()) + (shape_count > 2 ? kShapeParams - 2 : 0); }

  render::HandPose pose_of(const Eigen::VectorXd& x) const {
    render::HandPose p = space.to_pose(x.head(space.dimension()));
    if (o.dip_coupling) render::apply_dip_coupling(p);
    return p;
  }
  render::HandShape shape_of(const Eigen::VectorXd& x) const {
    return shape_count ? shape_from(x.data() + space.dimension(), shape_count, base_shape) : base_shape;
  }

  std::array<Eigen::Vector3d, render::kJointCount> joints_of(const Eigen::VectorXd& x) const {
    evaluations->fetch_add(1, std::memory_order_relaxed);
    const render::HandPose p = pose_of(x);
    if (fixed_skeleton) return render::forward_kinematics(*fixed_skeleton, p).joints;
    return render::forward_kinematics(render::make_rest_skeleton(shape_of(x)), p).joints;
  }

  void residuals(const Eigen::VectorXd& x, Eigen::VectorXd& r) const {
    r.resize(residual_count());
    const auto j = joints_of(x);
    int k = 0;
    for (int jt : joints) {
      const double w = std::sqrt(target.weight[jt]);
      r.segment<3>(k) = w * (j[jt] - *target.joints[jt]);
      k += 3;
    }
    if (shape_count > 2) {
      const double prior = std::sqrt(weight_sum / joints.size()) * o.joint_noise_m / o.shape_prior_sigma_m;
      for (int d = 2; d < kShapeParams; ++d) r(k++) = prior * x(space.dimension() + d);
    }
  }
  double cost(const Eigen::VectorXd& x) const {
    Eigen::VectorXd r;
    residuals(x, r);
    return r.squaredNorm();
  }
};

// Several frames of one hand: [pose of frame 0, ..., pose of frame K-1, shape], residuals the
// frames' weighted joint residuals plus the shape prior once (the MAP shape of all the frames).
struct MultiFrameProblem {
  const std::vector<IkTarget>& targets;
  const IkOptions& o;
  render::HandShape base_shape;
  std::vector<PoseVector> spaces;         // per frame, about its own rotation
  std::vector<std::vector<int>> joints;   // per frame
  int shape_count = kShapeParams;         // 2 or 9 shape parameters after the poses
  double weight_sum = 0.0;                // over all frames
  int joint_count = 0;                    // target joints over all frames
  std::atomic<int64_t>* evaluations;

  int pose_dimension() const { return spaces.front().dimension(); }
  int dimension() const { return pose_dimension() * static_cast<int>(spaces.size()) + shape_count; }
  int residual_count() const { return 3 * joint_count + (shape_count > 2 ? kShapeParams - 2 : 0); }
  render::HandShape shape_of(const Eigen::VectorXd& x) const {
    return shape_from(x.data() + pose_dimension() * spaces.size(), shape_count, base_shape);
  }
  render::HandPose pose_of(const Eigen::VectorXd& x, size_t f) const {
    render::HandPose p = spaces[f].to_pose(x.segment(pose_dimension() * f, pose_dimension()));
    if (o.dip_coupling) render::apply_dip_coupling(p);
    return p;
  }

  void residuals(const Eigen::VectorXd& x, Eigen::VectorXd& r) const {
    r.resize(residual_count());
    const render::RestSkeleton rest = render::make_rest_skeleton(shape_of(x));
    int k = 0;
    for (size_t f = 0; f < spaces.size(); ++f) {
      evaluations->fetch_add(1, std::memory_order_relaxed);
      const auto j = render::forward_kinematics(rest, pose_of(x, f)).joints;
      for (int jt : joints[f]) {
        r.segment<3>(k) = std::sqrt(targets[f].weight[jt]) * (j[jt] - *targets[f].joints[jt]);
        k += 3;
      }
    }
    if (shape_count <= 2) return;
    const double prior = std::sqrt(weight_sum / joint_count) * o.joint_noise_m / o.shape_prior_sigma_m;
    const int at = pose_dimension() * static_cast<int>(spaces.size());
    for (int d = 2; d < kShapeParams; ++d) r(k++) = prior * x(at + d);
  }
};

// Levenberg-Marquardt (Marquardt's diagonal scaling), forward-difference Jacobian, steps projected
// onto the box. Problem: IkProblem or MultiFrameProblem.
template <typename Problem>
int levenberg_marquardt(const Problem& p, Eigen::VectorXd& x, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  const int d = p.dimension();
  Eigen::VectorXd r, r2;
  p.residuals(x, r);
  double cost = r.squaredNorm();
  double mu = 1e-3;
  Eigen::MatrixXd jac(r.size(), d);
  int it = 0;
  for (; it < p.o.lm_iterations; ++it) {
    for (int k = 0; k < d; ++k) {
      Eigen::VectorXd xh = x;
      const double h = 1e-6 * std::max(1.0, std::abs(x(k)));
      xh(k) += (xh(k) + h <= hi(k)) ? h : -h;
      const double step = xh(k) - x(k);
      p.residuals(xh, r2);
      jac.col(k) = (r2 - r) / step;
    }
    const Eigen::MatrixXd jtj = jac.transpose() * jac;
    const Eigen::VectorXd g = jac.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 10 && !improved; ++tries) {
      Eigen::MatrixXd a = jtj;
      a.diagonal() += mu * (jtj.diagonal().array() + 1e-12).matrix();
      const Eigen::VectorXd delta = a.ldlt().solve(-g);
      const Eigen::VectorXd xn = (x + delta).cwiseMax(lo).cwiseMin(hi);
      p.residuals(xn, r2);
      const double c = r2.squaredNorm();
      if (c < cost) {
        const double gain = std::sqrt(cost / p.weight_sum) - std::sqrt(c / p.weight_sum);
        x = xn, r = r2, cost = c, mu = std::max(mu / 3.0, 1e-12);
        improved = true;
        if (gain < p.o.lm_tolerance_m) return it + 1;
      } else {
        mu *= 4.0;
      }
    }
    if (!improved) return it + 1;
  }
  return it;
}

IkResult solve(const IkTarget& target, const IkOptions& o, std::optional<render::RestSkeleton> skeleton,
               const render::HandShape& shape, const std::optional<render::HandPose>& initial) {
  o.validate();
  const auto start = std::chrono::steady_clock::now();
  std::vector<int> joints;
  double weight_sum = 0.0;
  for (int j = 0; j < render::kJointCount; ++j) {
    if (!target.joints[j]) continue;
    if (!target.joints[j]->allFinite())
      throw Error("ik: target joint " + std::string(render::joint_name(j)) + " is not finite");
    if (!(target.weight[j] >= 0.0 && std::isfinite(target.weight[j])))
      throw Error("ik: weight of " + std::string(render::joint_name(j)) + " = " + std::to_string(target.weight[j]) +
                  ": expected >= 0");
    if (target.weight[j] > 0.0) joints.push_back(j), weight_sum += target.weight[j];
  }
  if (joints.size() < 4) throw Error("ik: " + std::to_string(joints.size()) + " target joints, expected at least 4");

  // Stage 1: the global transform from the palm joints of the initial articulation (rigid: the
  // articulation does not move them), or from all targets when fewer than three palm joints are given.
  render::HandPose start_pose = initial ? *initial : render::HandPose{};
  start_pose.translation.setZero();
  start_pose.rotation.setIdentity();
  const render::RestSkeleton rest = skeleton ? *skeleton : render::make_rest_skeleton(shape);
  const auto model = render::forward_kinematics(rest, start_pose).joints;
  std::vector<Eigen::Vector3d> obs, mod;
  for (int j : kPalmJoints)
    if (target.joints[j] && target.weight[j] > 0.0) obs.push_back(*target.joints[j]), mod.push_back(model[j]);
  if (obs.size() < 3) {
    obs.clear(), mod.clear();
    for (int j : joints) obs.push_back(*target.joints[j]), mod.push_back(model[j]);
  }
  const generator::Alignment a = generator::align_similarity(obs, mod, generator::ScaleMode::kFixed, 1.0);
  start_pose.rotation = Eigen::Quaterniond(a.transform.rotation).normalized();
  start_pose.translation = a.transform.translation;

  std::atomic<int64_t> evaluations{0};
  IkProblem p{target, o, skeleton, shape, PoseVector(start_pose.rotation, o.extra_thumb_dof),
              o.fit_shape ? (o.fit_finger_lengths ? kShapeParams : 2) : 0, joints, weight_sum, &evaluations};
  if (p.shape_count && skeleton) throw Error("ik: fit_shape needs the parametric skeleton, not a rig's");
  if (!skeleton && !p.shape_count) p.fixed_skeleton = rest;
  const int d = p.dimension();
  Eigen::VectorXd lo(d), hi(d);
  {
    Eigen::VectorXd plo, phi;
    p.space.box(p.space.to_vector(start_pose), 0.03, 30.0 * kDeg, 0.0, plo, phi);
    lo.head(plo.size()) = plo, hi.head(phi.size()) = phi;
    if (p.shape_count) shape_bounds(p.shape_count, lo, hi, p.space.dimension());
  }
  auto vector_of = [&](const render::HandPose& pose) {
    Eigen::VectorXd x(d);
    x.head(p.space.dimension()) = p.space.to_vector(pose);
    if (p.shape_count) {
      const auto v = shape_to_array(shape);
      for (int k = 0; k < p.shape_count; ++k) x(p.space.dimension() + k) = v[k];
    }
    return x.cwiseMax(lo).cwiseMin(hi).eval();
  };

  // Stage 2: the swarm, seeded with the initial articulation, the named postures and perturbations.
  std::vector<Eigen::VectorXd> seeds{vector_of(start_pose)};
  for (const std::string& name : render::posture_names()) {
    render::HandPose q = render::posture(name);
    q.translation = start_pose.translation, q.rotation = start_pose.rotation;
    seeds.push_back(vector_of(q));
  }
  std::vector<Eigen::VectorXd> initial_swarm;
  for (int k = 0; k < o.swarm.particles; ++k) {
    Eigen::VectorXd x = seeds[k % seeds.size()];
    if (k >= static_cast<int>(seeds.size())) {
      generator::Rng rng(generator::frame_seed(o.swarm.seed, 0x1C1C1CULL, static_cast<uint64_t>(k)));
      for (int i = 0; i < 3; ++i) x(i) += rng.normal(0.0, 0.005);
      for (int i = 3; i < 6; ++i) x(i) += rng.normal(0.0, 5.0 * kDeg);
      for (int i = 6; i < p.space.dimension(); ++i) x(i) += rng.normal(0.0, 15.0 * kDeg);
    }
    initial_swarm.push_back(x.cwiseMax(lo).cwiseMin(hi));
  }
  const SwarmResult swarm =
      minimise_swarm([&](const Eigen::VectorXd& x, int, double) { return p.cost(x); }, initial_swarm, lo, hi, o.swarm);

  // Stage 3: local refinement.
  Eigen::VectorXd x = swarm.best;
  const int lm = levenberg_marquardt(p, x, lo, hi);

  IkResult result;
  render::LimitOptions limits;
  limits.extra_thumb_dof = o.extra_thumb_dof;
  limits.dip_coupling = o.dip_coupling;
  result.pose = render::clamp_to_limits(p.pose_of(x), limits);
  result.shape = p.shape_of(x);
  const auto fitted = skeleton ? render::forward_kinematics(*skeleton, result.pose).joints
                               : render::forward_kinematics(render::make_rest_skeleton(result.shape), result.pose).joints;
  IkSummary& s = result.summary;
  s.rms_m = std::sqrt(add_joint_errors(s, fitted, target, joints, joints.size()) / weight_sum);
  s.swarm_generations = swarm.generations;
  s.lm_iterations = lm;
  s.evaluations = evaluations.load();
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  s.joints = static_cast<int>(joints.size());
  return result;
}

}  // namespace

std::array<double, render::kJointCount> IkTarget::uniform_weights() {
  std::array<double, render::kJointCount> w;
  w.fill(1.0);
  return w;
}

void IkOptions::validate() const {
  swarm.validate();
  if (lm_iterations < 0 || lm_iterations > 10000)
    throw Error("ik.lm_iterations = " + std::to_string(lm_iterations) + ": expected 0..10000");
  if (!(lm_tolerance_m >= 0.0)) throw Error("ik.lm_tolerance_m = " + std::to_string(lm_tolerance_m) + ": expected >= 0");
  if (!(shape_prior_sigma_m > 0.0 && shape_prior_sigma_m <= 0.05))
    throw Error("ik.shape_prior_sigma_m = " + std::to_string(shape_prior_sigma_m) + ": expected in (0, 0.05]");
  if (!(joint_noise_m > 0.0 && joint_noise_m <= 0.05))
    throw Error("ik.joint_noise_m = " + std::to_string(joint_noise_m) + ": expected in (0, 0.05]");
}

std::string IkSummary::brief_report() const {
  char buf[256];
  std::snprintf(buf, sizeof buf, "IK: mean %.2f mm, max %.2f mm, rms %.2f mm (%d joints), %d generations + %d LM iterations, %lld FK evaluations, %.3f s",
                mean_error_m * 1000.0, max_error_m * 1000.0, rms_m * 1000.0, joints, swarm_generations, lm_iterations,
                static_cast<long long>(evaluations), seconds);
  return buf;
}

IkResult fit_ik(const IkTarget& target, const render::HandShape& shape, const IkOptions& options,
                const std::optional<render::HandPose>& initial) {
  shape.validate();
  return solve(target, options, std::nullopt, shape, initial);
}

IkResult fit_ik(const IkTarget& target, const render::RestSkeleton& skeleton, const IkOptions& options,
                const std::optional<render::HandPose>& initial) {
  if (options.fit_shape) throw Error("ik: fit_shape needs the parametric skeleton, not a rig's");
  render::HandShape side;
  side.side = skeleton.side;
  return solve(target, options, skeleton, side, initial);
}

IkResult fit_shape_to_joints(const IkTarget& target, render::Side side, const IkOptions& options) {
  IkOptions o = options;
  o.fit_shape = true;
  render::HandShape shape;
  shape.side = side;
  return fit_ik(target, shape, o);
}

MultiFrameShape fit_shape_to_frames(const std::vector<IkTarget>& targets, render::Side side, const IkOptions& options) {
  if (targets.empty()) throw Error("ik: no frames to fit the hand shape to");
  if (targets.size() == 1) {
    const IkResult r = fit_shape_to_joints(targets[0], side, options);
    return {r.shape, {r.pose}, r.summary};
  }
  const auto start = std::chrono::steady_clock::now();
  IkOptions o = options;
  o.fit_shape = true;
  // Each frame on its own first (its pose and shape), then all together from the mean shape.
  std::vector<IkResult> single;
  for (const IkTarget& t : targets) single.push_back(fit_shape_to_joints(t, side, o));
  std::array<double, kShapeParams> mean{};
  for (const IkResult& r : single) {
    const auto v = shape_to_array(r.shape);
    for (int k = 0; k < kShapeParams; ++k) mean[k] += v[k] / single.size();
  }
  render::HandShape base;
  base.side = side;
  std::atomic<int64_t> evaluations{0};
  MultiFrameProblem p{targets, o, base, {}, {}, o.fit_finger_lengths ? kShapeParams : 2, 0.0, 0, &evaluations};
  for (size_t f = 0; f < targets.size(); ++f) {
    p.spaces.emplace_back(single[f].pose.rotation, o.extra_thumb_dof);
    std::vector<int> js;
    for (int j = 0; j < render::kJointCount; ++j)
      if (targets[f].joints[j] && targets[f].weight[j] > 0.0) js.push_back(j), p.weight_sum += targets[f].weight[j];
    p.joint_count += static_cast<int>(js.size());
    p.joints.push_back(std::move(js));
  }
  const int d = p.dimension(), pd = p.pose_dimension();
  Eigen::VectorXd x(d), lo(d), hi(d);
  for (size_t f = 0; f < targets.size(); ++f) {
    const Eigen::VectorXd xf = p.spaces[f].to_vector(single[f].pose);
    Eigen::VectorXd plo, phi;
    p.spaces[f].box(xf, 0.03, 30.0 * kDeg, 0.0, plo, phi);
    x.segment(pd * f, pd) = xf, lo.segment(pd * f, pd) = plo, hi.segment(pd * f, pd) = phi;
  }
  shape_bounds(p.shape_count, lo, hi, pd * static_cast<int>(targets.size()));
  for (int k = 0; k < p.shape_count; ++k) x(pd * targets.size() + k) = mean[k];
  x = x.cwiseMax(lo).cwiseMin(hi).eval();
  const int lm = levenberg_marquardt(p, x, lo, hi);

  MultiFrameShape out;
  out.shape = p.shape_of(x);
  render::LimitOptions limits;
  limits.extra_thumb_dof = o.extra_thumb_dof;
  limits.dip_coupling = o.dip_coupling;
  const render::RestSkeleton rest = render::make_rest_skeleton(out.shape);
  IkSummary& s = out.summary;
  double wsq = 0.0;
  for (size_t f = 0; f < targets.size(); ++f) {
    out.poses.push_back(render::clamp_to_limits(p.pose_of(x, f), limits));
    wsq += add_joint_errors(s, render::forward_kinematics(rest, out.poses.back()).joints, targets[f], p.joints[f],
                            p.joint_count);
  }
  s.rms_m = std::sqrt(wsq / p.weight_sum);
  s.lm_iterations = lm;
  s.joints = p.joint_count;
  for (const IkResult& r : single) s.evaluations += r.summary.evaluations, s.swarm_generations += r.summary.swarm_generations;
  s.evaluations += evaluations.load();
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace handforge::annotator
