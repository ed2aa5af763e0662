// Embree 3 behind the RayCaster pimpl: the whole Embree API use of handforge is in this file
// (pattern of Embree's tutorials/minimal and Open3D's RaycastingScene).
#include "render/raycast/ray_caster.h"

#include <embree3/rtcore.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>

#include "core/error.h"
#include "render/raycast/quad_pairing.h"

namespace handforge::render {

namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();

// Per coordinate min and max of n vertices (x y z interleaved), of their directions x / z, y / z,
// and whether every coordinate is finite (the others are then meaningless).
struct VertexExtent {
  float lo[3] = {kInfinity, kInfinity, kInfinity}, hi[3] = {-kInfinity, -kInfinity, -kInfinity};
  float view_lo[2] = {kInfinity, kInfinity}, view_hi[2] = {-kInfinity, -kInfinity};
  bool finite = true;

  void add(float x, float y, float z) {
    finite = finite && std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
    const float p[3] = {x, y, z}, d[2] = {x / z, y / z};
    for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], p[c]), hi[c] = std::max(hi[c], p[c]);
    for (int c = 0; c < 2; ++c) view_lo[c] = std::min(view_lo[c], d[c]), view_hi[c] = std::max(view_hi[c], d[c]);
  }
};

#if defined(__SSE2__)
float lane_min(__m128 v) {
  v = _mm_min_ps(v, _mm_shuffle_ps(v, v, _MM_SHUFFLE(1, 0, 3, 2)));
  return _mm_cvtss_f32(_mm_min_ps(v, _mm_shuffle_ps(v, v, _MM_SHUFFLE(2, 3, 0, 1))));
}
float lane_max(__m128 v) {
  v = _mm_max_ps(v, _mm_shuffle_ps(v, v, _MM_SHUFFLE(1, 0, 3, 2)));
  return _mm_cvtss_f32(_mm_max_ps(v, _mm_shuffle_ps(v, v, _MM_SHUFFLE(2, 3, 0, 1))));
}
#endif

// Four vertices at a time in SSE2 (three loads of x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3 shuffled
// into x, y and z of four lanes, two divisions for eight directions; a coordinate is not finite
// when its exponent bits are all set), the rest one at a time. The result does not depend on the
// grouping: minima and maxima of the same values.
VertexExtent vertex_extent(const float* xyz, size_t n) {
  VertexExtent e;
  size_t i = 0;
#if defined(__SSE2__)
  const __m128 inf = _mm_set1_ps(kInfinity), minus_inf = _mm_set1_ps(-kInfinity);
  __m128 lo[3] = {inf, inf, inf}, hi[3] = {minus_inf, minus_inf, minus_inf};
  __m128 view_lo[2] = {inf, inf}, view_hi[2] = {minus_inf, minus_inf};
  const __m128i exponent = _mm_set1_epi32(0x7f800000);
  __m128i special = _mm_setzero_si128();
  for (; i + 4 <= n; i += 4) {
    const __m128 a = _mm_loadu_ps(xyz + 3 * i), b = _mm_loadu_ps(xyz + 3 * i + 4), c = _mm_loadu_ps(xyz + 3 * i + 8);
    for (const __m128 abc : {a, b, c})
      special = _mm_or_si128(special, _mm_cmpeq_epi32(_mm_and_si128(_mm_castps_si128(abc), exponent), exponent));
    const __m128 p = _mm_shuffle_ps(a, b, _MM_SHUFFLE(1, 0, 3, 0));  // x0 x1 y1 z1
    const __m128 r = _mm_shuffle_ps(b, c, _MM_SHUFFLE(1, 0, 3, 2));  // x2 y2 z2 x3
    const __m128 x = _mm_shuffle_ps(p, r, _MM_SHUFFLE(3, 0, 1, 0));
    const __m128 y = _mm_shuffle_ps(_mm_shuffle_ps(a, p, _MM_SHUFFLE(2, 2, 1, 1)),
                                    _mm_shuffle_ps(r, c, _MM_SHUFFLE(2, 2, 1, 1)), _MM_SHUFFLE(2, 0, 2, 0));
    const __m128 z = _mm_shuffle_ps(_mm_shuffle_ps(a, p, _MM_SHUFFLE(3, 3, 2, 2)),
                                    _mm_shuffle_ps(r, c, _MM_SHUFFLE(3, 3, 2, 2)), _MM_SHUFFLE(2, 0, 2, 0));
    const __m128 coordinate[3] = {x, y, z}, direction[2] = {_mm_div_ps(x, z), _mm_div_ps(y, z)};
    for (int k = 0; k < 3; ++k) lo[k] = _mm_min_ps(lo[k], coordinate[k]), hi[k] = _mm_max_ps(hi[k], coordinate[k]);
    for (int k = 0; k < 2; ++k)
      view_lo[k] = _mm_min_ps(view_lo[k], direction[k]), view_hi[k] = _mm_max_ps(view_hi[k], direction[k]);
  }
  for (int k = 0; k < 3; ++k) e.lo[k] = lane_min(lo[k]), e.hi[k] = lane_max(hi[k]);
  for (int k = 0; k < 2; ++k) e.view_lo[k] = lane_min(view_lo[k]), e.view_hi[k] = lane_max(view_hi[k]);
  e.finite = _mm_movemask_epi8(special) == 0;
#endif
  for (; i < n; ++i) e.add(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  return e;
}

uint8_t default_label(GeometryRole role) {
  return role == GeometryRole::kForearm ? static_cast<uint8_t>(kPartForearm) : kLabelSceneObject;
}

const char* role_name(GeometryRole role) {
  switch (role) {
    case GeometryRole::kHand: return "hand";
    case GeometryRole::kForearm: return "forearm";
    case GeometryRole::kScene: return "scene";
    case GeometryRole::kClutter: return "clutter";
  }
  return "?";
}

const char* embree_error_name(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE: return "no error";
    case RTC_ERROR_UNKNOWN: return "unknown error";
    case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU: return "unsupported CPU";
    case RTC_ERROR_CANCELLED: return "cancelled";
  }
  return "unknown error";
}

}  // namespace

