#include "generator/posedb/pose_database.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.h"
#include "render/hand/kinematics.h"

namespace handforge::generator {
namespace {

using render::kJointCount;
constexpr int kShapeValues = PoseDatabase::kShapeValues;

uint64_t fnv1a(const void* data, size_t size, uint64_t h = 0xcbf29ce484222325ULL) {
  const auto* p = static_cast<const uint8_t*>(data);
  for (size_t i = 0; i < size; ++i) h = (h ^ p[i]) * 0x100000001b3ULL;
  return h;
}

uint64_t fingerprint(const render::RestSkeleton& s) {
  uint64_t h = fnv1a("canonical21", 11);
  auto add = [&h](double v) {
    const int64_t q = std::llround(v * 1e6);  // 1 um (offsets) or 1e-6 (rotation entries)
    h = fnv1a(&q, sizeof q, h);
  };
  for (int j = 0; j < kJointCount; ++j) {
    for (int c = 0; c < 3; ++c) add(s.offset[j](c));
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) add(s.rest_rotation[j](r, c));
  }
  return h;
}

std::array<double, kShapeValues> shape_values(const render::HandShape& s) {
  return {s.hand_length, s.hand_width, s.finger_length_delta[0], s.finger_length_delta[1],
          s.finger_length_delta[2], s.finger_length_delta[3], s.finger_length_delta[4],
          s.palm_width_delta, s.palm_height_delta};
}

// A bounded max-heap of the best (residual, index) pairs seen, ordered lexicographically so that
// ties go to the lower index whatever order poses are verified in.
struct TopK {
  int k = 1;
  std::vector<std::pair<double, int>> heap;
  void push(double r, int i) {
    const std::pair<double, int> e{r, i};
    if (static_cast<int>(heap.size()) < k) {
      heap.push_back(e);
      std::push_heap(heap.begin(), heap.end());
    } else if (e < heap.front()) {
      std::pop_heap(heap.begin(), heap.end());
      heap.back() = e;
      std::push_heap(heap.begin(), heap.end());
    }
  }
  double threshold() const {
    return static_cast<int>(heap.size()) < k ? std::numeric_limits<double>::infinity() : heap.front().first;
  }
};

void atomic_min(std::atomic<double>& a, double v) {
  double cur = a.load(std::memory_order_relaxed);
  while (v < cur && !a.compare_exchange_weak(cur, v, std::memory_order_relaxed)) {
  }
}

// The float lower-bound kernel over one block of 16 poses (GCC/Clang vector extensions: one AVX-512
// register, or four SSE ones). Per lane: H'' = sum_k x^_k y_k^T with the observation centred and
// scaled to unit norm (so lambda'' = lambda / sqrt(Gx) <= sqrt(Gy)), Gy = sum |y|^2 - |sum y|^2 / m,
// then kNewton Newton steps on Horn's quartic from the upper bound (Gy + c^2) / (2 c) >= sqrt(Gy)
// (AM-GM, c^2 = the expected Gy), which stay above the largest root; no square root per lane.
// Output: a lower bound of each lane's residual (m^2), before the rounding margin.
typedef float Lanes __attribute__((vector_size(64)));
static_assert(sizeof(Lanes) == 16 * sizeof(float));

struct BoundQuery {
  const float* xs;    // m x 3, centred observation / sqrt(Gx)
  const int* joints;  // m masked joint indices
  int m;
  double gx;          // m^2
  bool free_scale;
  double s0;          // fixed scale
  float c;            // AM-GM centre: sqrt of the expected Gy (m)
};

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__)
__attribute__((target_clones("avx512f", "avx2", "default")))
#endif
void block_bounds(const float* block, const BoundQuery& q, float* out) {
  constexpr int kNewton = 4;
  const Lanes zero = {};
  Lanes h0 = zero, h1 = zero, h2 = zero, h3 = zero, h4 = zero, h5 = zero, h6 = zero, h7 = zero, h8 = zero;
  Lanes sy0 = zero, sy1 = zero, sy2 = zero, syy = zero;
  for (int k = 0; k < q.m; ++k) {
    const float* p = block + q.joints[k] * 3 * 16;
    Lanes y0, y1, y2;
    __builtin_memcpy(&y0, p, sizeof y0);
    __builtin_memcpy(&y1, p + 16, sizeof y1);
    __builtin_memcpy(&y2, p + 32, sizeof y2);
    const float x0 = q.xs[3 * k], x1 = q.xs[3 * k + 1], x2 = q.xs[3 * k + 2];
    h0 += x0 * y0, h1 += x0 * y1, h2 += x0 * y2;
    h3 += x1 * y0, h4 += x1 * y1, h5 += x1 * y2;
    h6 += x2 * y0, h7 += x2 * y1, h8 += x2 * y2;
    sy0 += y0, sy1 += y1, sy2 += y2;
    syy += y0 * y0 + y1 * y1 + y2 * y2;
  }
  const float inv_m = 1.0f / static_cast<float>(q.m);
  Lanes gy = syy - (sy0 * sy0 + sy1 * sy1 + sy2 * sy2) * inv_m;
  gy = gy > 1e-20f ? gy : 1e-20f;
  // Key matrix (similarity_alignment.cpp) and its determinant by the 2 x 2 minors of rows 0-1, 2-3.
  const Lanes k00 = h0 + h4 + h8, k01 = h5 - h7, k02 = h6 - h2, k03 = h1 - h3;
  const Lanes k11 = h0 - h4 - h8, k12 = h1 + h3, k13 = h6 + h2;
  const Lanes k22 = h4 - h0 - h8, k23 = h5 + h7;
  const Lanes k33 = h8 - h0 - h4;
  const Lanes s0m = k00 * k11 - k01 * k01, s1m = k00 * k12 - k01 * k02, s2m = k00 * k13 - k01 * k03;
  const Lanes s3m = k01 * k12 - k11 * k02, s4m = k01 * k13 - k11 * k03, s5m = k02 * k13 - k12 * k03;
  const Lanes c5 = k22 * k33 - k23 * k23, c4 = k12 * k33 - k13 * k23, c3 = k12 * k23 - k13 * k22;
  const Lanes c2m = k02 * k33 - k03 * k23, c1m = k02 * k23 - k03 * k22, c0m = k02 * k13 - k03 * k12;
  const Lanes c0 = s0m * c5 - s1m * c4 + s2m * c3 + s3m * c2m - s4m * c1m + s5m * c0m;
  const Lanes c2 = -2.0f * (h0 * h0 + h1 * h1 + h2 * h2 + h3 * h3 + h4 * h4 + h5 * h5 + h6 * h6 + h7 * h7 + h8 * h8);
  const Lanes det = h0 * (h4 * h8 - h5 * h7) - h1 * (h3 * h8 - h5 * h6) + h2 * (h3 * h7 - h4 * h6);
  const Lanes c1 = -8.0f * det;
  Lanes lam = (gy + q.c * q.c) * (0.5f / q.c);
  for (int it = 0; it < kNewton; ++it) {
    const Lanes l2 = lam * lam;
    const Lanes pv = (l2 + c2) * l2 + c1 * lam + c0;
    const Lanes dp = 4.0f * l2 * lam + 2.0f * c2 * lam + c1;
    const Lanes safe = dp > 0.0f ? dp : 1.0f;
    const Lanes step = pv / safe;
    lam = (dp > 0.0f && step > 0.0f) ? lam - step : lam;
  }
  // lambda'' <= sqrt(Gy) always; the relative margin covers the float rounding of H and Gy.
  lam = lam * (1.0f + 2e-5f);
  const float gx = static_cast<float>(q.gx);
  Lanes bound;
  if (q.free_scale) {
    // Gx - lambda^2 / Gy = Gx (1 - lambda''^2 / Gy)
    bound = gx * (1.0f - lam * lam / gy) - 2e-5f * gx;
  } else {
    const float s0 = static_cast<float>(q.s0), sgx = static_cast<float>(std::sqrt(q.gx));
    bound = gx + s0 * s0 * gy - 2.0f * s0 * sgx * lam - 2e-5f * (gx + s0 * s0 * gy);
  }
  __builtin_memcpy(out, &bound, sizeof bound);
}

}  // namespace

