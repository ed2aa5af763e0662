#include "annotator/fit/pose_fitter.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <numbers>

#include "annotator/fit/ik_fit.h"
#include "annotator/fit/pose_vector.h"
#include "core/error.h"
#include "core/units.h"
#include "generator/posedb/pose_database.h"
#include "generator/sampling/random.h"
#include "render/energy/depth_pyramid.h"
#include "render/energy/golden_energy.h"
#include "render/hand/kinematics.h"
#include "render/raycast/hand_renderer.h"

namespace handforge::annotator {
namespace {


void require_range(const char* name, double value, double lo, double hi) {
  if (!(value >= lo && value <= hi))
    throw Error(std::string("fit.") + name + " = " + std::to_string(value) + ": expected " + std::to_string(lo) +
                ".." + std::to_string(hi));
}

}  // namespace

void EnergyWeights::validate() const {
  const std::pair<const char*, double> w[] = {{"depth", depth},   {"click3d", click3d},     {"click2d", click2d},
                                              {"limits", limits}, {"collision", collision}, {"temporal", temporal}};
  for (const auto& [name, v] : w)
    if (!(v >= 0.0 && std::isfinite(v)))
      throw Error(std::string("fit.weights.") + name + " = " + std::to_string(v) + ": expected a finite weight >= 0");
}

void PoseFitOptions::validate() const {
  swarm.validate();
  weights.validate();
  require_range("downscale", downscale, 1, 8);
  require_range("coarse_downscale", coarse_downscale, downscale, 8);
  require_range("coarse_fraction", coarse_fraction, 0.0, 1.0);
  require_range("roi_margin_px", roi_margin_px, 0, 1000);
  require_range("tau_m", tau_m, 1e-3, 1.0);
  require_range("limit_slack_deg", limit_slack_deg, 0.0, 30.0);
  require_range("search_translation_m", search_translation_m, 0.0, 0.5);
  require_range("search_rotation_deg", search_rotation_deg, 0.0, 180.0);
  require_range("perturb_translation_m", perturb_translation_m, 0.0, 0.2);
  require_range("perturb_rotation_deg", perturb_rotation_deg, 0.0, 90.0);
  require_range("perturb_angle_deg", perturb_angle_deg, 0.0, 90.0);
  collision.validate();
}

std::string PoseFitSummary::brief_report() const {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "E %.3f -> %.3f (depth %.2f mm/px, click3d %.2f mm, click2d %.2f px, limits %.2f deg, collision "
                "%.2f mm, temporal %.2f mm) in %d generations, %lld evaluations, %.3f s (%s)",
                initial.total, best.total, best.depth, best.click3d, best.click2d, best.limits, best.collision,
                best.temporal, generations, static_cast<long long>(evaluations), seconds,
                stop_reason_name(reason).c_str());
  return buf;
}

int FitTarget::visible_count() const {
  int n = 0;
  for (const auto& j : joints_xyz) n += j.has_value();
  return n;
}

int FitTarget::occluded_count() const {
  int n = 0;
  for (const auto& j : joints_uv) n += j.has_value();
  return n;
}

// Not in the anonymous namespace: PoseFitter::Impl (declared in the header) holds them.

// The mesh a level's hypotheses are rendered with: the fitter's model, or its coarse model for the
// coarse generations.
enum class Mesh { kFine = 0, kCoarse = 1 };

// One thread's renderer of one mesh, with the images its hypotheses are rendered into (reused from
// one hypothesis to the next: no allocation per hypothesis).
struct MeshRenderer {
  MeshRenderer(const render::HandModel& model, bool rasterize) : renderer(model) { options.rasterize = rasterize; }
  render::HandRenderer renderer;
  render::HandRenderOptions options;
  render::HandRenderResult result;
  uint64_t built_for = 0;  // the fit whose reference pose its BVH was built for (ray casting)

  const render::HandRenderResult& render(const render::HandPose& pose, const std::optional<render::HandShape>& shape,
                                         const render::CameraIntrinsics& camera) {
    renderer.render(pose, shape, camera, options, result);
    return result;
  }
};

// Per-thread renderers, one per mesh. Rasterized hypotheses are each drawn on their own. Ray cast
// (PoseFitOptions::rasterize false), each fit starts by rebuilding every renderer's BVH from the
// fit's best seed (instead of refitting a tree built for another pose, whose bloated bounds slow
// every ray), so that all renderers of a mesh hold the same tree during a fit. Either way the
// images do not depend on which thread evaluates a particle or on earlier fits.
class PoseFitter::Impl {
 public:
  // coarse: null when the coarse generations render `model` too (then they share its renderers).
  Impl(const render::HandModel& model, const render::HandModel* coarse, bool rasterize)
      : models_{&model, coarse}, rasterize_(rasterize) {}