// One geometry of the scene (outside the anonymous namespace because RayCaster::Impl holds it).
// Vertex and index buffers are ours and shared with Embree
// (rtcSetSharedGeometryBuffer): a per-frame vertex update is a copy into `vertices` plus
// rtcUpdateGeometryBuffer, with no Embree allocation.
struct GeometrySlot {
  RTCGeometry geometry = nullptr;
  // 3 floats per vertex plus one float of padding: Embree reads vertices with 16-byte loads, so
  // the last vertex needs 4 readable bytes after it (rtcSetSharedGeometryBuffer documentation).
  std::vector<float> vertices;
  std::vector<uint32_t> indices;  // 3 per triangle, as set_mesh was given them
  std::vector<uint8_t> labels;    // 1 per triangle
  QuadMesh quads;                 // what Embree traces: the triangles paired (quad_pairing.h)
  Eigen::AlignedBox3f bounds;
  Eigen::AlignedBox2f view;  // of the directions (x / z, y / z); valid when in_front
  bool in_front = false;     // every vertex at z >= RayCaster::kMinViewDepth
  int vertex_count = 0;
  // clear() disables the geometry instead of releasing it: the generator's forearm and background
  // come and go from frame to frame with the same triangles, and re-enabling keeps their BVH to refit.
  bool enabled = false;
};

namespace {

// The context of RayCaster::trace_tile_labels: Embree hands the filter its address, so the filter
// reaches the slots' labels and the lanes' label bits through it (base must stay the first member).
struct LabelGatherContext {
  RTCIntersectContext base;
  const std::array<GeometrySlot, kGeometryRoleCount>* slots;
  uint32_t* bits;  // kTileLanes, indexed by ray id (= lane)
};

// Occlusion filter of every geometry (called by rtcOccluded only, never by the primary trace):
// records the label of each hit and rejects it, so the ray goes on to its next crossing. A triangle
// reported twice sets its bit twice, which changes nothing.
void gather_labels(const RTCFilterFunctionNArguments* args) {
  const auto* context = reinterpret_cast<const LabelGatherContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const unsigned lane = RTCRayN_id(args->ray, args->N, i);
    const unsigned geometry = RTCHitN_geomID(args->hit, args->N, i);
    const uint8_t label = (*context->slots)[geometry].quads.labels[RTCHitN_primID(args->hit, args->N, i)];
    if (label <= 32) context->bits[lane] |= 1u << (label - 1);
    args->valid[i] = 0;
  }
}

}  // namespace

