#include "annotator/track/frame_annotator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "render/hand/default_model.h"
#include "render/hand/kinematics.h"

namespace handforge::annotator {

namespace {

void require_positive(double v, const std::string& field) {
  if (!(v > 0.0) || !std::isfinite(v)) throw Error("annotate." + field + " = " + std::to_string(v) + ": expected > 0");
}

std::array<Eigen::Vector3d, render::kJointCount> uvd_of(const render::CameraIntrinsics& camera,
                                                        const std::array<Eigen::Vector3d, render::kJointCount>& xyz) {
  std::array<Eigen::Vector3d, render::kJointCount> uvd;
  for (int j = 0; j < render::kJointCount; ++j) {
    if (xyz[j].z() > 0.0) {
      const Eigen::Vector2d uv = camera.project(xyz[j]);
      uvd[j] = {uv.x(), uv.y(), xyz[j].z() * 1000.0};
    } else {
      uvd[j] = {NAN, NAN, xyz[j].z() * 1000.0};
    }
  }
  return uvd;
}

generator::SegmentationHints hints_from(const std::array<Eigen::Vector3d, render::kJointCount>& joints) {
  generator::SegmentationHints h;
  for (int j = 0; j < render::kJointCount; ++j) h.joints[j] = joints[j];
  return h;
}

}  // namespace

void AnnotateOptions::validate() const {
  clicks.validate();
  segmentation.validate();
  nn.validate();
  fit.validate();
  ik.validate();
  transfer.validate();
  tracked_swarm().validate();
  if (nn_seeds < 1 || nn_seeds > 64) throw Error("annotate.nn_seeds = " + std::to_string(nn_seeds) + ": expected 1..64");
  require_positive(max_energy, "max_energy");
  require_positive(max_depth_energy, "max_depth_energy");
  require_positive(max_click3d_mm, "max_click3d_mm");
  require_positive(max_click2d_px, "max_click2d_px");
  if (min_hand_pixels < 0) throw Error("annotate.min_hand_pixels = " + std::to_string(min_hand_pixels) + ": expected >= 0");
}

SwarmOptions AnnotateOptions::tracked_swarm() const {
  SwarmOptions s = fit.swarm;
  if (tracked_particles) s.particles = *tracked_particles;
  if (tracked_generations) s.generations = *tracked_generations;
  return s;
}

std::array<Eigen::Vector3d, render::kJointCount> fitted_joints(const render::HandModel& model,
                                                               const render::HandShape& shape,
                                                               const render::HandPose& pose) {
  const std::optional<render::HandShape> s = model.shape ? std::optional<render::HandShape>(shape) : std::nullopt;
  return render::forward_kinematics(model.skeleton_for(s), pose).joints;
}

FrameAnnotator::FrameAnnotator(const render::HandModel& model, const render::HandModel& fitting_model,
                               const render::HandShape& shape, const generator::PoseDatabase* db,
                               const render::CameraIntrinsics& camera, const AnnotateOptions& options)
    : model_(model), shape_(shape), db_(db), camera_(camera), options_(options) {
  options_.validate();
  options_.nn.side = shape.side;
  if (generator::skeleton_identity(fitting_model) != generator::skeleton_identity(model))
    throw Error("fit: the fitting model " + fitting_model.source + " has the skeleton " +
                generator::skeleton_identity(fitting_model).describe() + ", expected that of " + model.source +
                " (" + generator::skeleton_identity(model).describe() + ")");
  fitter_ = std::make_unique<PoseFitter>(fitting_model, model_.shape ? std::optional<render::HandShape>(shape_) : std::nullopt,
                                         options_.fit, render::load_coarse_fitting_model(fitting_model));
  if (options_.labels) renderer_ = std::make_unique<render::HandRenderer>(model_);
}

FrameAnnotator::~FrameAnnotator() = default;

generator::SegmentationResult FrameAnnotator::segment(const cv::Mat1f& depth,
                                                     const generator::SegmentationHints& hints) const {
  if (!options_.foreground) return generator::segment_hand(depth, camera_, options_.segmentation, hints);
  const cv::Mat1f hand = options_.foreground(depth, camera_);
  if (hand.size() != depth.size())
    throw Error(options_.foreground_name + ": returned a " + std::to_string(hand.cols) + "x" + std::to_string(hand.rows) +
                " image for a " + std::to_string(depth.cols) + "x" + std::to_string(depth.rows) + " frame");
  return generator::segment_hand(hand, camera_, options_.segmentation, hints);
}

ClickObservations FrameAnnotator::observe(const FrameInput& in, AnnotationRecord& r, FitTarget& target) const {
  if (in.depth.cols != camera_.width || in.depth.rows != camera_.height)
    throw Error("frame " + in.frame + ": depth is " + std::to_string(in.depth.cols) + "x" + std::to_string(in.depth.rows) +
                ", expected the camera's " + std::to_string(camera_.width) + "x" + std::to_string(camera_.height));
  r.frame = in.frame;
  r.index = in.index;
  ClickObservations obs;
  if (in.clicks) {
    obs = observe_clicks(*in.clicks, in.depth, camera_, options_.clicks);
    r.warnings = obs.warnings;
    if (!obs.warnings.empty()) r.flags.push_back(kFlagMissingDepth);
  }
  r.visible_clicks = obs.count(JointClick::kVisible);
  r.occluded_clicks = obs.count(JointClick::kOccluded);
  r.source = in.clicks && obs.count(JointClick::kNone) < render::kJointCount ? "clicks" : "tracked";
  target.camera = camera_;
  target.previous = in.previous;
  for (int j = 0; j < render::kJointCount; ++j) {
    if (obs.joints[j].kind == JointClick::kVisible) target.joints_xyz[j] = obs.joints[j].xyz;
    if (obs.joints[j].kind == JointClick::kOccluded) target.joints_uv[j] = obs.joints[j].uv;
  }
  return obs;
}

FrameFit FrameAnnotator::evaluate(const FrameInput& in, const render::HandPose& pose) {
  FrameFit out;
  AnnotationRecord& r = out.record;
  FitTarget target;
  const ClickObservations obs = observe(in, r, target);
  r.pose = pose;
  const generator::SegmentationResult seg = segment(in.depth, hints_from(fitted_joints(model_, shape_, pose)));
  target.depth = seg.filled_depth;
  finish(target, seg.mask, obs, out);
  return out;
}

std::optional<FrameFit> FrameAnnotator::fit(const FrameInput& in, std::string* why) {
  auto skip = [&](const std::string& reason) -> std::optional<FrameFit> {
    if (why) *why = reason;
    return std::nullopt;
  };
  FrameFit out;
  AnnotationRecord& r = out.record;
  FitTarget target;
  ClickObservations obs = observe(in, r, target);

  if (in.joints) {
    // Joints mode: IK on the given joints, seeded by the previous fit (thesis §7.7).
    IkTarget ik;
    ik.joints = *in.joints;
    const IkResult fitted = fit_ik(ik, shape_, options_.ik, in.previous);
    r.source = "joints";
    r.pose = fitted.pose;
    const auto joints = fitted_joints(model_, shape_, r.pose);
    const generator::SegmentationResult seg = segment(in.depth, hints_from(joints));
    target.depth = seg.filled_depth;
    for (int j = 0; j < render::kJointCount; ++j) target.joints_xyz[j] = (*in.joints)[j];
    finish(target, seg.mask, obs, out);
    return out;
  }

  std::vector<render::HandPose> seeds;
  std::optional<std::array<Eigen::Vector3d, render::kJointCount>> estimate;
  if (r.visible_clicks >= 3 && db_) {
    const NnFitResult nn = nn_fit(*db_, obs, camera_, options_.nn, in.clicks->where);
    for (int j : nn.demoted) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.0f mm", (nn.candidates.front().joints[j] - obs.joints[j].xyz).norm() * 1000.0);
      r.warnings.push_back(in.clicks->where + ": " + std::string(render::joint_name(j)) + ": its 3D click is " + buf +
                           " off the pose database match: treated as occluded");
      target.joints_xyz[j].reset();
      target.joints_uv[j] = obs.joints[j].uv;
    }
    if (!nn.demoted.empty()) r.flags.push_back(kFlagOutlierClick);
    obs = nn.clicks;
    for (int k = 0; k < std::min<int>(options_.nn_seeds, static_cast<int>(nn.candidates.size())); ++k)
      seeds.push_back(nn.candidates[k].pose);
    estimate = nn.joints;
    r.nn = NnSummary{nn.candidates.front().match.index, nn.candidates.front().match.rms_m * 1000.0,
                     static_cast<int>(nn.candidates.size())};
  }
  if (in.previous) {
    seeds.push_back(*in.previous);
    if (!estimate) estimate = fitted_joints(model_, shape_, *in.previous);
  }
  if (seeds.empty())
    return skip(r.visible_clicks < 3 ? std::to_string(r.visible_clicks) +
                                           " visible clicks with depth (the pose database needs 3) and no previous fit"
                                     : "no pose database given");