  // Starts a fit whose renderers are built for `reference` (camera frame) with `shape`.
  void begin(const render::HandPose& reference, const std::optional<render::HandShape>& shape,
             const render::CameraIntrinsics& camera) {
    std::lock_guard lock(mutex_);
    ++fit_;
    reference_ = reference, shape_ = shape, camera_ = camera;
  }

  bool begun() {
    std::lock_guard lock(mutex_);
    return fit_ > 0;
  }

  MeshRenderer& renderer(int worker, Mesh mesh = Mesh::kFine) {
    const int m = models_[1] != nullptr && mesh == Mesh::kCoarse ? 1 : 0;
    MeshRenderer* r;
    {
      std::lock_guard lock(mutex_);  // guards the slot table only; rendering runs unlocked
      if (worker < 0) worker = 0;
      if (static_cast<int>(slots_.size()) <= worker) slots_.resize(worker + 1);
      if (!slots_[worker]) slots_[worker] = std::make_unique<Slot>();
      std::unique_ptr<MeshRenderer>& slot = (*slots_[worker])[m];
      if (!slot) slot = std::make_unique<MeshRenderer>(*models_[m], rasterize_);
      r = slot.get();
    }
    if (!rasterize_ && r->built_for != fit_) {
      r->renderer.ray_caster().set_refit(false);  // same triangles, new vertices: a full rebuild
      render::HandRenderOptions ro;
      ro.render.cull_to_bounds = false;
      r->renderer.render(reference_, shape_, camera_, ro);
      r->renderer.ray_caster().set_refit(true);
      r->built_for = fit_;
    }
    return *r;
  }

 private:
  using Slot = std::array<std::unique_ptr<MeshRenderer>, 2>;  // by Mesh
  std::array<const render::HandModel*, 2> models_;
  bool rasterize_;  // no BVH: nothing to rebuild per fit
  std::mutex mutex_;
  // Resized under the mutex (the slots themselves never move); each is used by its own thread only.
  std::vector<std::unique_ptr<Slot>> slots_;
  uint64_t fit_ = 0;
  render::HandPose reference_;
  std::optional<render::HandShape> shape_;
  render::CameraIntrinsics camera_;
};

namespace {

// The frame prepared once for all hypotheses: the observed depth downscaled and cropped to its
// silhouette box grown by the margin (the region of interest), and a camera of exactly that window,
// so that a hypothesis casts one ray per window pixel without building a per-triangle coverage.
struct Frame {
  cv::Mat1f depth;                  // observed depth of the window (downscaled)
  render::CameraIntrinsics camera;  // camera of the window
  std::unique_ptr<render::ObservedDepth> observed;
  int observed_pixels = 0;
  std::optional<std::array<Eigen::Vector3d, render::kJointCount>> previous_joints;
};

Frame prepare_frame(const FitTarget& target, const PoseFitOptions& o, int downscale, const render::RestSkeleton& skeleton) {
  target.camera.validate();
  if (target.depth.cols != target.camera.width || target.depth.rows != target.camera.height)
    throw Error("fit: observed depth is " + std::to_string(target.depth.cols) + "x" + std::to_string(target.depth.rows) +
                ", expected the camera's " + std::to_string(target.camera.width) + "x" +
                std::to_string(target.camera.height));
  for (int j = 0; j < render::kJointCount; ++j) {
    if (target.joints_xyz[j] && !target.joints_xyz[j]->allFinite())
      throw Error("fit: 3D click of " + std::string(render::joint_name(j)) + " is not finite");
    if (target.joints_uv[j] && !target.joints_uv[j]->allFinite())
      throw Error("fit: 2D click of " + std::string(render::joint_name(j)) + " is not finite");
  }
  Frame f;
  const cv::Mat1f small = render::downscale_depth(target.depth, downscale);
  const render::CameraIntrinsics small_camera = render::downscale_camera(target.camera, downscale);
  cv::Rect roi(0, 0, small.cols, small.rows);
  const render::ObservedDepth whole(small);
  if (!whole.silhouette_box().empty()) {
    // Grown by the margin and by the clicks (a click may lie on a part the sensor missed).
    cv::Rect box = whole.silhouette_box();
    for (int j = 0; j < render::kJointCount; ++j) {
      Eigen::Vector2d uv;
      if (target.joints_xyz[j] && target.joints_xyz[j]->z() > 1e-3)
        uv = target.camera.project(*target.joints_xyz[j]);
      else if (target.joints_uv[j])
        uv = *target.joints_uv[j];
      else
        continue;
      const cv::Point p(static_cast<int>(std::floor(uv.x() / downscale)), static_cast<int>(std::floor(uv.y() / downscale)));
      box |= cv::Rect(p.x, p.y, 1, 1);
    }
    const int m = (o.roi_margin_px + downscale - 1) / downscale;
    roi = cv::Rect(box.x - m, box.y - m, box.width + 2 * m, box.height + 2 * m) & roi;
  }
  f.depth = small(roi).clone();
  f.camera = small_camera;
  f.camera.width = roi.width, f.camera.height = roi.height;
  f.camera.cx -= roi.x, f.camera.cy -= roi.y;
  f.observed = std::make_unique<render::ObservedDepth>(f.depth);
  f.observed_pixels = f.observed->silhouette_count(cv::Rect(0, 0, f.depth.cols, f.depth.rows));
  if (target.previous && o.weights.temporal > 0.0)
    f.previous_joints = render::forward_kinematics(skeleton, *target.previous).joints;
  return f;
}

}  // namespace

