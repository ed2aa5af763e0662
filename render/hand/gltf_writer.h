#pragma once
// glTF 2.0 binary (.glb) writer for a skinned hand model (the project's default model format,
// docs/design.md §4; read back by any glTF loader, e.g. assimp).
//
// Layout: one mesh (one primitive, triangles) on a node with one skin of the 16 canonical bones.
//  - Joint nodes 0..15 are the bones in canonical order, named joint_name(bone_joint(b)), parented
//    as joint_parent, local TRS = the rest skeleton's rigid joint frames at the zero pose (m).
//  - Nodes 16..20 are the fingertips (thumb_tip .. little_tip), children of the distal bones and
//    not skin joints, so that a loader can recover all 21 rest joint positions.
//  - Node 21 "hand_mesh" carries the mesh and the skin; the scene's roots are the mesh node and
//    the wrist.
//  - Attributes: POSITION (float, m), NORMAL (float, area-weighted vertex normals), JOINTS_0
//    (unsigned byte x4, bone indices = joint node indices), WEIGHTS_0 (float x4),
//    COLOR_0 (normalised unsigned byte RGBA = kPartPalette[vertex part], alpha 255, so the part id
//    decodes exactly with part_from_colour), indices (uint32). inverseBindMatrices are the inverse
//    joint world transforms at bind, so the zero pose reproduces the vertices.
#include <string>

#include "render/hand/hand_mesh.h"

namespace handforge::render {

// Writes `model` to `path` atomically (path.tmp, then rename). Throws Error naming the path when
// the model is inconsistent (array sizes, bone indices, part ids) or the file cannot be written.
void write_glb(const HandModel& model, const std::string& path);

}  // namespace handforge::render
