// Annotator fitting (annotator/fit): one PSO fit of 64 particles x 30 generations at 320x240
// (goal: <= 0.1 s per frame on two cores), a tracked frame's 32 x 15 fit, both with one level and
// coarse to fine, with their accuracy (joint_error_mm) and wall time per hypothesis; the objective
// of one hypothesis at full and reduced resolution, and IK from exact 3D joints.
//   build/release/bench/bench_fit
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <numbers>

#include "annotator/fit/ik_fit.h"
#include "annotator/fit/pose_fitter.h"
#include "core/units.h"
#include "generator/sampling/random.h"
#include "render/hand/default_model.h"
#include "render/hand/joint_limits.h"
#include "render/hand/postures.h"
#include "render/raycast/hand_renderer.h"

namespace {

using namespace handforge;
using namespace handforge::render;
using namespace handforge::annotator;

const HandModel& model() {
  static const HandModel m = load_model_or_default("", Side::kRight);
  return m;
}

// The PSO's hypotheses on the full mesh (false) or on the bundled fitting mesh (true); the observed
// frame is always rendered with the full mesh.
const HandModel& hypothesis_model(bool fitting_mesh) {
  static const HandModel m = load_fitting_model("", Side::kRight, false);
  return fitting_mesh ? m : model();
}

// The coarse generations' mesh: the bundled coarse fitting mesh (true, what annotate fit uses with
// the fitting mesh), or the hypotheses' own (false).
std::optional<HandModel> coarse_model(bool coarse_mesh) {
  return coarse_mesh ? load_coarse_fitting_model(hypothesis_model(true)) : std::nullopt;
}

HandPose truth_pose() {
  HandPose p = posture("point");
  p.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitX()));
  p.translation = {0.01, 0.02, 0.42};
  return p;
}

FitTarget target() {
  HandRenderer renderer(model());
  const HandRenderResult r = renderer.render(truth_pose(), std::nullopt, CameraIntrinsics{});
  FitTarget t;
  t.depth = r.image.depth.clone();
  t.camera = CameraIntrinsics{};
  for (int j = 0; j < kJointCount; ++j) {
    if (r.visible[j])
      t.joints_xyz[j] = r.joints[j];
    else
      t.joints_uv[j] = r.uvd[j].head<2>();
  }
  return t;
}

HandPose perturbed(uint64_t seed) {
  generator::Rng rng(seed);
  HandPose q = truth_pose();
  for (int a = 0; a < kCoreAngleCount; ++a) q.angles[a] += rng.normal(0.0, 8.0 * kDeg);
  q.translation += Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()) * 0.008;
  return clamp_to_limits(q);
}

// range(0): downscale factor; range(1): fitting mesh.
void BM_FitObjective(benchmark::State& state) {
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  PoseFitOptions o;
  o.downscale = static_cast<int>(state.range(0));
  const PoseFitter fitter(hypothesis_model(state.range(1) != 0), std::nullopt, o);
  const FitTarget t = target();
  int i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(fitter.energy(t, perturbed(i++ % 16)).total);
}
BENCHMARK(BM_FitObjective)
    ->ArgNames({"downscale", "fitting_mesh"})
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({4, 0})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Unit(benchmark::kMicrosecond);

// Mean distance of the fit's 21 joints to the truth's, mm: the fit's accuracy on this frame.
double joint_error_mm(const HandPose& fit, const HandPose& truth) {
  const RestSkeleton s = model().skeleton_for(std::nullopt);
  const auto a = forward_kinematics(s, fit).joints, b = forward_kinematics(s, truth).joints;
  double e = 0;
  for (int j = 0; j < kJointCount; ++j) e += (a[j] - b[j]).norm();
  return 1000.0 * e / kJointCount;
}