std::string SkeletonIdentity::describe() const {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fingerprint));
  return kind + "/" + joint_set + " #" + hex;
}

SkeletonIdentity parametric_skeleton_identity() {
  static const SkeletonIdentity id{"canonical21", "parametric", fingerprint(render::make_rest_skeleton({}))};
  return id;
}

SkeletonIdentity skeleton_identity(const render::HandModel& model) {
  if (model.shape) return parametric_skeleton_identity();
  return {"canonical21", "rig", fingerprint(model.skeleton)};
}

int mask_count(JointMask mask) { return std::popcount(mask & kAllJoints); }

void PoseQueryOptions::validate() const {
  if (k < 1 || k > 1024) throw Error("posedb query: k = " + std::to_string(k) + ", expected 1..1024");
  if (scale == ScaleMode::kFixed && !(fixed_scale > 0.2 && fixed_scale < 5.0))
    throw Error("posedb query: fixed_scale = " + std::to_string(fixed_scale) + ", expected in (0.2, 5)");
}

PoseDatabase::PoseDatabase(SkeletonIdentity identity, const std::vector<PoseEntry>& entries) {
  Storage s;
  s.identity = std::move(identity);
  s.count = static_cast<int>(entries.size());
  s.angles.reserve(entries.size() * render::kAngleCount);
  s.frames.reserve(entries.size() * 7);
  s.joints.reserve(entries.size() * kJointCount * 3);
  bool shared = true;
  for (const PoseEntry& e : entries) shared = shared && e.shape == entries.front().shape;
  for (size_t i = 0; i < entries.size(); ++i) {
    const PoseEntry& e = entries[i];
    s.angles.insert(s.angles.end(), e.articulation.angles.begin(), e.articulation.angles.end());
    if (!shared || i == 0) {
      const auto v = shape_values(e.shape);
      s.shapes.insert(s.shapes.end(), v.begin(), v.end());
    }
    const Eigen::Quaterniond q(e.model_to_canonical.linear());
    const Eigen::Vector3d t = e.model_to_canonical.translation();
    for (double v : {q.w(), q.x(), q.y(), q.z(), t.x(), t.y(), t.z()}) s.frames.push_back(v);
    for (const auto& p : e.joints)
      for (int c = 0; c < 3; ++c) s.joints.push_back(static_cast<float>(p(c)));
  }
  *this = from_storage(std::move(s));
}

