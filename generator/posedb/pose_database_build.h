#pragma once
// Building a pose database from a pose sampler (docs/annotator.md "Pose database"; thesis §4.1.1 step 1,
// §5.4.3): pose i is sample_pose(sampler, seed, i) -- collision-free, within the joint limits --
// posed by forward kinematics with the reference shape (or a sampled one) and stored in the
// canonical wrist frame. Parallel over poses (TBB); the database is the same for a seed at any
// thread count.
#include <cstdint>
#include <string>

#include "generator/posedb/pose_database.h"
#include "generator/sampling/pose_sampler.h"
#include "generator/sampling/shape_sampler.h"

namespace handforge::generator {

struct PoseDatabaseOptions {
  int count = 65536;           // poses, 1 .. 16,777,216 (the thesis used 65K)
  uint64_t seed = 1;           // run seed: pose i draws from stream_seed(seed, i, kStreamPose, k)
  PoseSamplerOptions pose;     // the sampler: "bending" (default) | "uniform" | "postures" | FILE.jsonl
  // false: every pose has `fixed_shape` -- the reference hand (render::HandShape{}), as thesis §4.1.1
  // step 2 scales the database to the subject's hand, or the subject's shape, whose proportions a
  // similarity transform cannot give the reference (the STR refinement, docs/reproduction/str.md);
  // true: each pose draws its own shape from `shape`. Right hands, parametric skeleton only.
  bool vary_shape = false;
  render::HandShape fixed_shape;
  ShapeSamplerOptions shape;
  // Hand model whose skeleton poses the joints: "" = the parametric skeleton (no mesh is loaded);
  // a rig file makes a "rig" database, refused by fits with other skeletons.
  std::string model;
  bool progress = false;  // progress bar on stderr

  // Throws Error naming the field.
  void validate() const;
};

struct PoseDatabaseSummary {
  int count = 0;
  double seconds = 0.0;
  std::string sampler;
  SkeletonIdentity identity;
  std::string brief_report() const;  // one line: "65536 poses (bending, seed 1) in 2.1 s, ..."
};

PoseDatabase build_pose_database(const PoseDatabaseOptions& options,
                                 PoseDatabaseSummary* summary = nullptr);

}  // namespace handforge::generator
