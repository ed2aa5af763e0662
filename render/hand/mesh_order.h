#pragma once
// A mesh's vertices and triangles reordered along a Morton (Z-order) curve of their bind-pose
// positions. The mesher emits them in no spatial order, so neighbouring triangles index vertices
// far apart in memory; in Z-order, skinning, the BVH refit and the leaf tests of the rays that hit
// one patch read memory that lies together. In a generated frame, where the PNG encoder has evicted
// the mesh from the caches, this took 25 % off skinning and 10-25 % off the refit
// (docs/PERFORMANCE.md, generation). The surface is unchanged.
#include "render/hand/hand_mesh.h"

namespace handforge::render {

// `mesh` with its vertices sorted by the Morton code of their position (10 bits per axis over the
// mesh's bounding box) and its triangles by the code of their centroid, ties in input order. Each
// triangle keeps its corner order, so winding and triangle_part are unchanged; bone influences and
// part labels move with their vertex.
HandMesh spatially_ordered(const HandMesh& mesh);

}  // namespace handforge::render
