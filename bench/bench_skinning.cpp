// Linear blend skinning of the default hand mesh, per pose (issue goal: <= 100 us on one core).
//   build/release/bench/bench_skinning [--benchmark_filter=...]
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "render/hand/default_model.h"
#include "render/hand/postures.h"
#include "render/hand/skinning.h"

namespace {

using namespace handforge::render;

const HandModel& model() {
  static const HandModel m = load_model_or_default("", Side::kRight);
  return m;
}

// Forward kinematics + skinning matrices + LBS for a sequence of different poses, like a renderer
// or a PSO would drive it. Arg: number of threads.
void BM_PoseAndSkin(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, state.range(0));
  const HandModel& m = model();
  const RestSkeleton skeleton = m.skeleton;
  std::vector<HandPose> poses;
  for (const auto& name : posture_names()) poses.push_back(posture(name));
  const Skinner skinner(m.mesh);
  VerticesF out;
  size_t i = 0;
  for (auto _ : state) {
    const PosedSkeleton posed = forward_kinematics(skeleton, poses[i++ % poses.size()]);
    skinner.skin(skin_matrices(m, posed), out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["vertices"] = m.mesh.vertex_count();
  state.counters["triangles"] = m.mesh.triangle_count();
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PoseAndSkin)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->UseRealTime();

// Skinning alone (matrices precomputed, the Skinner prepared once, as a renderer keeps it), one core.
void BM_SkinOnly(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
  const HandModel& m = model();
  const SkinMatrices mats = skin_matrices(m, forward_kinematics(m.skeleton, posture("fist")));
  const Skinner skinner(m.mesh);
  VerticesF out;
  for (auto _ : state) {
    skinner.skin(mats, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_SkinOnly)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
