#pragma once
// Embree 3 ray caster over the hand and optional static geometry (docs/design.md §5; thesis §4.1.1: "we
// simply modify the ray casting algorithm [Roth, 1982] to render with z-value for every pixel").
//
// Embree is hidden behind a pimpl: no Embree type appears here. One Embree device per RayCaster,
// with a scene for first-hit rays and, while amodal queries are on, a second one over the same
// geometry for them (set_amodal_queries); make one RayCaster per worker thread. Changing geometry
// is not thread-safe; casting rays against a committed scene (trace_tile, trace_row, intersect)
// is, from any number of threads.
//
// Geometry roles and their labels (docs/design.md §4 "Parts"):
//   kHand     the skinned hand mesh, labels = the mesh's triangle_part (1..16, 17 for forearm
//             triangles of the mesh).
//   kForearm  an optional separate forearm mesh, label 17 (kPartForearm) on every triangle.
//   kScene    optional scene objects (e.g. a background plane), label kLabelSceneObject.
//   kClutter  optional objects near the hand (render/raycast/clutter.h), label kLabelSceneObject.
// Every role is dynamic: when only its vertices change, its BVH is refit.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "render/camera/camera.h"
#include "render/camera/pixel_rays.h"
#include "render/hand/hand_mesh.h"
#include "render/raycast/scene_query.h"

namespace handforge::render {

// Label of scene objects (the first id above the hand's parts, docs/design.md §4).
inline constexpr uint8_t kLabelSceneObject = kPartCount + 1;  // 18

enum class GeometryRole : int { kHand = 0, kForearm = 1, kScene = 2, kClutter = 3 };
inline constexpr int kGeometryRoleCount = 4;

// How camera rays are handed to Embree: rtcIntersect16 packets over 4x4 pixel tiles (trace_tile, the
// renderer's default), or along an image row (trace_row) in one of the RowModes. Square tiles keep a
// packet's rays close together on the surface, so they share more of the BVH traversal than a row
// of 16: BM_RaysOnly (bench/bench_render.cpp) traces a 320x240 hand in about half the time of the
// row modes (docs/PERFORMANCE.md, "Rendering: 4x4 tile packets"). Labels are identical in every
// mode; depth agrees to 1e-6 m.
inline constexpr int kTileSize = 4;                       // pixels per tile side
inline constexpr int kTileLanes = kTileSize * kTileSize;  // rays per tile packet

// The row modes: rtcIntersect8 / rtcIntersect16 packets, an rtcIntersect1M stream, or one
// rtcIntersect1 per ray (the naive baseline).
enum class RowMode { kPacket8, kPacket16, kStream, kSingle };

// First hit of one ray.
struct RayHit {
  float t = 0.0f;              // distance along the ray direction (depth for z = 1 rays); 0 = none
  int32_t triangle = -1;       // triangle index within its geometry, -1 = none
  uint8_t label = 0;           // 0 = none, else the triangle's label
  int8_t role = -1;            // GeometryRole of the hit, -1 = none
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();  // geometric normal, unnormalised (Embree Ng)
};

class RayCaster : public SceneQuery {
 public:
  RayCaster();
  ~RayCaster() override;
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;
  RayCaster(RayCaster&&) noexcept;
  RayCaster& operator=(RayCaster&&) noexcept;

  // Sets the mesh of a role and commits the scene. vertices: #V x 3 (m, camera frame); triangles:
  // #F x 3 indices into vertices; labels: #F labels (1..255), or empty for the role's default label
  // (kHand requires them). With the same triangles as the role had before (also before a clear)
  // only the vertices are updated and the BVH refit (unless refit is disabled); new triangles
  // rebuild it. Throws Error on out-of-range indices, non-finite vertices or a label count mismatch.
  void set_mesh(GeometryRole role, const VerticesF& vertices, const TrianglesI& triangles,
                const std::vector<uint8_t>& labels = {});
  // Updates the vertices of a role's mesh (same count, #V x 3, m) and refits its BVH (or rebuilds
  // it when refit is disabled), then commits.
  void update_vertices(GeometryRole role, const VerticesF& vertices);
  // Removes the role's mesh from the scene and commits. Its BVH is kept for a later set_mesh with
  // the same triangles (the generator's forearm and background come and go between frames).
  void clear(GeometryRole role);
  bool has(GeometryRole role) const;

  // The amodal masks' occlusion queries (trace_tile_labels) run in a second scene over the same
  // geometries, with Embree's fast triangle test: the first-hit scene's watertight test made them
  // ~45x slower (docs/rendering.md, "The ray caster's two scenes"). While on, every change of
  // geometry commits (refits) both scenes; off (the default) releases the second scene, so callers
  // that never ask for amodal masks pay nothing for it.
  void set_amodal_queries(bool on);
  bool amodal_queries() const;

  // When false, every vertex update rebuilds the BVH from scratch instead of refitting it (the
  // naive baseline; images are identical either way). Default true.
  void set_refit(bool refit);
  bool refit() const;

  // Axis-aligned bounds of all geometry (m, camera frame); empty when there is none.
  Eigen::AlignedBox3f bounds() const;
  // The box of the directions (x / z, y / z) of all geometry's vertices: every camera ray that can
  // hit a triangle has its direction in it (a triangle in front of the camera projects inside its
  // corners' hull). Unset when there is no geometry or a vertex is less than kMinViewDepth in front
  // of the camera (its direction is unbounded).
  std::optional<Eigen::AlignedBox2f> view_bounds() const;
  static constexpr float kMinViewDepth = 1e-3f;  // m

  // Traces the camera rays through the pixel centres (u, v) = (u0 + k, v), k = 0..out.size()-1
  // (camera.h convention), direction (rays.x(u), rays.y(v), 1) so that t = depth: hit k into out[k].
  void trace_row(const PixelRays& rays, int v, int u0, RowMode mode, std::span<RayHit> out) const;

  // Traces the 4x4 tile of pixel centres with top-left pixel (u0, v0): lane k is the pixel
  // (u0 + k % 4, v0 + k / 4), cast when bit k of `lanes` is set, its hit into out[k] (no hit for the
  // lanes not cast). `rays` are the camera's, padded by at least kTileSize - 1.
  void trace_tile(const PixelRays& rays, int u0, int v0, uint16_t lanes,
                  std::span<RayHit, kTileLanes> out) const;

  // Every label the camera ray of each lane of the 4x4 tile (as trace_tile) crosses, in front of
  // its first hit or behind it: bit l - 1 of out[k] is set when the ray of lane k meets a triangle
  // of label l (1..32; higher labels are not recorded), 0 for the lanes not cast. The amodal part
  // masks (docs/formats.md, "Amodal part masks"): an occlusion query whose filter records each
  // hit and rejects it, so that traversal goes on to every triangle along the ray. Throws Error
  // unless amodal_queries().
  void trace_tile_labels(const PixelRays& rays, int u0, int v0, uint16_t lanes,
                         std::span<uint32_t, kTileLanes> out) const;

  // SceneQuery: arbitrary rays (camera frame, m), t in (t_near, t_far), +infinity when no hit.
  void intersect(const std::vector<Eigen::Vector3f>& origins,
                 const std::vector<Eigen::Vector3f>& directions, float t_near, float t_far,
                 std::vector<float>& t, std::vector<uint8_t>& label) const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A square of two triangles perpendicular to the optical axis at depth z (m), centred on the axis,
// with the given half size (m): a background plane for RayCaster role kScene. Counter-clockwise
// seen from the camera.
void make_depth_plane(double z_m, double half_size_m, VerticesF& vertices, TrianglesI& triangles);

}  // namespace handforge::render
