#pragma once
// The project's own default hand model (docs/design.md §4 "Mesh"): a smooth union of tapered-capsule,
// rounded-slab and elliptic-cylinder signed distance fields around the parametric rest skeleton of
// the reference hand (HandShape{}), meshed with CGAL's surface mesher, skinned to the 16 canonical
// bones by distance to each bone's flesh primitive, and labelled with the 17 part ids (thesis
// Fig. 5.4: part = bone + 1, palm = bone 0, 17 = forearm stub).
#include <string>

#include "render/hand/hand_mesh.h"
#include "render/hand/mesh_checks.h"

namespace handforge::render {

struct MeshBuildOptions {
  // Surface mesher radius bound (m): the largest allowed radius of a surface Delaunay ball, about
  // the longest triangle edge. The default gives ~23K triangles; tests use coarser values.
  double resolution = 0.0018;
  // Largest distance (m) between a facet's circumcentre and the surface it approximates.
  double distance_bound = 0.00015;
  // Smallest triangle angle the mesher refines towards (degrees, <= 30 guarantees termination).
  double angle_bound = 30.0;
  // Smooth-union blend radii (m). Fingers blend into the palm with a small radius so that adjacent
  // fingers stay separate beyond the natural web; the thumb metacarpal blends widely into the
  // thenar region; the forearm stub into the wrist.
  double finger_blend = 0.004;
  double thenar_blend = 0.012;
  double forearm_blend = 0.008;
  // Palm thickness (m, palmar to dorsal surface at the metacarpals; adult 25-30 mm).
  double palm_thickness = 0.027;
  // Length of the forearm stub below the wrist joint (m).
  double forearm_length = 0.05;
  // Skin weights: w_b = exp(-((d_b - d_min) / weight_falloff)^2) over each bone's primitive
  // distance d_b (m); larger values give wider, smoother transitions at the joints.
  double weight_falloff = 0.0025;

  // Throws Error naming the field, its value and the allowed range.
  void validate() const;
};

struct MeshBuildSummary {
  int vertices = 0;
  int triangles = 0;
  MeshTopologyReport topology;
  double mesh_seconds = 0.0;   // CGAL surface meshing
  double total_seconds = 0.0;  // meshing + weights + parts + checks
};

// Builds the default right-hand model: mesh (vertices, triangles, weights, parts, triangle parts)
// bound to make_rest_skeleton(HandShape{}). Deterministic: the same options give the same bytes.
// Throws Error when the options are invalid or the mesh fails its topology checks.
HandModel build_default_model(const MeshBuildOptions& options = {},
                              MeshBuildSummary* summary = nullptr);

// Signed distance (m, negative inside) of the default hand's flesh at a model-frame point, the
// implicit function the mesh is extracted from (exposed for tests and diagnostics).
double default_hand_sdf(const MeshBuildOptions& options, const Eigen::Vector3d& p);

}  // namespace handforge::render