PoseDatabase PoseDatabase::from_storage(Storage s) {
  const size_t n = static_cast<size_t>(s.count);
  if (s.count < 0 || s.angles.size() != n * render::kAngleCount || s.frames.size() != n * 7 ||
      s.joints.size() != n * kJointCount * 3 ||
      (s.shapes.size() != kShapeValues && s.shapes.size() != n * kShapeValues) ||
      (n == 0 && !s.shapes.empty() && s.shapes.size() != kShapeValues))
    throw Error("pose database: inconsistent storage sizes for " + std::to_string(s.count) + " poses");
  for (float v : s.joints)
    if (!std::isfinite(v)) throw Error("pose database: a stored joint position is not finite");
  PoseDatabase db;
  db.identity_ = std::move(s.identity);
  db.count_ = s.count;
  db.angles_ = std::move(s.angles);
  db.shapes_ = std::move(s.shapes);
  db.frames_ = std::move(s.frames);
  db.build_blocks(s.joints);
  return db;
}

void PoseDatabase::build_blocks(const std::vector<float>& joints) {
  const int blocks = (count_ + kLanes - 1) / kLanes;
  blocks_.assign(static_cast<size_t>(blocks) * kJointCount * 3 * kLanes, 0.0f);
  for (int i = 0; i < blocks * kLanes; ++i) {
    const int src = i < count_ ? i : (i / kLanes) * kLanes;  // padding repeats the block's first pose
    const int b = i / kLanes, lane = i % kLanes;
    for (int j = 0; j < kJointCount; ++j)
      for (int c = 0; c < 3; ++c)
        blocks_[((static_cast<size_t>(b) * kJointCount + j) * 3 + c) * kLanes + lane] =
            joints[(static_cast<size_t>(src) * kJointCount + j) * 3 + c];
  }
}

PoseDatabase::Storage PoseDatabase::storage() const {
  Storage s;
  s.identity = identity_;
  s.count = count_;
  s.angles = angles_;
  s.shapes = shapes_;
  s.frames = frames_;
  s.joints.resize(static_cast<size_t>(count_) * kJointCount * 3);
  for (int i = 0; i < count_; ++i) {
    const JointArray j = joints(i);
    for (int k = 0; k < kJointCount; ++k)
      for (int c = 0; c < 3; ++c) s.joints[(static_cast<size_t>(i) * kJointCount + k) * 3 + c] = float(j[k](c));
  }
  return s;
}

render::HandPose PoseDatabase::articulation(int index) const {
  if (index < 0 || index >= count_)
    throw Error("pose database: pose " + std::to_string(index) + " out of range 0.." + std::to_string(count_ - 1));
  render::HandPose p;
  std::copy_n(angles_.begin() + static_cast<size_t>(index) * render::kAngleCount, render::kAngleCount,
              p.angles.begin());
  return p;
}

