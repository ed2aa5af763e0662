#include "generator/sampling/pose_sampler.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.h"
#include "core/json_lines.h"
#include "core/units.h"
#include "generator/sampling/range.h"
#include "render/hand/joint_limits.h"
#include "render/hand/pose_io.h"
#include "render/hand/postures.h"

namespace handforge::generator {
namespace {

using namespace handforge::render;


bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

LimitOptions limit_options(const PoseSamplerOptions& o) {
  LimitOptions l;
  l.extra_thumb_dof = o.extra_thumb_dof;
  return l;
}

double clamp_angle(int a, double rad) {
  const AngleLimit& l = angle_limit(a);
  return std::clamp(rad, l.min_deg * kDeg, l.max_deg * kDeg);
}

class UniformSampler final : public PoseSampler {
 public:
  explicit UniformSampler(const PoseSamplerOptions& o) : o_(o) {}
  HandPose draw(uint64_t, Rng& rng) const override {
    HandPose pose;
    for (int a = 0; a < kAngleCount; ++a) {
      if (a == kThumbMcpAbd && !o_.extra_thumb_dof) continue;
      const AngleLimit& l = angle_limit(a);
      pose.angles[a] = rng.uniform(l.min_deg, l.max_deg) * kDeg;
    }
    if (o_.dip_coupling) apply_dip_coupling(pose);
    return pose;
  }

 private:
  PoseSamplerOptions o_;
};

class BendingSampler final : public PoseSampler {
 public:
  explicit BendingSampler(const PoseSamplerOptions& o) : o_(o) {}
  HandPose draw(uint64_t, Rng& rng) const override {
    HandPose pose;
    const double jitter = o_.bending_jitter_deg;
    {  // thumb: open (b = 0) .. the fist posture's thumb over the fingers (b = 1)
      const double b = rng.uniform01();
      const double abd = rng.uniform(-10.0, 50.0);
      pose.angles[kThumbCmcFlex] = clamp_angle(kThumbCmcFlex, 45.0 * b * kDeg);
      pose.angles[kThumbCmcAbd] = clamp_angle(kThumbCmcAbd, (abd + b * (35.0 - abd)) * kDeg);
      pose.angles[kThumbMcpFlex] = clamp_angle(kThumbMcpFlex, 40.0 * b * kDeg);
      pose.angles[kThumbIpFlex] =
          clamp_angle(kThumbIpFlex, (40.0 * b + rng.normal(0.0, jitter)) * kDeg);
      if (o_.extra_thumb_dof)
        pose.angles[kThumbMcpAbd] = clamp_angle(kThumbMcpAbd, rng.uniform(-15.0, 15.0) * (1.0 - b) * kDeg);
    }
    for (int f = kIndex; f <= kLittle; ++f) {
      const double b = rng.uniform01();
      const double abd = rng.uniform(-15.0, 15.0);
      const int mcp = finger_angle(f, 0), ab = finger_angle(f, 1), pip = finger_angle(f, 2);
      pose.angles[mcp] = clamp_angle(mcp, 80.0 * b * kDeg);
      pose.angles[ab] = clamp_angle(ab, abd * (1.0 - b) * kDeg);
      pose.angles[pip] = clamp_angle(pip, (100.0 * b + rng.normal(0.0, jitter)) * kDeg);
      pose.angles[finger_angle(f, 3)] = kDipPipRatio * pose.angles[pip];
    }
    return pose;
  }

 private:
  PoseSamplerOptions o_;
};

class PostureSampler final : public PoseSampler {
 public:
  explicit PostureSampler(const PoseSamplerOptions& o) : o_(o) {
    const std::vector<std::string> names = o.postures.empty() ? posture_names() : o.postures;
    for (const auto& n : names) centres_.push_back(posture(n));
  }
  HandPose draw(uint64_t, Rng& rng) const override {
    HandPose pose = centres_[rng.below(centres_.size())];
    for (int a = 0; a < kCoreAngleCount; ++a)
      pose.angles[a] = clamp_angle(a, pose.angles[a] + rng.normal(0.0, o_.posture_sigma_deg) * kDeg);
    if (o_.extra_thumb_dof)
      pose.angles[kThumbMcpAbd] =
          clamp_angle(kThumbMcpAbd, rng.normal(0.0, o_.posture_sigma_deg) * kDeg);
    return pose;
  }

 private:
  PoseSamplerOptions o_;
  std::vector<HandPose> centres_;
};

class ListSampler final : public PoseSampler {
 public:
  explicit ListSampler(const PoseSamplerOptions& o) {
    const std::string& path = o.sampler;
    for (JsonLinesReader in(path, "the pose list (expected a JSONL file of poses)", BlankLines::kSkip); in.next();) {
      HandPose pose = pose_from_json(in.value(), in.where());
      pose.translation.setZero();
      pose.rotation.setIdentity();
      require_within_limits(pose, in.where(), limit_options(o));
      poses_.push_back(pose);
    }
    if (poses_.empty()) throw Error(path + ": no poses in the list, expected one pose JSON per line");
  }
  HandPose draw(uint64_t index, Rng&) const override { return poses_[index % poses_.size()]; }
  bool random() const override { return false; }

 private:
  std::vector<HandPose> poses_;
};

}  // namespace

void PoseSamplerOptions::validate() const {
  if (sampler != "uniform" && sampler != "bending" && sampler != "postures" &&
      !ends_with(sampler, ".jsonl"))
    throw Error("pose.sampler = '" + sampler +
                "': expected uniform, bending, postures or a path to a .jsonl pose list");
  check_value("pose.bending_jitter_deg", bending_jitter_deg, 0.0, 45.0, "deg");
  check_value("pose.posture_sigma_deg", posture_sigma_deg, 0.0, 45.0, "deg");
  for (const auto& n : postures) {
    try {
      (void)posture(n);
    } catch (const Error& e) {
      throw Error("pose.postures: " + std::string(e.what()));
    }
  }
  if (max_attempts < 1 || max_attempts > 100000)
    throw Error("pose.max_attempts = " + std::to_string(max_attempts) + ": expected 1 .. 100000");
  collision.validate();
}

std::unique_ptr<PoseSampler> make_pose_sampler(const PoseSamplerOptions& o) {
  o.validate();
  if (o.sampler == "uniform") return std::make_unique<UniformSampler>(o);
  if (o.sampler == "bending") return std::make_unique<BendingSampler>(o);
  if (o.sampler == "postures") return std::make_unique<PostureSampler>(o);
  return std::make_unique<ListSampler>(o);
}

HandPose sample_pose(const PoseSampler& sampler, const PoseSamplerOptions& o,
                     const RestSkeleton& skeleton, uint64_t run_seed, uint64_t index,
                     uint64_t stream) {
  const bool reject = o.reject_collisions && sampler.random();
  Contact contact;
  for (int k = 0; k < (reject ? o.max_attempts : 1); ++k) {
    Rng rng(stream_seed(run_seed, index, stream, static_cast<uint64_t>(k)));
    HandPose pose = sampler.draw(index, rng);
    if (!reject || !self_intersects(skeleton, pose, o.collision, &contact)) return pose;
  }
  throw Error("pose." + o.sampler + ": no collision-free pose for frame " + std::to_string(index) +
              " in pose.max_attempts = " + std::to_string(o.max_attempts) + " draws (last: " +
              contact.what + ", " + std::to_string(contact.depth_m * 1000.0) +
              " mm); raise pose.max_attempts or pose.collision.tolerance_m");
}

}  // namespace handforge::generator
