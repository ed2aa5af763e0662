#pragma once
// Where the project's own hand model lives and how consumers (renderer, generator, annotator) get a
// model of the side they need (DESIGN.md §4 "Mesh": the default model is committed under assets/;
// any assimp-readable rig can replace it).
#include <string>

#include "render/hand/hand_mesh.h"

namespace handforge::render {

// The model used when none is given: $HANDFORGE_MODEL when set and non-empty, else the bundled
// <source dir>/assets/models/default_hand.glb.
std::string default_model_path();

// Loads `path_or_empty` (default_model_path() when empty) with load_hand_model() and mirrors it
// (mirrored(), hand_mesh.h) when its side differs from `side`; models authored from the
// parametric skeleton become parametric (adopt_parametric_skeleton). The bundled default must be. Throws Error as load_hand_model.
// A model authored from the parametric skeleton (`handforge model build`) comes back from a file
// with a skeleton rebuilt from its joint positions, which can only guess the thumb's twist. When
// its rest joints match the parametric reference skeleton of its side within `tolerance_m`, this
// rebinds it to that skeleton and makes it parametric (shape parameters apply, and the thumb
// poses exactly as forward_kinematics says). Returns whether the model is now parametric.
bool adopt_parametric_skeleton(HandModel& model, double tolerance_m = 0.002);

HandModel load_model_or_default(const std::string& path_or_empty, Side side);

}  // namespace handforge::render
