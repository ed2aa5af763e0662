#pragma once
// Automatic mapping of a third-party rig's bones onto the 21 canonical joints (docs/design.md §4:
// "any rig that assimp reads can replace the default model through a JSON bone-name map; pose
// parameters are retargeted onto its bones"). Works on names, the hierarchy and bind positions
// only, so it is testable without files.
//
// Recognised naming conventions (case-insensitive; namespaces such as "mixamorig:" are ignored):
//   LibHand     finger{1..5}joint{1..3}. In the LibHand model (NYU ModelFit Collada export) finger5
//               is the thumb (its chain hangs from `carpals` and starts mid-palm) and finger1 the
//               little finger; when positions are known the end whose joint1 lies nearer the
//               wrist is taken as the thumb, so a rig numbered the other way round maps too.
//               joint1..3 = CMC/MCP/IP (thumb) or MCP/PIP/DIP; the wrist is the common ancestor.
//   OpenXR      wrist, thumb-metacarpal, index-finger-phalanx-proximal, ..., pinky-finger-tip,
//               XR_HAND_JOINT_INDEX_PROXIMAL_EXT; long-finger metacarpal joints are palm bones.
//   Mixamo      mixamorig:RightHand, RightHandIndex1..4 (4 = tip end), RightHandThumb1..4.
//   rigify      hand.R, thumb.01.R, f_index.01.R .. f_pinky.03.R (DEF-/ORG- prefixes allowed),
//               palm.01.R .. palm.04.R are palm bones; tips are "_end" leaves when exported.
//   MANO        wrist, index1..3, middle1..3, pinky1..3, ring1..3, thumb1..3 (+ "4"/"tip" tips).
//   3ds Biped   "Bip01 R Finger0" (thumb) .. "Finger4", "Finger01", "Finger02", "Finger0Nub".
//   generic     tokens thumb / index / middle / ring / pinky|little with 1..4, or cmc / mcp / pip /
//               dip / ip / tip, or metacarpal / proximal / intermediate / distal / tip|end|nub.
// Numbers count joints from the finger's root: 1 = thumb CMC or long-finger MCP, 4 = tip; 0 is a
// metacarpal (palm) bone of a long finger and is not a canonical joint.
//
// After names, the hierarchy fills gaps: the wrist is the common ancestor of the mapped fingers;
// a joint missing between two mapped joints of a finger is the node between them; a missing tip is
// the single child of the mapped last joint; and when no finger is named, the five chains below
// the wrist are taken as the fingers, the thumb being the chain whose root lies nearest the wrist
// and the others ordered by position across the knuckles starting next to the thumb.
// Tips that stay unmapped are left to the caller (the rig loader extrapolates them).
#include <Eigen/Core>
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "render/hand/shape.h"
#include "render/hand/skeleton.h"

namespace handforge::render {

// One node of a rig's hierarchy.
struct RigNode {
  std::string name;
  std::string parent;  // "" for a root
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // bind-pose origin, any frame and unit
  bool skin_bone = false;  // has skin weights (preferred over helper nodes of the same name)
};

enum class MappingSource { kNone, kBoneMap, kName, kHierarchy };
std::string_view mapping_source_name(MappingSource source);  // "none", "bone map", ...

struct BoneMapping {
  std::array<int, kJointCount> node;             // index into the nodes, -1 = unmapped
  std::array<MappingSource, kJointCount> source;
  std::string convention;                         // "LibHand", "OpenXR", "Mixamo", ... or "none"
  std::optional<Side> side_from_names;            // side tokens of the mapped names, if any

  BoneMapping() {
    node.fill(-1);
    source.fill(MappingSource::kNone);
  }
  std::vector<int> unmapped_joints() const;  // canonical joints with node == -1
};

// Maps `nodes` (any order; names unique, parents must name other nodes or be "") onto the
// canonical joints. `bone_map` (canonical joint name -> node name) entries are taken first and
// must name existing nodes (else Error naming the entry); `side` selects the hand of a rig that
// holds both (default: the right hand).
BoneMapping map_bones(const std::vector<RigNode>& nodes,
                      const std::map<std::string, std::string>& bone_map = {},
                      std::optional<Side> side = std::nullopt);

// The side a node name states ("left", "L_", ".R", "RightHand" ...), if any.
std::optional<Side> side_from_name(const std::string& name);

}  // namespace handforge::render