struct RayCaster::Impl {
  RTCDevice device = nullptr;
  // Two scenes over the same geometries (one RTCGeometry attached to both, its vertex buffer shared):
  // `scene` with Embree's watertight triangle test for every first-hit ray (camera rays, noise
  // queries), `amodal_scene` with the fast test for the amodal masks' occlusion queries, built only
  // while set_amodal_queries(true) (docs/rendering.md, "The ray caster's two scenes").
  RTCScene scene = nullptr;
  RTCScene amodal_scene = nullptr;
  std::array<GeometrySlot, kGeometryRoleCount> slots;
  bool refit = true;
  std::mutex error_mutex;
  std::string error_message;  // the last message of Embree's error callback

  Impl() {
    device = rtcNewDevice(nullptr);
    if (!device)
      throw Error(std::string("embree: cannot create a device: ") +
                  embree_error_name(rtcGetDeviceError(nullptr)));
    rtcSetDeviceErrorFunction(device, &Impl::on_error, this);
    // ROBUST selects Embree's watertight (Pluecker) triangle test: on the hand's connected mesh of
    // 1-3 px triangles a camera ray costs 20-30 % less than with the fast test, and no ray slips
    // between two triangles through their shared edge (docs/PERFORMANCE.md, "The renderer against
    // the Embree limit probe").
    scene = new_scene(RTC_SCENE_FLAG_ROBUST);
  }

  // A dynamic scene with low build quality: the top level over <= 4 geometries is rebuilt at every
  // commit, so it should be cheap; the geometries below it are refit (RTC_BUILD_QUALITY_REFIT;
  // Embree refits only in a DYNAMIC scene). Not COMPACT: the leaves copy their quads' corners, which
  // the refit rewrites, but rays read them without an indirection; with quads (half the primitives
  // of triangles) that is cheaper per frame than COMPACT's indexed leaves (docs/PERFORMANCE.md).
  RTCScene new_scene(RTCSceneFlags test) {
    RTCScene s = rtcNewScene(device);
    check("rtcNewScene");
    rtcSetSceneFlags(s, static_cast<RTCSceneFlags>(RTC_SCENE_FLAG_DYNAMIC | test));
    rtcSetSceneBuildQuality(s, RTC_BUILD_QUALITY_LOW);
    check("rtcSetSceneFlags");
    return s;
  }

  // The amodal scene over every geometry there is (also the disabled ones, which a later set_mesh
  // re-enables), committed; with the fast triangle test: the occlusion queries' filter rejects every
  // hit, and with the watertight test they took ~45x the CPU (docs/PERFORMANCE.md).
  void build_amodal_scene() {
    amodal_scene = new_scene(RTC_SCENE_FLAG_NONE);
    for (int r = 0; r < kGeometryRoleCount; ++r)
      if (slots[r].geometry) rtcAttachGeometryByID(amodal_scene, slots[r].geometry, static_cast<unsigned>(r));
    check("rtcAttachGeometryByID (amodal scene)");
    rtcCommitScene(amodal_scene);
    check("rtcCommitScene (amodal scene)");
  }

  void release_amodal_scene() {
    if (amodal_scene) rtcReleaseScene(amodal_scene);
    amodal_scene = nullptr;
  }

