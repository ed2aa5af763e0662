// Annotator fitting (annotator/fit): one PSO fit of 64 particles x 30 generations at 320x240
// (goal: <= 0.5 s per frame on two cores), a tracked frame's 32 x 15 fit, the objective of
// one hypothesis at full and reduced resolution, and IK from exact 3D joints.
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

// range(0): threads; range(1): fitting mesh.
void BM_PsoFit64x30(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, state.range(0));
  const PoseFitter fitter(hypothesis_model(state.range(1) != 0), std::nullopt, PoseFitOptions{});
  const FitTarget t = target();
  double energy = 0;
  for (auto _ : state) energy = fitter.fit(t, {perturbed(1), perturbed(2)}).summary.best.total;
  state.counters["energy"] = energy;
}
BENCHMARK(BM_PsoFit64x30)
    ->ArgNames({"threads", "fitting_mesh"})
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// A tracked frame (annotate fit --track, frames without clicks of their own): no click terms, the
// previous frame's fit as the seed and the temporal term, the tracked frames' 32 x 15 swarm on the
// fitting mesh. range(0): threads.
void BM_PsoFitTracked32x15(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, state.range(0));
  PoseFitOptions o;
  o.weights.temporal = 0.05;
  SwarmOptions tracked = o.swarm;
  tracked.particles = 32;
  tracked.generations = 15;
  const PoseFitter fitter(hypothesis_model(true), std::nullopt, o);
  FitTarget t = target();
  t.joints_xyz = {};
  t.joints_uv = {};
  const HandPose previous = perturbed(4);
  t.previous = previous;
  double energy = 0;
  for (auto _ : state) energy = fitter.fit(t, {previous}, tracked).summary.best.total;
  state.counters["energy"] = energy;
}
BENCHMARK(BM_PsoFitTracked32x15)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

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
