#pragma once
// Loading a skinned hand mesh that assimp reads (glTF 2 / .glb, FBX, Collada .dae, ...) as a
// HandModel (docs/design.md §4 "Mesh": any rig can replace the default model through a JSON bone-name
// map; pose parameters are retargeted onto its bones).
//
// Retargeting: the rig's bones are mapped onto the 21 canonical joints (bone_mapping.h, or a
// bone map file), the mapped bind-pose joint positions give a RestSkeleton through
// rest_skeleton_from_joints(), and the rig's skin weights are moved to the 16 canonical bones
// (each rig bone to the canonical bone of its own node or of its nearest mapped ancestor; a rig
// bone at a tip to that finger's last bone; the 4 largest kept and renormalised). Our forward
// kinematics with the rig's own bone lengths and rest frames then drives the rig's skin, so the
// zero pose (all angles 0) is the rig's bind pose.
//
// Geometry: every mesh of the scene is merged into one HandMesh, each at its node's transform,
// in the bind pose (bones' inverse offset matrices). The result is in the canonical model frame
// (kinematics.h): origin at the wrist, palm facing -z, thumb side +x for a right hand (-x for a
// left one), fingers along -y, in metres; precisely, the rig's palm frame (y from the middle MCP
// to the wrist, x across the knuckles) is put where the reference hand's palm frame is.
//
// Tips: a tip not present as a node (LibHand has none) is extrapolated from the finger's last
// bone: along the direction from its joint to the centroid of the vertices that bone dominates,
// at the farthest of those vertices (the fingertip skin); with no such vertices, along the last
// bone's parent direction by the anthropometric distal/middle phalanx ratio (Buchholz 1992).
//
// Mirrors: when the file's skinning matrices (bone node transform x offset matrix) are
// reflections, the file displays the mirror image of its mesh-space data (a mirroring armature or
// Collada bind-shape matrix); the model is the displayed hand, i.e. the mesh-space data mirrored.
//
// Parts: COLOR_0 vertex colours that all equal kPartPalette entries (part_palette.h; the project's
// own .glb stores parts so) are decoded exactly; otherwise part = dominant canonical bone + 1, and
// palm-dominated vertices more than 5 % of the hand length below the wrist are forearm (17).
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "render/hand/bone_mapping.h"
#include "render/hand/hand_mesh.h"

namespace handforge::render {

struct RigLoadOptions {
  // JSON bone map: an object {canonical joint name: rig bone or node name}, e.g.
  // {"wrist": "Hand_R", "index_mcp": "Index1_R"}; "" = automatic mapping only. Entries override
  // the automatic mapping, which fills the remaining joints.
  std::string bone_map;
  // Which hand the rig is; nullopt = from the bone names, else from the bind pose (fingers and thumb
  // curl towards the palm), else from the file name, else right.
  std::optional<Side> side;
  // Metres per file unit; 0 = automatic: metres, centimetres or millimetres, whichever makes the
  // hand length (wrist to middle tip) 0.10-0.30 m, else scaled to the reference hand length.
  double units_scale = 0.0;

  // Throws Error naming the field, its value and the expected range.
  void validate() const;
};

struct RigLoadSummary {
  std::string path;
  int meshes = 0;     // mesh instances merged
  int vertices = 0;
  int triangles = 0;
  std::vector<std::string> rig_bones;  // skin bones of the rig (nodes with weights)
  std::string convention;              // naming convention recognised, "none" when not by name
  std::array<std::string, kJointCount> joint_node;    // rig node of each joint, "" = extrapolated
  std::array<std::string, kJointCount> joint_source;  // "bone map", "name", "hierarchy", "extrapolated"
  std::vector<std::string> unmapped_bones;   // skin bones at no canonical joint ...
  std::vector<int> unmapped_bone_target;     // ... and the canonical bone their weights went to
  Side side = Side::kRight;
  std::string side_reason;     // "option", "bone names", "bind pose", "file name", "default"
  double units_scale = 1.0;    // metres per file unit applied
  std::string units_reason;    // "option", "metres", "centimetres", "millimetres", "normalised"
  bool parts_from_colours = false;
  bool mirrored_skin = false;  // the file displays its mesh mirrored (see load_hand_model)
  double hand_length = 0.0;    // m, wrist to middle tip at the bind pose
  Eigen::AlignedBox3d bounds;  // m, vertices in the model frame
};

// Loads `path` as a hand model (right or left as detected or requested; not mirrored). Throws
// Error, one line naming the file, when the file is missing or unreadable (assimp's message
// included), has no bones or no triangles, when the bone map is unreadable, names an unknown
// canonical joint or a bone the rig lacks, or when joints stay unmapped (listed).
HandModel load_hand_model(const std::string& path, const RigLoadOptions& options = {},
                          RigLoadSummary* summary = nullptr);

// Reads a JSON bone map file (see RigLoadOptions::bone_map); Error on a missing file, invalid
// JSON, a non-object, a non-string value or an unknown canonical joint name.
std::map<std::string, std::string> read_bone_map(const std::string& path);

}  // namespace handforge::render