  ~Impl() {
    for (GeometrySlot& s : slots)
      if (s.geometry) rtcReleaseGeometry(s.geometry);
    release_amodal_scene();
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  static void on_error(void* user, RTCError code, const char* message) {
    auto* self = static_cast<Impl*>(user);
    std::lock_guard<std::mutex> lock(self->error_mutex);
    self->error_message = std::string(embree_error_name(code)) + (message ? std::string(": ") + message : "");
  }

  // Embree reports errors through a callback and a sticky code; turn them into handforge::Error.
  void check(const char* what) {
    const RTCError code = rtcGetDeviceError(device);
    if (code == RTC_ERROR_NONE) return;
    std::string message;
    {
      std::lock_guard<std::mutex> lock(error_mutex);
      message = error_message.empty() ? embree_error_name(code) : error_message;
      error_message.clear();
    }
    throw Error(std::string("embree: ") + what + ": " + message);
  }

  // Every role refits: the forearm and the background plane keep their triangles from frame to
  // frame too (refitting instead of rebuilding the forearm's ~1K triangles halved the generator's
  // forearm stage, 0.48 -> 0.23 ms a frame: docs/PERFORMANCE.md, generation).
  RTCBuildQuality quality() const { return refit ? RTC_BUILD_QUALITY_REFIT : RTC_BUILD_QUALITY_MEDIUM; }

  void release(GeometryRole role) {
    GeometrySlot& s = slots[static_cast<int>(role)];
    if (!s.geometry) return;
    rtcDetachGeometry(scene, static_cast<unsigned>(role));
    if (amodal_scene) rtcDetachGeometry(amodal_scene, static_cast<unsigned>(role));
    rtcReleaseGeometry(s.geometry);
    s = GeometrySlot{};
  }

  // The vertices with their bounds and view bounds (vertex_extent: one pass, a per-frame cost of
  // the refit stage); false, and `s` unchanged, when a coordinate is not finite.
  [[nodiscard]] bool copy_vertices(GeometrySlot& s, const VerticesF& v) {
    const size_t n = static_cast<size_t>(v.rows());
    const VertexExtent e = vertex_extent(v.data(), n);
    if (!e.finite) return false;
    s.vertex_count = static_cast<int>(n);
    s.vertices.resize(3 * n + 1);
    std::copy(v.data(), v.data() + 3 * n, s.vertices.begin());
    s.vertices.back() = 0.0f;
    s.bounds.setEmpty();
    if (n > 0) s.bounds = Eigen::AlignedBox3f(Eigen::Vector3f(e.lo), Eigen::Vector3f(e.hi));
    s.in_front = n > 0 && e.lo[2] >= RayCaster::kMinViewDepth;
    s.view = Eigen::AlignedBox2f(Eigen::Vector2f(e.view_lo), Eigen::Vector2f(e.view_hi));
    return true;
  }

  // Commits both scenes: a geometry attached to two scenes has a BVH in each, and each is refit on
  // its own scene's commit.
  void commit_scene(const char* what) {
    rtcCommitScene(scene);
    if (amodal_scene) rtcCommitScene(amodal_scene);
    check(what);
  }
};

namespace {

void require_finite(const VerticesF& v, GeometryRole role) {
  if (!v.allFinite())
    for (Eigen::Index i = 0; i < v.rows(); ++i)
      if (!v.row(i).allFinite())
        throw Error(std::string("ray caster ") + role_name(role) + " mesh: vertex " +
                    std::to_string(i) + " is not finite, expected finite coordinates in m");
}

void fill_hit(const RTCRayHit& rh, const std::array<GeometrySlot, kGeometryRoleCount>& slots, RayHit& out) {
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
    out = RayHit{};
    return;
  }
  const QuadMesh& quads = slots[rh.hit.geomID].quads;
  out.t = rh.ray.tfar;
  out.triangle = quads.triangle_at(rh.hit.primID, rh.hit.u, rh.hit.v);
  out.role = static_cast<int8_t>(rh.hit.geomID);
  out.label = quads.labels[rh.hit.primID];
  out.normal = {rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z};
}

// Lane `lane` of a packet: the ray o + t d, t in (t_near, t_far).
template <typename Packet>
void init_lane(Packet& p, int lane, const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_near, float t_far) {
  p.ray.org_x[lane] = o.x();
  p.ray.org_y[lane] = o.y();
  p.ray.org_z[lane] = o.z();
  p.ray.dir_x[lane] = d.x();
  p.ray.dir_y[lane] = d.y();
  p.ray.dir_z[lane] = d.z();
  p.ray.tnear[lane] = t_near;
  p.ray.tfar[lane] = t_far;
  p.ray.time[lane] = 0.0f;
  p.ray.mask[lane] = ~0u;
  p.ray.id[lane] = static_cast<unsigned>(lane);
  p.ray.flags[lane] = 0;
  p.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
  p.hit.instID[0][lane] = RTC_INVALID_GEOMETRY_ID;
}

// A camera ray from the origin with direction (dx, dy, 1).
template <typename Packet>
void init_lane(Packet& p, int lane, float dx, float dy) {
  init_lane(p, lane, Eigen::Vector3f::Zero(), Eigen::Vector3f(dx, dy, 1.0f), 0.0f, kInfinity);
}

// The camera rays of the 4x4 tile at (u0, v0) as one packet, lane k = pixel (u0 + k % 4, v0 + k / 4),
// valid where `lanes` has bit k: the same rays as init_lane's. The packet is the calling thread's,
// reused from tile to tile: Embree writes only tfar and the hit of a packet, so the fields every
// camera ray shares are written once per thread, and a tile sets its directions and resets its
// result (setting all 14 fields lane by lane was ~3 % of a frame).
RTCRayHit16& camera_tile(int* valid, const PixelRays& rays, int u0, int v0, uint16_t lanes) {
  struct CameraPacket {
    alignas(64) RTCRayHit16 p;
    CameraPacket() {
      for (int k = 0; k < kTileLanes; ++k) init_lane(p, k, 0.0f, 0.0f);
    }
  };
  thread_local CameraPacket packet;
  RTCRayHit16& p = packet.p;
  float dx[kTileSize], dy[kTileSize];
  for (int i = 0; i < kTileSize; ++i) {
    dx[i] = static_cast<float>(rays.x(u0 + i));
    dy[i] = static_cast<float>(rays.y(v0 + i));
  }
  for (int k = 0; k < kTileLanes; ++k) {
    valid[k] = (lanes >> k) & 1u ? -1 : 0;
    p.ray.dir_x[k] = dx[k % kTileSize];
    p.ray.dir_y[k] = dy[k / kTileSize];
    p.ray.tfar[k] = kInfinity;
    p.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    p.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
  }
  return p;
}

template <typename Packet>
void read_lane(const Packet& p, int lane, const std::array<GeometrySlot, kGeometryRoleCount>& slots, RayHit& o) {
  const unsigned g = p.hit.geomID[lane];
  if (g == RTC_INVALID_GEOMETRY_ID) {
    o = RayHit{};
    return;
  }
  const QuadMesh& quads = slots[g].quads;
  const unsigned quad = p.hit.primID[lane];
  o.t = p.ray.tfar[lane];
  o.triangle = quads.triangle_at(quad, p.hit.u[lane], p.hit.v[lane]);
  o.role = static_cast<int8_t>(g);
  o.label = quads.labels[quad];
  o.normal = {p.hit.Ng_x[lane], p.hit.Ng_y[lane], p.hit.Ng_z[lane]};
}

// A packet of N camera rays along one image row (RTCRayHit8 / RTCRayHit16).
template <int N, typename Packet, void (*Intersect)(const int*, RTCScene, RTCIntersectContext*, Packet*)>
void trace_packets(RTCScene scene, const std::array<GeometrySlot, kGeometryRoleCount>& slots,
                   const PixelRays& rays, int v, int u0, std::span<RayHit> out) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  const auto dir_y = static_cast<float>(rays.y(v));
  const int n = static_cast<int>(out.size());
  for (int k = 0; k < n; k += N) {
    alignas(64) Packet p;
    alignas(64) int valid[N];
    for (int lane = 0; lane < N; ++lane) {
      valid[lane] = k + lane < n ? -1 : 0;
      // Unused lanes repeat the last pixel: defined values, no read beyond the table.
      init_lane(p, lane, static_cast<float>(rays.x(u0 + std::min(k + lane, n - 1))), dir_y);
    }
    Intersect(valid, scene, &context, &p);
    for (int lane = 0; lane < N && k + lane < n; ++lane) read_lane(p, lane, slots, out[k + lane]);
  }
}