render::HandShape PoseDatabase::shape(int index) const {
  articulation(index);  // range check
  const double* v = shapes_.data() + (shared_shape() ? 0 : static_cast<size_t>(index) * kShapeValues);
  render::HandShape s;
  s.hand_length = v[0], s.hand_width = v[1];
  for (int f = 0; f < render::kFingerCount; ++f) s.finger_length_delta[f] = v[2 + f];
  s.palm_width_delta = v[7], s.palm_height_delta = v[8];
  return s;
}

JointArray PoseDatabase::joints(int index) const {
  articulation(index);  // range check
  JointArray out;
  const int b = index / kLanes, lane = index % kLanes;
  for (int j = 0; j < kJointCount; ++j)
    for (int c = 0; c < 3; ++c)
      out[j](c) = blocks_[((static_cast<size_t>(b) * kJointCount + j) * 3 + c) * kLanes + lane];
  return out;
}

Eigen::Isometry3d PoseDatabase::model_to_canonical(int index) const {
  articulation(index);  // range check
  const double* f = frames_.data() + static_cast<size_t>(index) * 7;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(f[0], f[1], f[2], f[3]).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(f[4], f[5], f[6]);
  return t;
}

std::vector<PoseMatch> PoseDatabase::nearest(const JointArray& observed_in, JointMask mask,
                                             const PoseQueryOptions& options, PoseQueryStats* stats) const {
  options.validate();
  if (count_ == 0) throw Error("posedb query: the pose database is empty");
  if (mask & ~kAllJoints)
    throw Error("posedb query: joint mask 0x" + std::to_string(mask) + " names joints beyond the 21 canonical ones");
  const int m = mask_count(mask);
  if (m < 3) throw Error("posedb query: " + std::to_string(m) + " observed joints, expected at least 3");
  std::vector<int> js;
  for (int j = 0; j < kJointCount; ++j)
    if (mask >> j & 1u) js.push_back(j);

  // The observation as a right hand, centred.
  std::vector<Eigen::Vector3d> x(m);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int k = 0; k < m; ++k) {
    const Eigen::Vector3d& p = observed_in[js[k]];
    if (!p.allFinite())
      throw Error("posedb query: observed joint " + std::string(render::joint_name(js[k])) + " is not finite");
    x[k] = options.side == render::Side::kLeft ? Eigen::Vector3d(render::mirror_x() * p) : p;
    mean += x[k];
  }
  mean /= m;
  double gx = 0.0;
  for (auto& p : x) p -= mean, gx += p.squaredNorm();
  if (!(gx > 1e-12)) throw Error("posedb query: the observed joints coincide");
  const bool free_scale = options.scale == ScaleMode::kFree;
  const double s0 = options.fixed_scale;

  // Float copies of the centred observation scaled to unit norm: H' = sum x^ y^T / sqrt(Gy) has
  // lambda' = lambda / sqrt(Gx Gy) in [0, 1].
  std::vector<float> xs(static_cast<size_t>(m) * 3);
  const double inv_norm = 1.0 / std::sqrt(gx);
  for (int k = 0; k < m; ++k)
    for (int c = 0; c < 3; ++c) xs[k * 3 + c] = static_cast<float>(x[k](c) * inv_norm);

  // Exact residual of pose i (double; the stored floats widened), the verification step.
  auto exact_residual = [&](int i) {
    const int b = i / kLanes, lane = i % kLanes;
    Eigen::Vector3d ym = Eigen::Vector3d::Zero();
    std::array<Eigen::Vector3d, kJointCount> y;
    for (int k = 0; k < m; ++k) {
      for (int c = 0; c < 3; ++c)
        y[k](c) = blocks_[((static_cast<size_t>(b) * kJointCount + js[k]) * 3 + c) * kLanes + lane];
      ym += y[k];
    }
    ym /= m;
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    double gy = 0.0;
    for (int k = 0; k < m; ++k) {
      const Eigen::Vector3d d = y[k] - ym;
      H += x[k] * d.transpose();
      gy += d.squaredNorm();
    }
    const double lambda = max_rotation_trace(H, std::sqrt(gx * gy));
    return alignment_residual(lambda, gx, gy, options.scale, s0);
  };

  // Float lower bounds per block (block_bounds), exact alignment only where they do not prune.
  const BoundQuery bq{xs.data(), js.data(), m, gx, free_scale, s0,
                      static_cast<float>(std::sqrt(gx) / (free_scale ? 1.0 : s0))};
  const int blocks = (count_ + kLanes - 1) / kLanes;
  const int k_wanted = std::min(options.k, count_);
  std::atomic<double> global_threshold{std::numeric_limits<double>::infinity()};
  std::atomic<int64_t> verified{0};
  tbb::enumerable_thread_specific<TopK> tops([&] { return TopK{k_wanted, {}}; });

  tbb::parallel_for(tbb::blocked_range<int>(0, blocks, 16), [&](const tbb::blocked_range<int>& range) {
    TopK& top = tops.local();
    int64_t checked = 0;
    for (int b = range.begin(); b != range.end(); ++b) {
      alignas(64) float bound[kLanes];
      block_bounds(blocks_.data() + static_cast<size_t>(b) * kJointCount * 3 * kLanes, bq, bound);
      const int lanes = std::min(kLanes, count_ - b * kLanes);
      for (int l = 0; l < lanes; ++l) {
        const double thr = std::min(top.threshold(), global_threshold.load(std::memory_order_relaxed));
        if (double(bound[l]) > thr) continue;
        const int i = b * kLanes + l;
        top.push(exact_residual(i), i);
        ++checked;
        if (static_cast<int>(top.heap.size()) == top.k) atomic_min(global_threshold, top.threshold());
      }
    }
    verified.fetch_add(checked, std::memory_order_relaxed);
  });

  std::vector<std::pair<double, int>> all;
  for (const TopK& t : tops) all.insert(all.end(), t.heap.begin(), t.heap.end());
  std::sort(all.begin(), all.end());
  all.resize(std::min<size_t>(all.size(), static_cast<size_t>(k_wanted)));

  std::vector<PoseMatch> out;
  std::vector<Eigen::Vector3d> obs(m), model(m);
  for (int k = 0; k < m; ++k) obs[k] = x[k] + mean;
  for (const auto& [residual, index] : all) {
    const JointArray y = joints(index);
    for (int k = 0; k < m; ++k) model[k] = y[js[k]];
    PoseMatch match;
    match.index = index;
    match.residual_m2 = residual;
    match.rms_m = std::sqrt(residual / m);
    match.transform = align_similarity(obs, model, options.scale, s0).transform;
    if (options.side == render::Side::kLeft) {
      match.transform.rotation = render::mirror_x() * match.transform.rotation;
      match.transform.translation = render::mirror_x() * match.transform.translation;
    }
    out.push_back(match);
  }
  if (stats) {
    stats->scanned = count_;
    stats->verified = verified.load();
  }
  return out;
}