PoseFitter::PoseFitter(render::HandModel model, std::optional<render::HandShape> shape, PoseFitOptions options,
                       std::optional<render::HandModel> coarse_model)
    : model_(std::move(model)), coarse_model_(std::move(coarse_model)), shape_(std::move(shape)),
      options_(std::move(options)) {
  options_.validate();
  if (shape_ && !model_.shape)
    throw Error("fit: a hand shape was given, but the model " + model_.source + " is a rig without shape parameters");
  if (shape_) shape_->validate();
  if (coarse_model_ && generator::skeleton_identity(*coarse_model_) != generator::skeleton_identity(model_))
    throw Error("fit: the coarse model " + coarse_model_->source + " has the skeleton " +
                generator::skeleton_identity(*coarse_model_).describe() + ", expected that of " + model_.source + " (" +
                generator::skeleton_identity(model_).describe() + ")");
  impl_ = std::make_unique<Impl>(model_, coarse_model_ ? &*coarse_model_ : nullptr, options_.rasterize);
}

PoseFitter::~PoseFitter() = default;

namespace {

struct Evaluator {
  const FitTarget& target;
  const PoseFitOptions& o;
  const render::RestSkeleton& skeleton;
  const std::optional<render::HandShape>& shape;
  const Frame& frame;

  // E(q) at `pose` (angles possibly beyond the limits: evaluated clamped, the excess charged).
  EnergyTerms operator()(MeshRenderer& renderer, const render::HandPose& pose) const {
    return evaluate(renderer, pose, std::numeric_limits<double>::infinity());
  }

  // E(q), or, when the terms that need no rendering already sum to >= `bound` (eq. 7.2 is >= 0),
  // those terms with depth 0 and their sum in `total`: the swarm's bound (particle_swarm.h).
  EnergyTerms evaluate(MeshRenderer& renderer, const render::HandPose& pose, double bound) const {
    render::LimitOptions limits;
    limits.extra_thumb_dof = o.extra_thumb_dof;
    const render::HandPose q = render::clamp_to_limits(pose, limits);
    EnergyTerms e = pose_terms(pose, q);
    if (e.total >= bound) return e;
    if (o.weights.depth > 0.0) {
      // Rays only in the hypothesis' projected box within the window: no pixel outside it can be
      // hit, so eq. 7.2 is the same as over the whole window (golden_energy.h), at fewer rays.
      const render::HandRenderResult& r = renderer.render(q, shape, frame.camera);
      const double golden = render::golden_energy(*frame.observed, r.image.depth, r.image.region, o.tau_m);
      e.depth = 1000.0 * golden / std::max(frame.observed_pixels, 1);  // eq. 7.2 per observed pixel, mm
    }
    e.total = weighted_total(e);
    return e;
  }