void init_ray(RTCRayHit& rh, const Eigen::Vector3f& org, const Eigen::Vector3f& dir, float t_near,
              float t_far) {
  rh.ray.org_x = org.x();
  rh.ray.org_y = org.y();
  rh.ray.org_z = org.z();
  rh.ray.dir_x = dir.x();
  rh.ray.dir_y = dir.y();
  rh.ray.dir_z = dir.z();
  rh.ray.tnear = t_near;
  rh.ray.tfar = t_far;
  rh.ray.time = 0.0f;
  rh.ray.mask = ~0u;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

// Single camera rays along one image row, in chunks of 64: one rtcIntersect1M stream per chunk
// (stream), or one rtcIntersect1 per ray.
void trace_single_rays(RTCScene scene, const std::array<GeometrySlot, kGeometryRoleCount>& slots,
                       const PixelRays& rays, int v, int u0, bool stream, std::span<RayHit> out) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  const auto dir_y = static_cast<float>(rays.y(v));
  const int n = static_cast<int>(out.size());
  constexpr int kChunk = 64;
  RTCRayHit chunk[kChunk];
  for (int k = 0; k < n; k += kChunk) {
    const int m = std::min(kChunk, n - k);
    for (int i = 0; i < m; ++i)
      init_ray(chunk[i], Eigen::Vector3f::Zero(), {static_cast<float>(rays.x(u0 + k + i)), dir_y, 1.0f},
               0.0f, kInfinity);
    if (stream)
      rtcIntersect1M(scene, &context, chunk, static_cast<unsigned>(m), sizeof(RTCRayHit));
    else
      for (int i = 0; i < m; ++i) rtcIntersect1(scene, &context, &chunk[i]);
    for (int i = 0; i < m; ++i) fill_hit(chunk[i], slots, out[k + i]);
  }
}

}  // namespace