  const generator::SegmentationResult seg = segment(in.depth, hints_from(*estimate));
  target.depth = seg.filled_depth;
  const PoseFitResult fitted = fitter_->fit(target, seeds, r.source == "tracked" ? options_.tracked_swarm() : options_.fit.swarm);
  out.fit = fitted.summary;
  r.pose = fitted.pose;
  finish(target, seg.mask, obs, out);
  return out;
}

void FrameAnnotator::finish(const FitTarget& target, const cv::Mat1b& foreground, const ClickObservations& obs,
                            FrameFit& out) {
  AnnotationRecord& r = out.record;
  r.shape = shape_;
  r.xyz_m = fitted_joints(model_, shape_, r.pose);
  r.uvd = uvd_of(camera_, r.xyz_m);
  r.energy = fitter_->energy(target, r.pose);
  out.foreground = foreground;
  // Click residuals against the clicks themselves (joints mode: the given joints count as clicks).
  double s3 = 0.0, s2 = 0.0;
  int n3 = 0, n2 = 0;
  for (int j = 0; j < render::kJointCount; ++j) {
    if (target.joints_xyz[j]) s3 += (r.xyz_m[j] - *target.joints_xyz[j]).norm() * 1000.0, ++n3;
    if (obs.joints[j].kind == JointClick::kOccluded && r.xyz_m[j].z() > 0.0)
      s2 += (camera_.project(r.xyz_m[j]) - obs.joints[j].uv).norm(), ++n2;
  }
  if (n3) r.residual3d_mm = s3 / n3;
  if (n2) r.residual2d_px = s2 / n2;
  if (r.energy.total > options_.max_energy || r.energy.depth > options_.max_depth_energy)
    r.flags.push_back(kFlagHighEnergy);
  if ((r.residual3d_mm && *r.residual3d_mm > options_.max_click3d_mm) ||
      (r.residual2d_px && *r.residual2d_px > options_.max_click2d_px))
    r.flags.push_back(kFlagHighClickResidual);
  if (cv::countNonZero(foreground) < options_.min_hand_pixels) r.flags.push_back(kFlagSmallHand);
  if (options_.labels) {
    const std::optional<render::HandShape> s = model_.shape ? std::optional<render::HandShape>(shape_) : std::nullopt;
    const render::HandRenderResult rendered = renderer_->render(r.pose, s, camera_);
    out.labels = transfer_labels(rendered.image.labels, foreground, options_.transfer);
  }
}

}  // namespace handforge::annotator
