#include "render/hand/joint_sets.h"

#include "core/error.h"

namespace handforge::render {
namespace {

DatasetJoint one(std::string_view name, int joint) { return {name, {{joint, 1.0}}}; }

JointSet canonical21() {
  JointSet s{"canonical21", "handforge's own order (docs/design.md §4)", {}};
  for (int j = 0; j < kJointCount; ++j) s.joints.push_back(one(joint_name(j), j));
  return s;
}

// ICVL (Tang et al. 2014) labels.txt: palm, then thumb, index, middle, ring, pinky, each
// root / mid / tip. ICVL's palm joint sits at the palm base (we use the wrist), "root" is the MCP
// (the thumb's MCP too), "mid" the PIP (thumb IP); DIPs are not labelled.
std::vector<DatasetJoint> icvl_joints(bool thesis_codes) {
  static constexpr std::string_view kIcvl[16] = {
      "Palm", "Thumb root", "Thumb mid", "Thumb tip", "Index root", "Index mid", "Index tip",
      "Middle root", "Middle mid", "Middle tip", "Ring root", "Ring mid", "Ring tip",
      "Pinky root", "Pinky mid", "Pinky tip"};
  static constexpr std::string_view kThesis[16] = {"P",  "T1", "T2", "T3", "I1", "I2",
                                                   "I3", "M1", "M2", "M3", "R1", "R2",
                                                   "R3", "L1", "L2", "L3"};
  std::vector<DatasetJoint> out;
  out.push_back(one(thesis_codes ? kThesis[0] : kIcvl[0], kWrist));
  const int finger_joints[5][3] = {{kThumbMcp, kThumbIp, kThumbTip},
                                   {kIndexMcp, kIndexPip, kIndexTip},
                                   {kMiddleMcp, kMiddlePip, kMiddleTip},
                                   {kRingMcp, kRingPip, kRingTip},
                                   {kLittleMcp, kLittlePip, kLittleTip}};
  for (int f = 0; f < 5; ++f)
    for (int k = 0; k < 3; ++k)
      out.push_back(one(thesis_codes ? kThesis[1 + 3 * f + k] : kIcvl[1 + 3 * f + k],
                        finger_joints[f][k]));
  return out;
}

// NYU (Tompson et al. 2014) joint_data.mat: 36 points, 6 per finger from the tip towards the palm
// (F1 pinky, F2 ring, F3 middle, F4 index, TH thumb: KNU3_A, KNU3_B, KNU2_A, KNU2_B, KNU1_A, KNU1_B),
// then PALM_1..6. The file names the points but not their anatomy; we place them as public NYU
// loaders read them (tip, DIP, -, PIP, MCP, - along a long finger; the thumb shifted one joint
// towards the wrist: tip, IP, -, MCP, CMC, -) and fill the points no loader uses:
//   KNU3_A  tip                     KNU3_B  DIP (thumb: IP)
//   KNU2_A  midway DIP-PIP (thumb: midway IP-MCP)
//   KNU2_B  PIP (thumb: MCP)        KNU1_A  MCP (thumb: CMC)
//   KNU1_B  on the metacarpal, a third of the way from the MCP (thumb: CMC) to the wrist
//   PALM_1  W1, ulnar wrist point: the wrist moved 0.3 x the index-little knuckle span to the little side
//   PALM_2  W2, radial wrist point: the same to the index side
//   PALM_3  C, palm centre: halfway between the wrist and the mean of the four MCPs
//   PALM_4  ulnar palm edge: midway wrist-little MCP;  PALM_5 radial palm edge: midway wrist-index MCP
//   PALM_6  the wrist
// Every canonical joint is one of the 36 points, so canonical21 -> nyu36 -> canonical21 is exact.
JointSet nyu36() {
  JointSet s{"nyu36", "NYU hand dataset, the 36 points of joint_data.mat", {}};
  static constexpr std::string_view kNames[5][6] = {
      {"F1_KNU3_A", "F1_KNU3_B", "F1_KNU2_A", "F1_KNU2_B", "F1_KNU1_A", "F1_KNU1_B"},
      {"F2_KNU3_A", "F2_KNU3_B", "F2_KNU2_A", "F2_KNU2_B", "F2_KNU1_A", "F2_KNU1_B"},
      {"F3_KNU3_A", "F3_KNU3_B", "F3_KNU2_A", "F3_KNU2_B", "F3_KNU1_A", "F3_KNU1_B"},
      {"F4_KNU3_A", "F4_KNU3_B", "F4_KNU2_A", "F4_KNU2_B", "F4_KNU1_A", "F4_KNU1_B"},
      {"TH_KNU3_A", "TH_KNU3_B", "TH_KNU2_A", "TH_KNU2_B", "TH_KNU1_A", "TH_KNU1_B"}};
  const int fingers[5] = {kLittle, kRing, kMiddle, kIndex, kThumb};
  for (int i = 0; i < 5; ++i) {
    // Canonical joints root + 0..3: MCP, PIP, DIP, tip (thumb: CMC, MCP, IP, tip).
    const int root = finger_root_joint(fingers[i]);
    const int tip = root + 3, dip = root + 2, pip = root + 1, mcp = root;
    s.joints.push_back(one(kNames[i][0], tip));
    s.joints.push_back(one(kNames[i][1], dip));
    s.joints.push_back({kNames[i][2], {{dip, 0.5}, {pip, 0.5}}});
    s.joints.push_back(one(kNames[i][3], pip));
    s.joints.push_back(one(kNames[i][4], mcp));
    s.joints.push_back({kNames[i][5], {{mcp, 2.0 / 3.0}, {kWrist, 1.0 / 3.0}}});
  }
  s.joints.push_back({"PALM_1", {{kWrist, 1.0}, {kLittleMcp, 0.3}, {kIndexMcp, -0.3}}});
  s.joints.push_back({"PALM_2", {{kWrist, 1.0}, {kIndexMcp, 0.3}, {kLittleMcp, -0.3}}});
  s.joints.push_back({"PALM_3", {{kWrist, 0.5}, {kIndexMcp, 0.125}, {kMiddleMcp, 0.125},
                                 {kRingMcp, 0.125}, {kLittleMcp, 0.125}}});
  s.joints.push_back({"PALM_4", {{kWrist, 0.5}, {kLittleMcp, 0.5}}});
  s.joints.push_back({"PALM_5", {{kWrist, 0.5}, {kIndexMcp, 0.5}}});
  s.joints.push_back(one("PALM_6", kWrist));
  return s;
}

// NYU: the 14 of the 36 points used by public evaluations (indices
// 0,3,6,9,12,15,18,21,24,25,27,30,31,32 of nyu36): pinky, ring, middle, index tip and mid; thumb
// tip, mid, root; the two wrist points W1 (ulnar), W2 (radial) and the palm centre C.
JointSet nyu14() {
  JointSet s{"nyu14", "NYU hand dataset, 14 evaluation joints of joint_data.mat", {}};
  static constexpr int kIndices[14] = {0, 3, 6, 9, 12, 15, 18, 21, 24, 25, 27, 30, 31, 32};
  static constexpr std::string_view kNames[14] = {
      "P1 pinky tip", "P2 pinky mid", "R1 ring tip",  "R2 ring mid",   "M1 middle tip",
      "M2 middle mid", "I1 index tip", "I2 index mid", "T1 thumb tip", "T2 thumb mid",
      "T3 thumb root", "W1 wrist ulnar", "W2 wrist radial", "C palm centre"};
  const JointSet all = nyu36();
  for (int i = 0; i < 14; ++i) s.joints.push_back({kNames[i], all.joints[kIndices[i]].terms});
  return s;
}

// MSRA 2015 (Sun et al. 2015) joint.txt: wrist, then index, middle, ring, little, thumb, each
// mcp / pip / dip / tip (for the thumb: CMC, MCP, IP, tip).
JointSet msra21() {
  JointSet s{"msra21", "MSRA 2015 hand gesture dataset, joint.txt order", {}};
  s.joints.push_back(one("wrist", kWrist));
  static constexpr std::string_view kNames[5][4] = {
      {"index_mcp", "index_pip", "index_dip", "index_tip"},
      {"middle_mcp", "middle_pip", "middle_dip", "middle_tip"},
      {"ring_mcp", "ring_pip", "ring_dip", "ring_tip"},
      {"little_mcp", "little_pip", "little_dip", "little_tip"},
      {"thumb_mcp", "thumb_pip", "thumb_dip", "thumb_tip"}};
  const int fingers[5] = {kIndex, kMiddle, kRing, kLittle, kThumb};
  for (int i = 0; i < 5; ++i)
    for (int k = 0; k < 4; ++k) s.joints.push_back(one(kNames[i][k], finger_root_joint(fingers[i]) + k));
  return s;
}

// HANDS 2017 / BigHand2.2M (Yuan et al. 2017) Training_Annotation.txt: wrist, the five MCPs (thumb,
// index, middle, ring, pinky), then PIP, DIP, TIP of each finger in that order. The thumb's
// "MCP, PIP, DIP" are its CMC, MCP and IP (as in msra21).
JointSet hands21() {
  static constexpr std::string_view kNames[21] = {
      "Wrist", "TMCP", "IMCP", "MMCP", "RMCP", "PMCP", "TPIP", "TDIP", "TTIP", "IPIP", "IDIP",
      "ITIP",  "MPIP", "MDIP", "MTIP", "RPIP", "RDIP", "RTIP", "PPIP", "PDIP", "PTIP"};
  static constexpr int kCanonical[21] = {kWrist, 1, 5, 9, 13, 17, 2, 3, 4, 6, 7, 8, 10, 11, 12, 14, 15, 16, 18, 19, 20};
  JointSet s{"hands21", "HANDS 2017 challenge / BigHand2.2M, Training_Annotation.txt order", {}};
  for (int i = 0; i < 21; ++i) s.joints.push_back(one(kNames[i], kCanonical[i]));
  return s;
}

}  // namespace

const std::vector<JointSet>& joint_sets() {
  static const std::vector<JointSet> sets = {
      canonical21(),
      {"thesis16", "the thesis' 16 joints (Fig. 5.4 codes; the ICVL order)", icvl_joints(true)},
      {"icvl16", "ICVL hand posture dataset, labels.txt order", icvl_joints(false)},
      nyu14(),
      nyu36(),
      msra21(),
      hands21()};
  return sets;
}

const JointSet& joint_set(std::string_view name) {
  std::string known;
  for (const auto& s : joint_sets()) {
    if (s.name == name) return s;
    known += (known.empty() ? "" : ", ") + std::string(s.name);
  }
  throw Error("joint set '" + std::string(name) + "': unknown, expected one of " + known);
}

std::vector<Eigen::Vector3d> map_joints(const JointSet& set,
                                        const std::array<Eigen::Vector3d, kJointCount>& joints) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(set.joints.size());
  for (const auto& dj : set.joints) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (const auto& t : dj.terms) p += t.weight * joints[t.joint];
    out.push_back(p);
  }
  return out;
}

}  // namespace handforge::render