RayCaster::RayCaster() : impl_(std::make_unique<Impl>()) {}
RayCaster::~RayCaster() = default;
RayCaster::RayCaster(RayCaster&&) noexcept = default;
RayCaster& RayCaster::operator=(RayCaster&&) noexcept = default;

void RayCaster::set_mesh(GeometryRole role, const VerticesF& vertices, const TrianglesI& triangles,
                         const std::vector<uint8_t>& labels) {
  const int r = static_cast<int>(role);
  const std::string what = std::string("ray caster ") + role_name(role) + " mesh";
  if (triangles.rows() == 0) {
    clear(role);
    return;
  }
  if (!labels.empty() && labels.size() != static_cast<size_t>(triangles.rows()))
    throw Error(what + ": " + std::to_string(labels.size()) + " labels for " +
                std::to_string(triangles.rows()) + " triangles, expected one per triangle");
  if (labels.empty() && role == GeometryRole::kHand)
    throw Error(what + ": no triangle labels, expected one part label per triangle");
  for (size_t i = 0; i < labels.size(); ++i)
    if (labels[i] == 0)
      throw Error(what + ": triangle " + std::to_string(i) + " has label 0, expected 1..255 (0 is background)");
  if (triangles.minCoeff() < 0 || triangles.maxCoeff() >= vertices.rows())
    throw Error(what + ": triangle index out of range, expected 0.." +
                std::to_string(vertices.rows() - 1));
  require_finite(vertices, role);

  std::vector<uint8_t> triangle_labels =
      labels.empty() ? std::vector<uint8_t>(triangles.rows(), default_label(role)) : labels;
  GeometrySlot& s = impl_->slots[r];
  // Same triangles and labels (also of a cleared mesh), so the same quads: refit (or rebuild) in place.
  if (s.geometry && s.vertex_count == vertices.rows() && s.labels == triangle_labels &&
      s.indices.size() == 3 * static_cast<size_t>(triangles.rows()) &&
      std::equal(s.indices.begin(), s.indices.end(), triangles.data(),
                 [](uint32_t a, int32_t b) { return a == static_cast<uint32_t>(b); })) {
    if (!s.enabled) {
      rtcEnableGeometry(s.geometry);
      s.enabled = true;
    }
    update_vertices(role, vertices);
    return;
  }

  impl_->release(role);
  GeometrySlot& slot = impl_->slots[r];
  if (!impl_->copy_vertices(slot, vertices)) require_finite(vertices, role);  // checked before the release
  slot.indices.assign(triangles.data(), triangles.data() + 3 * triangles.rows());
  slot.labels = std::move(triangle_labels);
  slot.quads = pair_into_quads(triangles, slot.labels);

  RTCGeometry g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_QUAD);
  impl_->check("rtcNewGeometry");
  slot.geometry = g;
  slot.enabled = true;
  rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, slot.vertices.data(), 0,
                             3 * sizeof(float), static_cast<size_t>(slot.vertex_count));
  rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4, slot.quads.indices.data(), 0,
                             4 * sizeof(uint32_t), slot.quads.quad_count());
  rtcSetGeometryBuildQuality(g, impl_->quality());
  rtcSetGeometryOccludedFilterFunction(g, &gather_labels);
  rtcCommitGeometry(g);
  rtcAttachGeometryByID(impl_->scene, g, static_cast<unsigned>(r));
  if (impl_->amodal_scene) rtcAttachGeometryByID(impl_->amodal_scene, g, static_cast<unsigned>(r));
  impl_->check("rtcAttachGeometryByID");
  impl_->commit_scene("rtcCommitScene");
}

