#include "estimator/baselines/model_codec.h"

#include <cmath>

namespace handforge::estimator {

namespace {
float positive(BinaryReader& r, const char* field) {
  const float v = r.f32(field);
  if (!(v > 0) || !std::isfinite(v)) r.fail(std::string(field) + " " + std::to_string(v) + ", expected > 0");
  return v;
}
}  // namespace

void write_joint_offsets(BinaryWriter& w, const JointOffsets& offsets) {
  w.u32(render::kJointCount);
  for (const auto& o : offsets)
    for (int d = 0; d < 3; ++d) w.f64(o[d]);
}

JointOffsets read_joint_offsets(BinaryReader& r) {
  r.in_range(r.u32("joint count"), render::kJointCount, render::kJointCount, "joint count");
  JointOffsets o;
  for (auto& v : o)
    for (int d = 0; d < 3; ++d) {
      v[d] = r.f64("joint offset");
      if (!std::isfinite(v[d])) r.fail("non-finite joint offset");
    }
  return o;
}

void write_mean_shift_options(BinaryWriter& w, const MeanShiftOptions& o) {
  w.f32(o.bandwidth_m);
  w.u32(static_cast<uint32_t>(o.max_seeds));
  w.u32(static_cast<uint32_t>(o.max_iterations));
  w.f32(o.tolerance_m);
  w.u32(static_cast<uint32_t>(o.max_modes));
}

MeanShiftOptions read_mean_shift_options(BinaryReader& r) {
  MeanShiftOptions o;
  o.bandwidth_m = positive(r, "mean-shift bandwidth");
  o.max_seeds = static_cast<int>(r.in_range(r.u32("mean-shift seeds"), 1, 1 << 20, "mean-shift seeds"));
  o.max_iterations = static_cast<int>(r.in_range(r.u32("mean-shift iterations"), 1, 1 << 20, "mean-shift iterations"));
  o.tolerance_m = positive(r, "mean-shift tolerance");
  o.max_modes = static_cast<int>(r.in_range(r.u32("modes"), 1, 16, "modes"));
  return o;
}

void write_offset_modes_options(BinaryWriter& w, const OffsetModesOptions& o) {
  write_mean_shift_options(w, o.mean_shift);
  w.f32(o.vote_radius_m);
  w.u32(static_cast<uint32_t>(o.max_votes));
}

OffsetModesOptions read_offset_modes_options(BinaryReader& r) {
  OffsetModesOptions o;
  o.mean_shift = read_mean_shift_options(r);
  o.vote_radius_m = positive(r, "vote radius");
  o.max_votes = static_cast<int>(r.in_range(r.u32("leaf votes"), 1, 1 << 24, "leaf votes"));
  return o;
}

void write_vote_aggregation(BinaryWriter& w, const VoteAggregation& o) {
  write_mean_shift_options(w, o.mean_shift);
  w.u32(static_cast<uint32_t>(o.max_votes));
}

VoteAggregation read_vote_aggregation(BinaryReader& r) {
  VoteAggregation o;
  o.mean_shift = read_mean_shift_options(r);
  o.max_votes = static_cast<int>(r.in_range(r.u32("aggregated votes"), 1, 1 << 24, "aggregated votes"));
  return o;
}

}  // namespace handforge::estimator
