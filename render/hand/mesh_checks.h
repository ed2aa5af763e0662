#pragma once
// Topology and geometry checks of a triangle mesh: the properties the default hand model must have
// (docs/design.md §4: a closed, consistently oriented 2-manifold without degenerate triangles), used by
// the mesh builder, by the tests and by `handforge model info`.
#include "render/hand/hand_mesh.h"

namespace handforge::render {

struct MeshTopologyReport {
  int vertices = 0;
  int triangles = 0;
  // Closed 2-manifold with one consistent orientation: no boundary edge, no edge with more than two
  // triangles, and every edge used once in each direction.
  bool watertight = false;
  int boundary_edges = 0;        // undirected edges used by exactly one triangle
  int nonmanifold_edges = 0;     // undirected edges used by three or more triangles
  int degenerate_triangles = 0;  // area <= kDegenerateArea, or repeated vertex indices
  int invalid_indices = 0;       // triangle corners outside 0 .. #V - 1
  int unreferenced_vertices = 0;
  bool consistent_orientation = false;  // every directed edge appears at most once
  int components = 0;                   // connected components over shared edges
  int euler_characteristic = 0;         // V - E + F over referenced vertices (2 for a sphere)
  double min_triangle_area = 0.0;       // m^2
  double max_edge_length = 0.0;         // m
  double signed_volume = 0.0;           // m^3, > 0 when triangles are CCW seen from outside
  bool outward_orientation = false;     // signed_volume > 0
};

// Triangles with an area at or below this (m^2, i.e. 1e-6 mm^2) count as degenerate.
inline constexpr double kDegenerateArea = 1e-12;

MeshTopologyReport check_topology(const HandMesh& mesh);

}  // namespace handforge::render