void RayCaster::update_vertices(GeometryRole role, const VerticesF& vertices) {
  GeometrySlot& s = impl_->slots[static_cast<int>(role)];
  const std::string what = std::string("ray caster ") + role_name(role) + " mesh";
  if (!s.geometry || !s.enabled) throw Error(what + ": no mesh to update, expected set_mesh first");
  if (vertices.rows() != s.vertex_count)
    throw Error(what + ": " + std::to_string(vertices.rows()) + " vertices, expected " +
                std::to_string(s.vertex_count) + " (a new topology needs set_mesh)");
  if (!impl_->copy_vertices(s, vertices)) require_finite(vertices, role);  // throws, naming the vertex
  // REFIT quality: Embree keeps the tree topology and only recomputes the node bounds. Other
  // qualities rebuild the BVH of this geometry from scratch on commit.
  rtcSetGeometryBuildQuality(s.geometry, impl_->quality());
  rtcUpdateGeometryBuffer(s.geometry, RTC_BUFFER_TYPE_VERTEX, 0);
  rtcCommitGeometry(s.geometry);
  impl_->commit_scene("rtcCommitScene (vertex update)");
}

void RayCaster::clear(GeometryRole role) {
  GeometrySlot& s = impl_->slots[static_cast<int>(role)];
  if (!s.geometry || !s.enabled) return;
  rtcDisableGeometry(s.geometry);
  s.enabled = false;
  impl_->commit_scene("rtcCommitScene (clear)");
}

bool RayCaster::has(GeometryRole role) const {
  const GeometrySlot& s = impl_->slots[static_cast<int>(role)];
  return s.geometry != nullptr && s.enabled;
}

void RayCaster::set_amodal_queries(bool on) {
  if (on == amodal_queries()) return;
  if (on)
    impl_->build_amodal_scene();
  else
    impl_->release_amodal_scene();
}

bool RayCaster::amodal_queries() const { return impl_->amodal_scene != nullptr; }

void RayCaster::set_refit(bool refit) { impl_->refit = refit; }
bool RayCaster::refit() const { return impl_->refit; }

std::optional<Eigen::AlignedBox2f> RayCaster::view_bounds() const {
  Eigen::AlignedBox2f box;
  box.setEmpty();
  for (const GeometrySlot& s : impl_->slots) {
    if (!s.geometry || !s.enabled) continue;
    if (!s.in_front) return std::nullopt;
    box.extend(s.view);
  }
  if (box.isEmpty()) return std::nullopt;
  return box;
}

Eigen::AlignedBox3f RayCaster::bounds() const {
  Eigen::AlignedBox3f box;
  box.setEmpty();
  for (const GeometrySlot& s : impl_->slots)
    if (s.geometry && s.enabled) box.extend(s.bounds);
  return box;
}

