// The render loop per frame: pose -> FK -> skin -> BVH refit -> camera rays -> labels, one core,
// varying poses (goal: >= 500 frames/s at 320x240 with the ~20K-triangle default
// mesh), against the naive baseline (full BVH rebuild, every pixel, one rtcIntersect1 per ray).
//   build/<dir>/bench/bench_render [--benchmark_filter=...]
// Uses the default model when assets/models/default_hand.glb (or $HANDFORGE_MODEL) loads, else a
// synthetic 20 736-triangle capsule hand of the reference size (primitive_meshes.h).
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <array>
#include <cmath>
#include <iostream>
#include <optional>

#include "core/error.h"
#include "render/bench/render_benchmark.h"
#include "render/hand/default_model.h"
#include "render/hand/skinning.h"
#include "render/noise/apply_noise.h"
#include "render/raycast/coverage.h"
#include "render/raycast/hand_renderer.h"
#include "render/raycast/primitive_meshes.h"
#include "render/raycast/renderer.h"

namespace {

using namespace handforge;
using namespace handforge::render;

const HandModel& model() {
  static const HandModel m = [] {
    try {
      return load_model_or_default("", Side::kRight);
    } catch (const Error& e) {
      std::cerr << "bench_render: " << e.what() << "; using the synthetic capsule hand\n";
      return make_capsule_hand_model();
    }
  }();
  return m;
}

CameraIntrinsics camera_of(int width) {
  return width == 320 ? CameraIntrinsics{320, 240, 240.99, 240.96, 160.0, 120.0}
                      : CameraIntrinsics{640, 480, 588.03, 587.07, 320.0, 240.0};
}

constexpr int kPoseCount = 64;
const std::vector<HandPose>& poses() {
  // Palm centre at 0.4 .. 0.6 m, varying articulation and view (render_benchmark.h).
  static const std::vector<HandPose> p = [] {
    std::vector<HandPose> out;
    for (int i = 0; i < kPoseCount; ++i) out.push_back(benchmark_pose(i, 0.4 + 0.2 * (i % 5) / 4.0));
    return out;
  }();
  return p;
}

// Benchmark argument "mode": kTiles for 4x4 tile packets, else 1 + the RowMode (the benchmark names
// of docs/PERFORMANCE.md: mode:0 tiles, 1 packet8, 2 packet16, 3 stream, 4 single).
constexpr int kTiles = 0;
constexpr int mode_arg(RowMode mode) { return 1 + static_cast<int>(mode); }
std::optional<RowMode> row_mode_of(int64_t arg) {
  return arg == kTiles ? std::nullopt : std::optional<RowMode>(static_cast<RowMode>(arg - 1));
}

void set_counters(benchmark::State& state, long cast_pixels) {
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["rays/frame"] = static_cast<double>(cast_pixels) / std::max<int64_t>(1, state.iterations());
  state.counters["triangles"] = model().mesh.triangle_count();
}

// The whole frame through HandRenderer. Args: image width (320 / 640), trace mode.
void BM_RenderFrame(benchmark::State& state) {
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const CameraIntrinsics camera = camera_of(static_cast<int>(state.range(0)));
  HandRenderer renderer(model());
  HandRenderOptions options;
  options.render.row_mode = row_mode_of(state.range(1));
  renderer.render(poses()[0], std::nullopt, camera, options);  // builds the BVH once
  long cast = 0;
  size_t i = 0;
  for (auto _ : state) {
    const HandRenderResult r = renderer.render(poses()[i++ % poses().size()], std::nullopt, camera, options);
    cast += r.image.cast_pixels;
    benchmark::DoNotOptimize(r.image.depth.data);
  }
  set_counters(state, cast);
}
BENCHMARK(BM_RenderFrame)
    ->ArgNames({"width", "mode"})
    ->Args({320, kTiles})
    ->Args({320, mode_arg(RowMode::kPacket8)})
    ->Args({320, mode_arg(RowMode::kPacket16)})
    ->Args({320, mode_arg(RowMode::kStream)})
    ->Args({320, mode_arg(RowMode::kSingle)})
    ->Args({640, kTiles})
    ->Args({640, mode_arg(RowMode::kPacket8)})
    ->Args({640, mode_arg(RowMode::kStream)})
    ->Unit(benchmark::kMicrosecond);

// Naive baseline: full BVH rebuild every frame, every pixel cast, single rays (rtcIntersect1).
void BM_RenderNaive(benchmark::State& state) {
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const CameraIntrinsics camera = camera_of(static_cast<int>(state.range(0)));
  HandRenderer renderer(model());
  renderer.ray_caster().set_refit(false);
  HandRenderOptions options;
  options.render.cull_to_bounds = false;
  options.render.row_mode = RowMode::kSingle;
  long cast = 0;
  size_t i = 0;
  for (auto _ : state) {
    const HandRenderResult r = renderer.render(poses()[i++ % poses().size()], std::nullopt, camera, options);
    cast += r.image.cast_pixels;
    benchmark::DoNotOptimize(r.image.depth.data);
  }
  set_counters(state, cast);
}
BENCHMARK(BM_RenderNaive)->ArgName("width")->Arg(320)->Arg(640)->Unit(benchmark::kMicrosecond);

// The pieces of one frame, to see where the time goes.
void BM_PoseAndSkin(benchmark::State& state) {
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const Skinner skinner(model().mesh);
  VerticesF v;
  size_t i = 0;
  for (auto _ : state) {
    const PosedSkeleton posed = forward_kinematics(model().skeleton, poses()[i++ % poses().size()]);
    skinner.skin(skin_matrices(model(), posed), v);
    benchmark::DoNotOptimize(v.data());
  }
}
BENCHMARK(BM_PoseAndSkin)->Unit(benchmark::kMicrosecond);

// Vertex update + commit, refit (arg 1) or full rebuild (arg 0).
void BM_BvhUpdate(benchmark::State& state) {
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  std::vector<VerticesF> posed;
  for (int k = 0; k < 8; ++k) posed.push_back(pose_mesh(model(), poses()[k]));
  RayCaster caster;
  caster.set_refit(state.range(0) != 0);
  caster.set_amodal_queries(state.range(1) != 0);
  caster.set_mesh(GeometryRole::kHand, posed[0], model().mesh.triangles, model().mesh.triangle_part);
  size_t i = 0;
  for (auto _ : state) caster.update_vertices(GeometryRole::kHand, posed[i++ % posed.size()]);
}
// amodal:1 also commits the amodal masks' scene (RayCaster::set_amodal_queries): what a generated
// frame with amodal masks pays for the second scene.
BENCHMARK(BM_BvhUpdate)->ArgNames({"refit", "amodal"})->Args({1, 0})->Args({1, 1})->Args({0, 0})->Unit(benchmark::kMicrosecond);

// Coverage of the posed default mesh (the exact culling of HandRenderer), 320x240, one core.
void BM_Coverage(benchmark::State& state) {
  std::vector<VerticesF> posed;
  for (int k = 0; k < 8; ++k) posed.push_back(pose_mesh(model(), poses()[k]));
  const CameraIntrinsics camera = camera_of(320);
  Coverage coverage(camera);
  size_t i = 0;
  for (auto _ : state) {
    coverage.reset(camera);
    coverage.add(posed[i++ % posed.size()], model().mesh.triangles);
    benchmark::DoNotOptimize(coverage.mask().data);
  }
}
BENCHMARK(BM_Coverage)->Unit(benchmark::kMicrosecond);

// Rays only (culled box, 320x240) against a fixed pose. Args: trace mode, refit-quality BVH (1) or
// a full-quality build (0).
void BM_RaysOnly(benchmark::State& state) {
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  RayCaster caster;
  caster.set_refit(state.range(1) != 0);
  caster.set_mesh(GeometryRole::kHand, pose_mesh(model(), poses()[3]), model().mesh.triangles,
                  model().mesh.triangle_part);
  RenderOptions options;
  options.row_mode = row_mode_of(state.range(0));
  const CameraIntrinsics camera = camera_of(320);
  long cast = 0;
  for (auto _ : state) {
    const RenderOutput out = handforge::render::render(caster, camera, options);
    cast += out.cast_pixels;
    benchmark::DoNotOptimize(out.depth.data);
  }
  set_counters(state, cast);
}
BENCHMARK(BM_RaysOnly)
    ->ArgNames({"mode", "refit"})
    ->Args({kTiles, 1})
    ->Args({mode_arg(RowMode::kPacket8), 1})
    ->Args({mode_arg(RowMode::kPacket16), 1})
    ->Args({mode_arg(RowMode::kStream), 1})
    ->Args({mode_arg(RowMode::kSingle), 1})
    ->Args({kTiles, 0})
    ->Args({mode_arg(RowMode::kSingle), 0})
    ->Unit(benchmark::kMicrosecond);

// The Embree limit probe's mesh (shared/tools/embree_probe_roi.cpp, R = 25, S = 26): 16 straight
// cylinders of radius 9 mm and length 40 mm on a 4 x 4 grid 0.1 m wide at z = 0.4 m, 20,000
// triangles, one label.
void probe_cylinders(VerticesF& vertices, TrianglesI& triangles) {
  constexpr int kAround = 25, kAlong = 26, kCylinders = 16;
  vertices.resize(kCylinders * kAround * kAlong, 3);
  triangles.resize(kCylinders * (kAlong - 1) * kAround * 2, 3);
  int vi = 0, ti = 0;
  for (int c = 0; c < kCylinders; ++c) {
    const float cx = -0.05f + 0.1f * static_cast<float>(c % 4) / 3, cy = -0.05f + 0.1f * static_cast<float>(c / 4) / 3;
    const int first = vi;
    for (int s = 0; s < kAlong; ++s)
      for (int r = 0; r < kAround; ++r, ++vi) {
        const float a = 2.0f * static_cast<float>(M_PI) * static_cast<float>(r) / kAround;
        vertices.row(vi) << cx + 0.009f * std::cos(a), cy + 0.04f * static_cast<float>(s) / kAlong, 0.40f + 0.009f * std::sin(a);
      }
    for (int s = 0; s < kAlong - 1; ++s)
      for (int r = 0; r < kAround; ++r) {
        const int a = first + s * kAround + r, b = first + s * kAround + (r + 1) % kAround;
        triangles.row(ti++) << a, b, a + kAround;
        triangles.row(ti++) << b, b + kAround, a + kAround;
      }
  }
}

// The rays of the primary render alone, as the limit probe casts them: 4x4 tile packets over the
// projected box, each hit only counted, no image written. Arg mesh: 0 = the default hand (the pose
// of BM_RaysOnly), 1 = the probe's cylinders. Separates the mesh's share of a ray's cost from the
// renderer's per-hit stores (docs/PERFORMANCE.md, "The renderer against the Embree limit probe").
void BM_TileRays(benchmark::State& state) {
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  VerticesF vertices;
  TrianglesI triangles;
  std::vector<uint8_t> labels;
  if (state.range(0) == 0) {
    vertices = pose_mesh(model(), poses()[3]);
    triangles = model().mesh.triangles;
    labels = model().mesh.triangle_part;
  } else {
    probe_cylinders(vertices, triangles);
    labels.assign(triangles.rows(), 1);
  }
  RayCaster caster;
  caster.set_mesh(GeometryRole::kHand, vertices, triangles, labels);
  const CameraIntrinsics camera = camera_of(320);
  const PixelRays rays(camera, kTileSize - 1);
  const cv::Rect box = projected_box(camera, caster.bounds(), 2);
  std::array<RayHit, kTileLanes> hits;
  long cast = 0, hit = 0;
  for (auto _ : state)
    for (int v = box.y; v < box.y + box.height; v += kTileSize)
      for (int u = box.x; u < box.x + box.width; u += kTileSize) {
        caster.trace_tile(rays, u, v, 0xFFFF, hits);
        cast += kTileLanes;
        for (const RayHit& h : hits) hit += h.label != 0;
      }
  // Seconds of CPU per ray, printed with an SI prefix (80n = 80 ns).
  state.counters["s/ray"] = benchmark::Counter(static_cast<double>(cast), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["rays/frame"] = static_cast<double>(cast) / std::max<int64_t>(1, state.iterations());
  state.counters["hits/frame"] = static_cast<double>(hit) / std::max<int64_t>(1, state.iterations());
  state.counters["triangles"] = static_cast<double>(triangles.rows());
}
BENCHMARK(BM_TileRays)->ArgName("mesh")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The sensor noise of one generated frame (goal: generation >= 400 frames/s with noise), one
// core, on the renders of BM_RenderFrame. Args: noise kind (1 = structured light, 2 = time of
// flight, noise_model.h), scene (0 = hand alone, 1 = forearm + background plane at 0.8 m), sub-rays
// (time of flight: 0 = only those facing an edge, the default; 1 = all, TofParams::cast_all_subrays).
// Counter edge_px: depth-edge pixels per frame (time of flight casts up to supersample^2 - 1 rays at each).
void BM_NoiseFrame(benchmark::State& state) {
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const CameraIntrinsics camera = camera_of(320);
  NoiseModel noise;
  noise.kind = static_cast<NoiseKind>(state.range(0));
  noise.tof.cast_all_subrays = state.range(2) != 0;
  HandRenderer renderer(model());
  HandRenderOptions options;
  options.render.threads = 1;
  const NoiseInputs needs = noise.needs();
  options.render.normals = needs.normals;
  options.noise_queries = needs.occluder_extents;
  if (state.range(1) != 0) {
    options.background_depth_m = 0.8;
    options.forearm = ForearmParams{0.25, 10.0, 0.0};
  }
  std::vector<HandRenderResult> frames;
  for (int k = 0; k < 8; ++k) frames.push_back(renderer.render(poses()[k], std::nullopt, camera, options));
  long edge_px = 0;
  for (const HandRenderResult& f : frames) edge_px += cv::countNonZero(depth_edge_mask(f.image.depth, 0.015));
  size_t i = 0;
  for (auto _ : state) {
    // The scene query answers for the last render: render the frame again untimed.
    state.PauseTiming();
    const HandRenderResult r = renderer.render(poses()[i % 8], std::nullopt, camera, options);
    state.ResumeTiming();
    const cv::Mat1f noisy = apply_noise(noise, camera, r.image.depth, r.image.labels, r.image.normals,
                                        &renderer.scene(), 1, i++);
    benchmark::DoNotOptimize(noisy.data);
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["edge_px"] = static_cast<double>(edge_px) / 8.0;
}
BENCHMARK(BM_NoiseFrame)
    ->ArgNames({"kind", "scene", "all_subrays"})
    ->Args({static_cast<int>(NoiseKind::kStructuredLight), 0, 0})
    ->Args({static_cast<int>(NoiseKind::kStructuredLight), 1, 0})
    ->Args({static_cast<int>(NoiseKind::kTimeOfFlight), 0, 0})
    ->Args({static_cast<int>(NoiseKind::kTimeOfFlight), 1, 0})
    ->Args({static_cast<int>(NoiseKind::kTimeOfFlight), 0, 1})
    ->Args({static_cast<int>(NoiseKind::kTimeOfFlight), 1, 1})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