  // Every term but the depth (forward kinematics only), with depth 0 in `total`.
  EnergyTerms pose_terms(const render::HandPose& pose, const render::HandPose& clamped) const {
    EnergyTerms e;
    e.limits = limit_excess_deg(pose, o.extra_thumb_dof);
    const auto joints = render::forward_kinematics(skeleton, clamped).joints;
    int n3 = 0, n2 = 0;
    for (int j = 0; j < render::kJointCount; ++j) {
      if (target.joints_xyz[j]) {
        e.click3d += 1000.0 * (joints[j] - *target.joints_xyz[j]).norm();
        ++n3;
      } else if (target.joints_uv[j]) {
        const Eigen::Vector3d& p = joints[j];
        const double err = p.z() > 1e-3 ? (target.camera.project(p) - *target.joints_uv[j]).norm() : 1000.0;
        e.click2d += err;
        ++n2;
      }
    }
    if (n3) e.click3d /= n3;
    if (n2) e.click2d /= n2;
    if (o.collisions && o.weights.collision > 0.0) {
      generator::Contact contact;
      if (generator::self_intersects(skeleton, clamped, o.collision, &contact)) e.collision = 1000.0 * contact.depth_m;
    }
    if (frame.previous_joints) {
      for (int j = 0; j < render::kJointCount; ++j) e.temporal += 1000.0 * (joints[j] - (*frame.previous_joints)[j]).norm();
      e.temporal /= render::kJointCount;
    }
    e.total = weighted_total(e);
    return e;
  }

  // The weighted sum of E(q); with depth 0 it is a lower bound of the sum with any depth >= 0
  // (adding a non-negative first term cannot lower a floating-point sum).
  double weighted_total(const EnergyTerms& e) const {
    const EnergyWeights& w = o.weights;
    return w.depth * e.depth + w.click3d * e.click3d + w.click2d * e.click2d + w.limits * e.limits +
           w.collision * e.collision + w.temporal * e.temporal;
  }
};

}  // namespace

namespace {

// The swarm's first `coarse_generations` on the coarse objective, then a restart from the particles'
// bests on the fine one (PoseFitOptions::coarse_downscale). The restart's evaluation of those bests
// takes the place of one generation, so a fit makes as many evaluations as with one level; its
// random draws come from the next seed, so they are not the coarse level's again.
SwarmResult coarse_to_fine(const SwarmObjective& coarse, const SwarmObjective& fine,
                           const std::vector<Eigen::VectorXd>& initial, const Eigen::VectorXd& lower,
                           const Eigen::VectorXd& upper, const SwarmOptions& options, int coarse_generations) {
  SwarmOptions first = options;
  first.generations = coarse_generations;
  const SwarmResult a = minimise_swarm(coarse, initial, lower, upper, first);
  SwarmOptions second = options;
  second.seed = options.seed + 1;
  second.generations = std::max(0, options.generations - coarse_generations - 1);
  if (options.time_budget_s > 0.0) {
    const double left = options.time_budget_s - a.seconds;
    if (left <= 0.0) second.generations = 0;  // the bests are still ranked on the fine level
    second.time_budget_s = std::max(left, 1e-9);
  }
  SwarmResult b = minimise_swarm(fine, a.particle_best, lower, upper, second);
  b.generations += a.generations + 1;  // the restart counts as a generation (history has one value each)
  b.evaluations += a.evaluations;
  b.seconds += a.seconds;
  b.history.insert(b.history.begin(), a.history.begin(), a.history.end());
  if (a.reason == StopReason::kTimeBudget) b.reason = StopReason::kTimeBudget;
  return b;
}

}  // namespace

EnergyTerms PoseFitter::energy(const FitTarget& target, const render::HandPose& pose) const {
  const render::RestSkeleton skeleton = model_.skeleton_for(shape_);
  const Frame frame = prepare_frame(target, options_, options_.downscale, skeleton);
  const Evaluator eval{target, options_, skeleton, shape_, frame};
  if (!impl_->begun()) impl_->begin(pose, shape_, frame.camera);
  return eval(impl_->renderer(std::max(0, tbb::this_task_arena::current_thread_index())), pose);
}

PoseFitResult PoseFitter::fit(const FitTarget& target, const std::vector<render::HandPose>& seeds) const {
  return fit(target, seeds, options_.swarm);
}