void RayCaster::trace_row(const PixelRays& rays, int v, int u0, RowMode mode, std::span<RayHit> out) const {
  const RTCScene scene = impl_->scene;
  const auto& slots = impl_->slots;
  switch (mode) {
    case RowMode::kPacket8:
      trace_packets<8, RTCRayHit8, rtcIntersect8>(scene, slots, rays, v, u0, out);
      return;
    case RowMode::kPacket16:
      trace_packets<16, RTCRayHit16, rtcIntersect16>(scene, slots, rays, v, u0, out);
      return;
    case RowMode::kStream:
    case RowMode::kSingle:
      trace_single_rays(scene, slots, rays, v, u0, mode == RowMode::kStream, out);
      return;
  }
}

void RayCaster::trace_tile(const PixelRays& rays, int u0, int v0, uint16_t lanes,
                           std::span<RayHit, kTileLanes> out) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) int valid[kTileLanes];
  RTCRayHit16& p = camera_tile(valid, rays, u0, v0, lanes);
  rtcIntersect16(valid, impl_->scene, &context, &p);
  for (int lane = 0; lane < kTileLanes; ++lane) read_lane(p, lane, impl_->slots, out[lane]);
}

void RayCaster::trace_tile_labels(const PixelRays& rays, int u0, int v0, uint16_t lanes,
                                  std::span<uint32_t, kTileLanes> out) const {
  if (!impl_->amodal_scene)
    throw Error("ray caster: amodal query without the amodal scene, expected set_amodal_queries(true) first");
  std::fill(out.begin(), out.end(), 0u);
  LabelGatherContext context;
  rtcInitIntersectContext(&context.base);
  context.base.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  context.slots = &impl_->slots;
  context.bits = out.data();
  alignas(64) int valid[kTileLanes];
  RTCRayHit16& p = camera_tile(valid, rays, u0, v0, lanes);
  rtcOccluded16(valid, impl_->amodal_scene, &context.base, &p.ray);
}

void RayCaster::intersect(const std::vector<Eigen::Vector3f>& origins,
                          const std::vector<Eigen::Vector3f>& directions, float t_near, float t_far,
                          std::vector<float>& t, std::vector<uint8_t>& label) const {
  if (origins.size() != directions.size())
    throw Error("scene query: " + std::to_string(origins.size()) + " origins and " +
                std::to_string(directions.size()) + " directions, expected equal counts");
  if (!(t_near >= 0.0f) || !(t_far >= t_near))
    throw Error("scene query: t range (" + std::to_string(t_near) + ", " + std::to_string(t_far) +
                "), expected 0 <= t_near <= t_far");
  const size_t n = origins.size();
  t.assign(n, kInfinity);
  label.assign(n, 0);
  // Packets of 16: the noise models' batches are coherent runs (the sub-pixel rays of neighbouring
  // edge pixels, shadow rays along a row towards one emitter), which packets trace ~2x faster than
  // single rays (bench_render BM_NoiseFrame, docs/PERFORMANCE.md).
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  constexpr size_t kLanes = 16;
  for (size_t k = 0; k < n; k += kLanes) {
    alignas(64) RTCRayHit16 p;
    alignas(64) int valid[kLanes];
    for (size_t lane = 0; lane < kLanes; ++lane) {
      const bool used = k + lane < n;
      valid[lane] = used ? -1 : 0;
      init_lane(p, static_cast<int>(lane), origins[used ? k + lane : k], directions[used ? k + lane : k], t_near, t_far);
    }
    rtcIntersect16(valid, impl_->scene, &context, &p);
    for (size_t lane = 0; lane < kLanes && k + lane < n; ++lane) {
      const unsigned g = p.hit.geomID[lane];
      if (g == RTC_INVALID_GEOMETRY_ID) continue;
      t[k + lane] = p.ray.tfar[lane];
      label[k + lane] = impl_->slots[g].quads.labels[p.hit.primID[lane]];
    }
  }
}

void make_depth_plane(double z_m, double half_size_m, VerticesF& vertices, TrianglesI& triangles) {
  const float z = static_cast<float>(z_m), h = static_cast<float>(half_size_m);
  vertices.resize(4, 3);
  vertices << -h, -h, z, h, -h, z, h, h, z, -h, h, z;
  triangles.resize(2, 3);
  // (v1 - v0) x (v2 - v0) points to -z, towards the camera: counter-clockwise seen from it.
  triangles << 0, 3, 2, 0, 2, 1;
}

}  // namespace handforge::render
