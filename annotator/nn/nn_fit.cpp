#include "annotator/nn/nn_fit.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace handforge::annotator {

void NnFitOptions::validate() const {
  if (k < 1 || k > 1024) throw Error("nn.k = " + std::to_string(k) + ": expected 1..1024 matches");
  if (!(tie_margin_m >= 0.0 && std::isfinite(tie_margin_m)))
    throw Error("nn.tie_margin_m = " + std::to_string(tie_margin_m) + ": expected >= 0 m");
  if (!(outlier_m > 0.0)) throw Error("nn.outlier_m = " + std::to_string(outlier_m) + ": expected > 0 m");
  if (max_outliers < 0 || max_outliers > 18) throw Error("nn.max_outliers = " + std::to_string(max_outliers) + ": expected 0..18");
  if (min_visible < 3) throw Error("nn.min_visible = " + std::to_string(min_visible) + ": expected >= 3");
  if (fixed_scale && !(*fixed_scale > 0.2 && *fixed_scale < 5.0))
    throw Error("nn.fixed_scale = " + std::to_string(*fixed_scale) + ": expected in (0.2, 5)");
}

namespace {

NnFitResult match_once(const generator::PoseDatabase& db, const ClickObservations& clicks,
                       const render::CameraIntrinsics& camera, const NnFitOptions& o, const std::string& where) {
  const generator::JointMask mask = clicks.visible_mask();
  if (generator::mask_count(mask) < 3)
    throw Error(where + ": " + std::to_string(generator::mask_count(mask)) +
                " visible clicks with depth, the pose database match needs at least 3");
  generator::JointArray observed;
  for (int j = 0; j < render::kJointCount; ++j)
    observed[j] = clicks.joints[j].kind == JointClick::kVisible ? clicks.joints[j].xyz : Eigen::Vector3d::Zero();
  generator::PoseQueryOptions q;
  q.k = std::min(o.k, db.size());
  q.side = o.side;
  if (o.fixed_scale) {
    q.scale = generator::ScaleMode::kFixed;
    q.fixed_scale = *o.fixed_scale;
  }
  std::vector<generator::PoseMatch> matches;
  try {
    matches = db.nearest(observed, mask, q);
  } catch (const Error& e) {
    throw Error(where + ": pose database match: " + e.what());
  }
  NnFitResult r;
  if (matches.empty()) throw Error(where + ": pose database match: no poses");
  const double best_rms = matches.front().rms_m;
  const int occluded = clicks.count(JointClick::kOccluded);
  for (const auto& m : matches) {
    NnCandidate c;
    c.match = m;
    c.tie = m.rms_m <= best_rms + o.tie_margin_m;
    const generator::JointArray canonical = db.joints(m.index);
    for (int j = 0; j < render::kJointCount; ++j) c.joints[j] = m.transform.apply(canonical[j]);
    if (occluded > 0) {
      double sum = 0.0;
      for (int j = 0; j < render::kJointCount; ++j)
        if (clicks.joints[j].kind == JointClick::kOccluded)
          sum += c.joints[j].z() > 0.0 ? (camera.project(c.joints[j]) - clicks.joints[j].uv).norm() : 1e6;
      c.occluded_px = sum / occluded;
    }
    c.pose = db.placed_pose(m, o.side);
    c.shape = db.scaled_shape(m, o.side);
    r.candidates.push_back(std::move(c));
  }
  // Step 4: ties by the occluded clicks' pixel distance, the rest keep the database's RMS order
  // (stable: equal keys keep the lower database index first).
  std::stable_sort(r.candidates.begin(), r.candidates.end(), [](const NnCandidate& a, const NnCandidate& b) {
    if (a.tie != b.tie) return a.tie;
    if (a.tie) return a.occluded_px < b.occluded_px;
    return false;
  });
  // Step 5.
  r.joints = r.candidates.front().joints;
  for (int j = 0; j < render::kJointCount; ++j)
    if (clicks.joints[j].kind == JointClick::kVisible) r.joints[j] = clicks.joints[j].xyz;
  r.clicks = clicks;
  return r;
}

}  // namespace

NnFitResult nn_fit(const generator::PoseDatabase& db, const ClickObservations& clicks,
                   const render::CameraIntrinsics& camera, const NnFitOptions& o, const std::string& where) {
  o.validate();
  ClickObservations current = clicks;
  NnFitResult r = match_once(db, current, camera, o, where);
  std::vector<int> demoted;
  while (static_cast<int>(demoted.size()) < o.max_outliers && current.count(JointClick::kVisible) > o.min_visible) {
    const NnCandidate& best = r.candidates.front();
    int worst = -1;
    double worst_d = o.outlier_m;
    for (int j = 0; j < render::kJointCount; ++j)
      if (current.joints[j].kind == JointClick::kVisible) {
        const double d = (best.joints[j] - current.joints[j].xyz).norm();
        if (d > worst_d) worst_d = d, worst = j;
      }
    if (worst < 0) break;
    current.joints[worst].kind = JointClick::kOccluded;
    demoted.push_back(worst);
    r = match_once(db, current, camera, o, where);
  }
  r.demoted = std::move(demoted);
  return r;
}

}  // namespace handforge::annotator
