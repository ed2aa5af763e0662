#pragma once
// The canonical 21-joint hand skeleton (docs/design.md §4) and its 16 bones / parts.
//
// Joints: 0 wrist; thumb 1 CMC, 2 MCP, 3 IP, 4 tip; index 5 MCP, 6 PIP, 7 DIP, 8 tip;
// middle 9-12; ring 13-16; little 17-20.
// Bones: one per joint that has a child (16). Bone b moves part b + 1 of the thesis' 16 hand
// regions (Fig. 5.4): 1 palm, 2-4 thumb T1-T3, 5-7 index I1-I3, 8-10 middle, 11-13 ring,
// 14-16 little. Part 17 is the forearm stub, which follows the wrist bone.
#include <array>
#include <string_view>

namespace handforge::render {

inline constexpr int kJointCount = 21;
inline constexpr int kBoneCount = 16;
inline constexpr int kFingerCount = 5;  // thumb, index, middle, ring, little
inline constexpr int kPartPalm = 1;
inline constexpr int kPartForearm = 17;
inline constexpr int kPartCount = 17;  // labels 1..17; 0 is background

enum Finger : int { kThumb = 0, kIndex = 1, kMiddle = 2, kRing = 3, kLittle = 4 };

enum Joint : int {
  kWrist = 0,
  kThumbCmc = 1, kThumbMcp = 2, kThumbIp = 3, kThumbTip = 4,
  kIndexMcp = 5, kIndexPip = 6, kIndexDip = 7, kIndexTip = 8,
  kMiddleMcp = 9, kMiddlePip = 10, kMiddleDip = 11, kMiddleTip = 12,
  kRingMcp = 13, kRingPip = 14, kRingDip = 15, kRingTip = 16,
  kLittleMcp = 17, kLittlePip = 18, kLittleDip = 19, kLittleTip = 20,
};

// Parent joint of each joint (-1 for the wrist, the root).
int joint_parent(int joint);
// Canonical snake_case name, e.g. "index_pip"; and the inverse (-1 when unknown).
std::string_view joint_name(int joint);
int joint_from_name(std::string_view name);
// Finger of a joint (-1 for the wrist) and its index along the finger (0 = root .. 3 = tip).
int joint_finger(int joint);
int joint_index_in_finger(int joint);
// First joint of finger f (thumb CMC, or the MCP of a long finger); joints f_root .. f_root + 3.
int finger_root_joint(int finger);
std::string_view finger_name(int finger);

// Bone b is rooted at joint bone_joint(b); a tip joint has no bone (-1).
int bone_joint(int bone);
int joint_bone(int joint);
// Part label (1..16) moved by a bone, and the bone of a part label (the forearm maps to the wrist).
inline int bone_part(int bone) { return bone + 1; }
int part_bone(int part);
// Short part code of thesis Fig. 5.4: "P", "T1" .. "L3", "F" for the forearm.
std::string_view part_code(int part);

}  // namespace handforge::render