PoseFitResult PoseFitter::fit(const FitTarget& target, const std::vector<render::HandPose>& seeds_in,
                              const SwarmOptions& swarm_options) const {
  if (seeds_in.empty()) throw Error("fit: no seed poses (give an NN match or the previous frame's pose)");
  swarm_options.validate();
  const auto start = std::chrono::steady_clock::now();
  PoseFitOptions o = options_;
  o.swarm = swarm_options;
  const render::RestSkeleton skeleton = model_.skeleton_for(shape_);
  const Frame frame = prepare_frame(target, o, o.downscale, skeleton);
  const Evaluator eval{target, o, skeleton, shape_, frame};
  render::LimitOptions limits;
  limits.extra_thumb_dof = o.extra_thumb_dof;

  // The seeds, clamped and ranked by their energy; the best one centres the search box.
  std::vector<render::HandPose> seeds;
  for (const render::HandPose& s : seeds_in) {
    if (!s.translation.allFinite() || !s.rotation.coeffs().allFinite())
      throw Error("fit: a seed pose has a non-finite global transform");
    render::HandPose c = render::clamp_to_limits(s, limits);
    c.rotation.normalize();
    seeds.push_back(c);
  }
  // With enough 3D clicks, each seed also gives a seed fitted to them by IK (forward kinematics only,
  // a few ms): the swarm then starts on the clicks and spends its generations on the depth.
  if (o.ik_seeds && target.visible_count() >= 4) {
    IkTarget clicks;
    for (int j = 0; j < render::kJointCount; ++j) clicks.joints[j] = target.joints_xyz[j];
    IkOptions ik;
    ik.swarm.particles = 16;
    ik.swarm.generations = 10;
    ik.swarm.seed = o.swarm.seed;
    ik.lm_iterations = 20;
    ik.extra_thumb_dof = o.extra_thumb_dof;
    const size_t given = seeds.size();
    for (size_t k = 0; k < std::min<size_t>(given, 4); ++k) seeds.push_back(fit_ik(clicks, skeleton, ik, seeds[k]).pose);
  }
  std::vector<EnergyTerms> seed_terms(seeds.size());
  impl_->begin(seeds[0], shape_, frame.camera);
  tbb::parallel_for(0, static_cast<int>(seeds.size()), [&](int i) {
    seed_terms[i] = eval(impl_->renderer(tbb::this_task_arena::current_thread_index()), seeds[i]);
  });
  std::vector<int> order(seeds.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return seed_terms[a].total < seed_terms[b].total; });

  impl_->begin(seeds[order[0]], shape_, frame.camera);
  const PoseVector space(seeds[order[0]].rotation, o.extra_thumb_dof);
  const Eigen::VectorXd centre = space.to_vector(seeds[order[0]]);
  Eigen::VectorXd lower, upper;
  space.box(centre, o.search_translation_m, o.search_rotation_deg * kDeg, o.limit_slack_deg * kDeg, lower, upper);

  // Initial swarm: the seeds (best first), then Gaussian perturbations of them, round robin.
  const int n = o.swarm.particles;
  std::vector<Eigen::VectorXd> initial;
  for (int k = 0; k < n; ++k) {
    const int s = order[k % order.size()];
    Eigen::VectorXd x = space.to_vector(seeds[s]);
    if (k >= static_cast<int>(seeds.size())) {
      generator::Rng rng(generator::frame_seed(o.swarm.seed, 0x5EED5EEDULL, static_cast<uint64_t>(k)));
      for (int d = 0; d < 3; ++d) x(d) += rng.normal(0.0, o.perturb_translation_m);
      for (int d = 3; d < 6; ++d) x(d) += rng.normal(0.0, o.perturb_rotation_deg * kDeg);
      for (int d = 6; d < space.dimension(); ++d) x(d) += rng.normal(0.0, o.perturb_angle_deg * kDeg);
    }
    initial.push_back(x);
  }

  const Frame coarse_frame = prepare_frame(target, o, o.coarse_downscale, skeleton);
  const Evaluator coarse_eval{target, o, skeleton, shape_, coarse_frame};
  auto objective = [&](const Evaluator& e, Mesh mesh) -> SwarmObjective {
    return [&, level = &e, mesh](const Eigen::VectorXd& x, int worker, double bound) {
      return level->evaluate(impl_->renderer(worker, mesh), space.to_pose(x), bound).total;
    };
  };
  const int coarse_generations = static_cast<int>(std::lround(o.coarse_fraction * o.swarm.generations));
  const SwarmResult swarm = o.coarse_downscale == o.downscale || coarse_generations == 0
                                ? minimise_swarm(objective(eval, Mesh::kFine), initial, lower, upper, o.swarm)
                                : coarse_to_fine(objective(coarse_eval, Mesh::kCoarse), objective(eval, Mesh::kFine),
                                                 initial, lower, upper, o.swarm, coarse_generations);

  PoseFitResult result;
  result.pose = render::clamp_to_limits(space.to_pose(swarm.best), limits);
  PoseFitSummary& s = result.summary;
  s.initial = seed_terms[order[0]];
  s.best = eval(impl_->renderer(std::max(0, tbb::this_task_arena::current_thread_index())), result.pose);
  if (s.best.total > s.initial.total) {  // the swarm starts from the best seed, so this is rounding only
    result.pose = seeds[order[0]];
    s.best = s.initial;
  }
  s.generations = swarm.generations;
  s.evaluations = swarm.evaluations + static_cast<int64_t>(seeds.size()) + 1;
  s.reason = swarm.reason;
  s.history = swarm.history;
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace handforge::annotator
