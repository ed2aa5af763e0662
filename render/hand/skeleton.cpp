#include "render/hand/skeleton.h"

#include <array>

namespace handforge::render {
namespace {

constexpr std::array<int, kJointCount> kParents = {
    -1, 0, 1, 2, 3,      // thumb
    0, 5, 6, 7,          // index
    0, 9, 10, 11,        // middle
    0, 13, 14, 15,       // ring
    0, 17, 18, 19};      // little

constexpr std::array<std::string_view, kJointCount> kNames = {
    "wrist",
    "thumb_cmc", "thumb_mcp", "thumb_ip", "thumb_tip",
    "index_mcp", "index_pip", "index_dip", "index_tip",
    "middle_mcp", "middle_pip", "middle_dip", "middle_tip",
    "ring_mcp", "ring_pip", "ring_dip", "ring_tip",
    "little_mcp", "little_pip", "little_dip", "little_tip"};

constexpr std::array<std::string_view, kPartCount + 1> kPartCodes = {
    "background", "P", "T1", "T2", "T3", "I1", "I2", "I3", "M1", "M2", "M3",
    "R1", "R2", "R3", "L1", "L2", "L3", "F"};

constexpr std::array<std::string_view, kFingerCount> kFingerNames = {"thumb", "index", "middle",
                                                                     "ring", "little"};

}  // namespace

int joint_parent(int joint) { return kParents.at(joint); }
std::string_view joint_name(int joint) { return kNames.at(joint); }

int joint_from_name(std::string_view name) {
  for (int j = 0; j < kJointCount; ++j)
    if (kNames[j] == name) return j;
  return -1;
}

int joint_finger(int joint) { return joint == kWrist ? -1 : (joint - 1) / 4; }
int joint_index_in_finger(int joint) { return joint == kWrist ? -1 : (joint - 1) % 4; }
int finger_root_joint(int finger) { return 1 + 4 * finger; }
std::string_view finger_name(int finger) { return kFingerNames.at(finger); }

// Bones: 0 wrist, then three per finger (the joints of that finger except its tip).
int bone_joint(int bone) {
  if (bone == 0) return kWrist;
  const int finger = (bone - 1) / 3;
  return finger_root_joint(finger) + (bone - 1) % 3;
}

int joint_bone(int joint) {
  if (joint == kWrist) return 0;
  const int k = joint_index_in_finger(joint);
  if (k == 3) return -1;
  return 1 + 3 * joint_finger(joint) + k;
}

int part_bone(int part) { return part == kPartForearm ? 0 : part - 1; }
std::string_view part_code(int part) { return kPartCodes.at(part); }

}  // namespace handforge::render
