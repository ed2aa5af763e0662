#pragma once
// Analytic test and benchmark geometry for the ray caster: an icosphere, and a hand of capsules
// (one rigid capsule per bone of the parametric skeleton) with the same bones, weights and part
// labels as a real hand model. They need no asset file, so tests know the exact shape they render
// and the benchmark has a ~20K-triangle hand-sized mesh even without the default model.
#include <Eigen/Core>

#include "render/hand/hand_mesh.h"
#include "render/hand/shape.h"

namespace handforge::render {

// Icosphere: the icosahedron subdivided `subdivisions` times (20 * 4^s triangles), every vertex
// exactly on the sphere of `radius` (m) about `centre`, counter-clockwise seen from outside.
void make_icosphere(const Eigen::Vector3f& centre, float radius, int subdivisions,
                    VerticesF& vertices, TrianglesI& triangles);

// Closed capsule (cylinder with hemispherical caps) from a to b (m) of the given radius:
// `segments` vertices around, `cap_rings` rings per cap, `bands` quads along the cylinder.
// Appends to vertices / triangles; returns the index of the first appended vertex.
int append_capsule(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float radius, int segments,
                   int cap_rings, int bands, VerticesF& vertices, TrianglesI& triangles);

// Closed box of the given half edges (m) about `centre`, its edges along the columns of `rotation`
// (a rotation matrix): 8 vertices, 12 triangles, counter-clockwise seen from outside. Appends to
// vertices / triangles; returns the index of the first appended vertex.
int append_box(const Eigen::Vector3f& centre, const Eigen::Matrix3f& rotation, const Eigen::Vector3f& half_edges,
               VerticesF& vertices, TrianglesI& triangles);

// Closed cylinder of `radius` (m) about `centre`, its axis the third column of `rotation`, from
// -half_height to +half_height along it: `segments` vertices around each cap (inscribed in the
// circle), 4 x segments triangles, counter-clockwise seen from outside. Appends; returns the index
// of the first appended vertex.
int append_cylinder(const Eigen::Vector3f& centre, const Eigen::Matrix3f& rotation, float radius, float half_height,
                    int segments, VerticesF& vertices, TrianglesI& triangles);

// A hand model of 16 capsules around the bones of make_rest_skeleton(shape) at the zero pose: bone b
// gets a capsule from its joint to its child joint (the palm bone: wrist to middle MCP, palm-thick)
// with weight 1 on bone b and part label b + 1. `segments` controls the tessellation; the default
// gives 20 736 triangles (16 capsules x 1 296). Bound (inverse_bind set) and parametric (shape set).
HandModel make_capsule_hand_model(const HandShape& shape = {}, int segments = 24);

}  // namespace handforge::render