// The counters of a fit: its energy and accuracy, and its wall time per hypothesis (every cost of
// the swarm included) in us.
void report_fit(benchmark::State& state, const PoseFitResult& r, const HandPose& truth) {
  state.counters["energy"] = r.summary.best.total;
  state.counters["joint_error_mm"] = joint_error_mm(r.pose, truth);
  state.counters["us_per_hypothesis"] = 1e6 * r.summary.seconds / static_cast<double>(r.summary.evaluations);
}

// range(0): threads; range(1): fitting mesh; range(2): coarse_downscale (2 = one level, 4 = coarse to
// fine, PoseFitOptions); range(3): the coarse fitting mesh for the coarse generations; range(4):
// hypotheses rasterized (1, the default) or ray cast (0).
void BM_PsoFit64x30(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, state.range(0));
  PoseFitOptions o;
  o.coarse_downscale = static_cast<int>(state.range(2));
  o.rasterize = state.range(4) != 0;
  const PoseFitter fitter(hypothesis_model(state.range(1) != 0), std::nullopt, o, coarse_model(state.range(3) != 0));
  const FitTarget t = target();
  PoseFitResult r;
  for (auto _ : state) r = fitter.fit(t, {perturbed(1), perturbed(2)});
  report_fit(state, r, truth_pose());
}
BENCHMARK(BM_PsoFit64x30)
    ->ArgNames({"threads", "fitting_mesh", "coarse_downscale", "coarse_mesh", "raster"})
    ->Args({1, 0, 2, 0, 0})
    ->Args({2, 0, 2, 0, 0})
    ->Args({1, 1, 2, 0, 0})
    ->Args({2, 1, 2, 0, 0})
    ->Args({1, 1, 4, 0, 0})
    ->Args({2, 1, 4, 0, 0})
    ->Args({1, 1, 4, 1, 0})
    ->Args({2, 1, 4, 1, 0})
    ->Args({1, 1, 4, 1, 1})
    ->Args({2, 1, 4, 1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// A tracked frame (annotate fit --track, frames without clicks of their own): no click terms, the
// previous frame's fit as the seed and the temporal term, the tracked frames' 32 x 15 swarm on the
// fitting mesh. range(0): threads; range(1): coarse_downscale; range(2): the coarse fitting mesh;
// range(3): rasterized (1) or ray cast (0).
void BM_PsoFitTracked32x15(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, state.range(0));
  PoseFitOptions o;
  o.coarse_downscale = static_cast<int>(state.range(1));
  o.rasterize = state.range(3) != 0;
  o.weights.temporal = 0.05;
  SwarmOptions tracked = o.swarm;
  tracked.particles = 32;
  tracked.generations = 15;
  const PoseFitter fitter(hypothesis_model(true), std::nullopt, o, coarse_model(state.range(2) != 0));
  FitTarget t = target();
  t.joints_xyz = {};
  t.joints_uv = {};
  const HandPose previous = perturbed(4);
  t.previous = previous;
  PoseFitResult r;
  for (auto _ : state) r = fitter.fit(t, {previous}, tracked);
  report_fit(state, r, truth_pose());
}
BENCHMARK(BM_PsoFitTracked32x15)
    ->ArgNames({"threads", "coarse_downscale", "coarse_mesh", "raster"})
    ->Args({1, 2, 0, 0})
    ->Args({2, 2, 0, 0})
    ->Args({1, 4, 0, 0})
    ->Args({2, 4, 0, 0})
    ->Args({1, 4, 1, 0})
    ->Args({2, 4, 1, 0})
    ->Args({1, 4, 1, 1})
    ->Args({2, 4, 1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_IkExactJoints(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
  const RestSkeleton skeleton = make_rest_skeleton({});
  const auto joints = forward_kinematics(skeleton, perturbed(3)).joints;
  IkTarget t;
  for (int j = 0; j < kJointCount; ++j) t.joints[j] = joints[j];
  double err = 0;
  for (auto _ : state) err = fit_ik(t, HandShape{}).summary.mean_error_m;
  state.counters["mean_error_mm"] = err * 1000;
}
BENCHMARK(BM_IkExactJoints)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
