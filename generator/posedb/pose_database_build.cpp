#include "generator/posedb/pose_database_build.h"

#include <tbb/parallel_for.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>

#include "core/error.h"
#include "core/progress.h"
#include "render/hand/default_model.h"
#include "render/hand/kinematics.h"

namespace handforge::generator {

void PoseDatabaseOptions::validate() const {
  if (count < 1 || count > (1 << 24))
    throw Error("posedb.count = " + std::to_string(count) + ": expected 1..16777216");
  pose.validate();
  if (vary_shape) shape.validate();
  fixed_shape.validate();
  if (vary_shape && !(fixed_shape == render::HandShape{}))
    throw Error("posedb: a fixed shape and varied shapes exclude each other");
}

std::string PoseDatabaseSummary::brief_report() const {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%d poses (%s) in %.2f s, %.0f poses/s, skeleton %s", count, sampler.c_str(),
                seconds, seconds > 0 ? count / seconds : 0.0, identity.describe().c_str());
  return buf;
}

PoseDatabase build_pose_database(const PoseDatabaseOptions& options, PoseDatabaseSummary* summary) {
  options.validate();
  const auto start = std::chrono::steady_clock::now();
  // The skeleton: parametric (make_rest_skeleton of each pose's shape) or a rig's own.
  std::optional<render::HandModel> rig;
  SkeletonIdentity identity = parametric_skeleton_identity();
  if (!options.model.empty()) {
    render::HandModel model = render::load_model_or_default(options.model, render::Side::kRight);
    identity = skeleton_identity(model);
    if (!model.shape) {
      if (options.vary_shape || !(options.fixed_shape == render::HandShape{}))
        throw Error("posedb: a hand shape (--vary-shape, --shape) needs a parametric model, but " + options.model +
                    " is a rig with its own skeleton");
      rig = std::move(model);
    }
  }
  const std::unique_ptr<PoseSampler> sampler = make_pose_sampler(options.pose);
  render::HandShape fixed = options.fixed_shape;
  fixed.side = render::Side::kRight;  // left hands are mirrored into the right-hand canonical frame
  const render::RestSkeleton reference = rig ? rig->skeleton : render::make_rest_skeleton(fixed);

  std::vector<PoseEntry> entries(static_cast<size_t>(options.count));
  Progress progress("posedb", static_cast<uint64_t>(options.count), 0, options.progress);
  // Pose i depends on (seed, i) only: the same database at any thread count.
  tbb::parallel_for(tbb::blocked_range<int>(0, options.count, 256), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i != r.end(); ++i) {
      PoseEntry& e = entries[static_cast<size_t>(i)];
      render::HandShape shape = rig ? render::HandShape{} : fixed;
      if (options.vary_shape) {
        shape = sample_shape(options.shape, options.seed, static_cast<uint64_t>(i));
        shape.side = render::Side::kRight;
      }
      const render::RestSkeleton skeleton =
          rig ? rig->skeleton : (options.vary_shape ? render::make_rest_skeleton(shape) : reference);
      e.articulation = sample_pose(*sampler, options.pose, skeleton, options.seed, static_cast<uint64_t>(i));
      e.articulation.translation.setZero();
      e.articulation.rotation.setIdentity();
      e.shape = shape;
      const JointArray model_joints = render::forward_kinematics(skeleton, e.articulation).joints;
      e.model_to_canonical = canonical_transform(model_joints);
      for (int j = 0; j < render::kJointCount; ++j) e.joints[j] = e.model_to_canonical * model_joints[j];
    }
    progress.add(static_cast<uint64_t>(r.size()));
  });
  progress.finish();
  PoseDatabase db(identity, entries);
  if (summary) {
    summary->count = options.count;
    summary->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    summary->sampler = options.pose.sampler + ", seed " + std::to_string(options.seed) +
                       (options.vary_shape ? ", varied shapes"
                                            : fixed == render::HandShape{} ? ", reference shape" : ", subject's shape");
    summary->identity = identity;
  }
  return db;
}

}  // namespace handforge::generator