render::HandPose PoseDatabase::placed_pose(const PoseMatch& match, render::Side side) const {
  render::HandPose pose = articulation(match.index);
  const Eigen::Isometry3d c = model_to_canonical(match.index);
  const SimilarityTransform& t = match.transform;
  // observed = s R (C j_model + c) + t for a right hand; for a left hand the query mirrored the
  // observation, so R here already carries the mirror M (R = M R'), and the left model's joints
  // are M j_right: observed = s (M R' C M) (M j) + ... = s (R C M) j_left + (s R c + t).
  Eigen::Matrix3d r = t.rotation * c.linear();
  if (side == render::Side::kLeft) r = r * render::mirror_x();
  pose.rotation = Eigen::Quaterniond(r).normalized();
  pose.translation = t.scale * (t.rotation * c.translation()) + t.translation;
  return pose;
}

render::HandShape PoseDatabase::scaled_shape(const PoseMatch& match, render::Side side) const {
  render::HandShape s = shape(match.index);
  const double k = match.transform.scale;
  auto clamp = [](double v, const render::ShapeRange& r) { return std::clamp(v, r.min, r.max); };
  s.hand_length = clamp(s.hand_length * k, render::kHandLengthRange);
  s.hand_width = clamp(s.hand_width * k, render::kHandWidthRange);
  for (double& d : s.finger_length_delta) d = clamp(d * k, render::kFingerLengthDeltaRange);
  s.palm_width_delta = clamp(s.palm_width_delta * k, render::kPalmDeltaRange);
  s.palm_height_delta = clamp(s.palm_height_delta * k, render::kPalmDeltaRange);
  s.side = side;
  return s;
}

void PoseDatabase::require_skeleton(const SkeletonIdentity& expected, const std::string& where,
                                    const std::string& what) const {
  if (identity_ == expected) return;
  throw Error(where + ": pose database built for skeleton " + identity_.describe() + ", but " + what +
              " poses with " + expected.describe() + "; rebuild it with 'handforge posedb build' for that model");
}

}  // namespace handforge::generator
