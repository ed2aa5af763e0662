// Pose database (generator/posedb): building 65,536 poses and exact masked kNN queries under a
// similarity transform (goals: build <= 5 s, masked exact query <= 2 ms on two cores).
//   build/release/bench/bench_posedb
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "generator/posedb/pose_database_build.h"
#include "generator/sampling/random.h"
#include "render/hand/kinematics.h"
#include "render/hand/postures.h"

namespace {

using namespace handforge;
using namespace handforge::generator;

const PoseDatabase& database() {
  static const PoseDatabase db = [] {
    PoseDatabaseOptions o;
    o.count = 65536;
    return build_pose_database(o);
  }();
  return db;
}

// Observations: perturbed named postures under random similarity transforms (not database poses).
std::vector<JointArray> observations(int n) {
  std::vector<JointArray> out;
  Rng rng(99);
  const auto names = render::posture_names();
  const render::RestSkeleton skeleton = render::make_rest_skeleton({.hand_length = 0.2, .hand_width = 0.09});
  for (int i = 0; i < n; ++i) {
    render::HandPose pose = render::posture(names[i % names.size()]);
    for (int a = 0; a < render::kCoreAngleCount; ++a) pose.angles[a] += rng.normal(0.0, 0.08);
    pose.rotation = Eigen::Quaterniond(rng.normal(), rng.normal(), rng.normal(), rng.normal()).normalized();
    pose.translation = {0.0, 0.0, 0.45};
    JointArray j = render::forward_kinematics(skeleton, pose).joints;
    for (auto& p : j) p += Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()) * 0.003;
    out.push_back(j);
  }
  return out;
}

void BM_PosedbBuild65536(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, state.range(0));
  PoseDatabaseOptions o;
  o.count = 65536;
  for (auto _ : state) benchmark::DoNotOptimize(build_pose_database(o).size());
  state.counters["poses/s"] = benchmark::Counter(65536.0 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PosedbBuild65536)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

// range(0): threads; range(1): joints in the mask (21 = all; 11 = the palm + index + thumb; 6).
void BM_PosedbQuery(benchmark::State& state) {
  const PoseDatabase& db = database();
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, state.range(0));
  const JointMask masks[] = {kAllJoints, 0x0003F3F /* wrist, thumb, index, middle MCP+PIP */, 0x0111111 /* wrist + five tips */};
  const JointMask mask = state.range(1) == 21 ? masks[0] : state.range(1) == 11 ? masks[1] : masks[2];
  const auto obs = observations(64);
  PoseQueryOptions o;
  o.k = static_cast<int>(state.range(2));
  int i = 0;
  double verified = 0;
  for (auto _ : state) {
    PoseQueryStats stats;
    benchmark::DoNotOptimize(db.nearest(obs[i++ % obs.size()], mask, o, &stats));
    verified += double(stats.verified);
  }
  state.counters["joints"] = mask_count(mask);
  state.counters["verified"] = verified / std::max<double>(1.0, double(state.iterations()));
}
BENCHMARK(BM_PosedbQuery)
    ->ArgsProduct({{1, 2}, {21, 11, 6}, {1, 16}})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
