#pragma once
// Where the project's own hand model lives and how consumers (renderer, generator, annotator) get a
// model of the side they need (docs/design.md §4 "Mesh": the default model is committed under
// assets/models/ and installed under share/handforge/models/; any assimp-readable rig can replace it).
#include <optional>
#include <string>

#include "render/hand/hand_mesh.h"

namespace handforge::render {

// The model used when none is given: $HANDFORGE_MODEL when set and non-empty, else the bundled
// models/default_hand.glb of data_dir() (core/data_dir.h: share/handforge/ beside an installed
// binary, assets/ of the checkout for a build-tree binary).
std::string default_model_path();

// Loads `path_or_empty` (default_model_path() when empty) with load_hand_model() and mirrors it
// (mirrored(), hand_mesh.h) when its side differs from `side`; models authored from the
// parametric skeleton become parametric (adopt_parametric_skeleton). The bundled default must be.
// The mesh comes back in spatial order (spatially_ordered, mesh_order.h), not the file's. Throws
// Error as load_hand_model.
// A model authored from the parametric skeleton (`handforge model build`) comes back from a file
// with a skeleton rebuilt from its joint positions, which can only guess the thumb's twist. When
// its rest joints match the parametric reference skeleton of its side within `tolerance_m`, this
// rebinds it to that skeleton and makes it parametric (shape parameters apply, and the thumb
// poses exactly as forward_kinematics says). Returns whether the model is now parametric.
bool adopt_parametric_skeleton(HandModel& model, double tolerance_m = 0.002);

HandModel load_model_or_default(const std::string& path_or_empty, Side side);

// The bundled fitting mesh: the default hand meshed coarser (`handforge model build --resolution
// 0.003 --distance-bound 0.0004`: 8.4K triangles instead of 23K, the same skeleton and parts), for
// render-and-compare, whose cost is skinning + BVH refit + rays, all cheaper on fewer triangles
// (docs/hand_model.md "Mesh and rigs"). Its surface lies within
// 0.4 mm of the default's at 95% of the pixels, median 0.06 mm (tests/render/default_model_test.cpp).
std::string fitting_model_path();

// The model to render hypotheses with when fitting the hand model `path_or_empty` (as in
// load_model_or_default): the bundled fitting mesh when that is the bundled default hand and
// `full_mesh` is false, else the model itself.
HandModel load_fitting_model(const std::string& path_or_empty, Side side, bool full_mesh);

// The bundled coarse fitting mesh: the default hand meshed coarser still (`handforge model build
// --resolution 0.006 --distance-bound 0.001`: 2.6K triangles, the same skeleton and parts), for the
// PSO's coarse generations, whose camera is 4x smaller than the observed one (a pixel ~7 mm at
// 0.4 m), so its hypotheses cost less skinning, BVH refit and traversal (docs/PERFORMANCE.md, "PSO
// fit and tracking"). Its depth at that resolution: tests/render/default_model_test.cpp.
std::string coarse_fitting_model_path();

// The model to render a fit's coarse generations with when its hypotheses render `fitting_model`:
// the bundled coarse fitting mesh of its side when `fitting_model` is the bundled fitting mesh, else
// nullopt (the coarse generations render `fitting_model` itself).
std::optional<HandModel> load_coarse_fitting_model(const HandModel& fitting_model);

}  // namespace handforge::render
