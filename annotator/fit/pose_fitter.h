#pragma once
// PSO refinement of a full hand pose on one depth frame (docs/design.md §7 step 5, docs/annotator.md;
// thesis §4.1.1, §7.5.1; FORTH: Oikonomidis et al. 2011). Minimises over the 26 DoF (global
// translation, global rotation, 20 articulation angles; 27 with the extra thumb DoF)
//
//   E(q) = w_depth     * D(q)   golden energy (eq. 7.2) / observed hand pixels, mm per pixel
//        + w_click3d   * C3(q)  mean |joint_j(q) - click_j| over visible clicks, mm
//        + w_click2d   * C2(q)  mean |project(joint_j(q)) - click_j| over occluded clicks, px
//        + w_limits    * L(q)   sum of angle excess beyond the joint limits, deg
//        + w_collision * S(q)   self-intersection depth beyond the tolerance (collision.h), mm
//        + w_temporal  * T(q)   mean |joint_j(q) - joint_j(previous)|, mm (only with a previous pose)
//
// D is evaluated on a camera downscaled by `downscale` (the observed depth sampled at the same rays,
// render/energy/depth_pyramid.h) and cropped to a window around the observed hand (roi_margin_px), so a
// hypothesis costs a fraction of a full-resolution render; click terms use the full camera. The
// first generations use a coarser camera still (coarse_downscale, coarse to fine), optionally with a
// coarser mesh (the constructor's coarse_model).
// The swarm (particle_swarm.h) is seeded with the given candidates (NN matches, the previous frame)
// and Gaussian perturbations of them; it searches the angle box (limits widened by
// `limit_slack_deg`, so L acts as a soft wall and the particles keep their momentum), translations
// within `search_translation_m` and rotations within `search_rotation_deg` of the best seed.
// Particles are evaluated in parallel, one HandRenderer per thread; the result is the same for a
// seed at any thread count (without a time budget). The returned pose is clamped to the limits.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "annotator/fit/fit_target.h"
#include "annotator/fit/particle_swarm.h"
#include "generator/sampling/collision.h"
#include "render/hand/hand_mesh.h"
#include "render/hand/pose.h"
#include "render/hand/shape.h"

namespace handforge::annotator {

struct EnergyWeights {
  double depth = 1.0;        // per mm of mean clamped depth error per observed pixel
  double click3d = 1.0;      // per mm of mean 3D click distance
  double click2d = 0.5;      // per px of mean 2D click distance (~1 mm at 0.5 m and f = 240 px)
  double limits = 1.0;       // per degree beyond a limit
  double collision = 2.0;    // per mm of interpenetration beyond the tolerance
  double temporal = 0.0;     // per mm of mean joint motion from the previous pose (0 = off)

  void validate() const;     // every weight finite and >= 0
};

struct PoseFitOptions {
  SwarmOptions swarm;                 // 64 x 30, phi 2.8 / 1.3 (FORTH)
  EnergyWeights weights;
  int downscale = 2;                  // golden energy on a camera 1/downscale the size, 1..8
  // Coarse to fine: the first coarse_fraction of the swarm's generations evaluate the golden energy
  // at coarse_downscale (downscale..8; equal to downscale: one level), where a hypothesis casts
  // (downscale / coarse_downscale)^2 of the rays, then the swarm restarts from its particles' bests
  // at `downscale` (docs/PERFORMANCE.md, "PSO fit and tracking").
  int coarse_downscale = 4;
  double coarse_fraction = 0.5;       // 0..1
  // The golden energy is summed over the observed silhouette's box (and the clicks) grown by this
  // many full-resolution pixels: a hypothesis' pixels beyond that window are not charged (such a
  // hypothesis is far off and the click terms reject it). 0..1000.
  int roi_margin_px = 12;
  double tau_m = 0.1;                 // eq. 7.2 truncation, m (thesis: 100 mm)
  double limit_slack_deg = 5.0;       // the angle box beyond the limits, deg, 0..30
  double search_translation_m = 0.04; // translation box half-size around the best seed, m
  double search_rotation_deg = 40.0;  // rotation box half-size (rotation vector) around it, deg
  // Initial particles beyond the seeds: seed k (round robin) perturbed by these sigmas.
  double perturb_translation_m = 0.01;
  double perturb_rotation_deg = 8.0;
  double perturb_angle_deg = 10.0;
  bool extra_thumb_dof = false;       // optimise thumb_mcp_abd too (27 DoF)
  bool collisions = true;             // evaluate S(q) (costs ~10 us per hypothesis)
  // Draw the hypotheses by rasterizing the mesh (render/raster/depth_rasterizer.h: the camera rays'
  // image up to rounding, without a BVH); false ray casts them (for comparison, docs/PERFORMANCE.md).
  bool rasterize = true;
  // With >= 4 visible 3D clicks, add for each of the first 4 seeds the pose IK fits to the clicks
  // from it (ik_fit.h; forward kinematics only, a few ms) as a further seed.
  bool ik_seeds = true;
  generator::CollisionOptions collision;

  void validate() const;  // throws Error naming the field ("fit.<field> = value: expected ...")
};

// The terms of E(q) at one pose (unweighted, in the units above) and their weighted sum.
struct EnergyTerms {
  double depth = 0.0;      // mm per observed pixel
  double click3d = 0.0;    // mm
  double click2d = 0.0;    // px
  double limits = 0.0;     // deg
  double collision = 0.0;  // mm
  double temporal = 0.0;   // mm
  double total = 0.0;      // weighted sum
};

struct PoseFitSummary {
  EnergyTerms initial;        // the best seed's terms
  EnergyTerms best;           // the result's terms
  int generations = 0;
  int64_t evaluations = 0;
  double seconds = 0.0;
  StopReason reason = StopReason::kMaxGenerations;
  std::vector<double> history;  // best total after the initial swarm and each generation

  // One line: "E 12.3 -> 4.56 (depth 3.2 mm/px, click3d 1.1 mm, ...) in 30 generations, 1984
  // evaluations, 0.41 s (max generations)".
  std::string brief_report() const;
};

struct PoseFitResult {
  render::HandPose pose;   // camera frame, within the joint limits
  PoseFitSummary summary;
};

class PoseFitter {
 public:
  // `model`: the hand model of the observed side (load_model_or_default); `shape`: the subject's
  // shape (parametric models), nullopt = the model's bind shape. `coarse_model`: renders the
  // hypotheses of the coarse generations (coarse_downscale; render::load_coarse_fitting_model), a
  // mesh of the same skeleton; nullopt = `model` at every level.
  PoseFitter(render::HandModel model, std::optional<render::HandShape> shape, PoseFitOptions options = {},
             std::optional<render::HandModel> coarse_model = std::nullopt);
  ~PoseFitter();
  PoseFitter(const PoseFitter&) = delete;
  PoseFitter& operator=(const PoseFitter&) = delete;

  const PoseFitOptions& options() const { return options_; }
  const std::optional<render::HandShape>& shape() const { return shape_; }
  void set_shape(std::optional<render::HandShape> shape) { shape_ = std::move(shape); }

  // Refines from `seeds` (>= 1, camera frame; outside-limit angles are clamped). Throws Error on a
  // depth image of another size than the camera, no seeds, bad options. One fit at a time per
  // PoseFitter (the per-thread renderers are shared by its calls); use one fitter per concurrent job.
  PoseFitResult fit(const FitTarget& target, const std::vector<render::HandPose>& seeds) const;
  // The same with another swarm size or budget than options().swarm (e.g. a smaller one for
  // tracked frames, annotate fit --track-particles / --track-generations).
  PoseFitResult fit(const FitTarget& target, const std::vector<render::HandPose>& seeds, const SwarmOptions& swarm) const;

  // E(q) and its terms at one pose (the objective the swarm minimises, on the same downscaled window
  // camera); ray cast, with the renderers' BVH as the last fit left it (the first call builds it
  // for `pose`).
  EnergyTerms energy(const FitTarget& target, const render::HandPose& pose) const;

 private:
  class Impl;
  render::HandModel model_;
  std::optional<render::HandModel> coarse_model_;
  std::optional<render::HandShape> shape_;
  PoseFitOptions options_;
  std::unique_ptr<Impl> impl_;  // per-thread renderers
};

}  // namespace handforge::annotator
