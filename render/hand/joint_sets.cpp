#include "render/hand/joint_sets.h"

#include "render/error.h"

namespace handforge::render {
namespace {

DatasetJoint one(std::string_view name, int joint) { return {name, {{joint, 1.0}}}; }

JointSet canonical21() {
  JointSet s{"canonical21", "handforge's own order (DESIGN.md §4)", {}};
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

// NYU (Tompson et al. 2014): the 14 of 36 joints used by public evaluations (indices
// 0,3,6,9,12,15,18,21,24,25,27,30,31,32): pinky, ring, middle, index tip and mid; thumb tip, mid,
// root; two wrist points and the palm centre. NYU's two wrist points lie on either side of the wrist
// (ulnar W1, radial W2), expressed as the wrist moved along the knuckle line; C is the palm centre.
JointSet nyu14() {
  JointSet s{"nyu14", "NYU hand dataset, 14 evaluation joints of joint_data.mat", {}};
  s.joints = {one("P1 pinky tip", kLittleTip),   one("P2 pinky mid", kLittlePip),
              one("R1 ring tip", kRingTip),      one("R2 ring mid", kRingPip),
              one("M1 middle tip", kMiddleTip),  one("M2 middle mid", kMiddlePip),
              one("I1 index tip", kIndexTip),    one("I2 index mid", kIndexPip),
              one("T1 thumb tip", kThumbTip),    one("T2 thumb mid", kThumbIp),
              one("T3 thumb root", kThumbMcp),
              {"W1 wrist ulnar", {{kWrist, 1.0}, {kLittleMcp, 0.3}, {kIndexMcp, -0.3}}},
              {"W2 wrist radial", {{kWrist, 1.0}, {kIndexMcp, 0.3}, {kLittleMcp, -0.3}}},
              {"C palm centre", {{kWrist, 0.5}, {kIndexMcp, 0.125}, {kMiddleMcp, 0.125},
                                 {kRingMcp, 0.125}, {kLittleMcp, 0.125}}}};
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

}  // namespace

const std::vector<JointSet>& joint_sets() {
  static const std::vector<JointSet> sets = {
      canonical21(),
      {"thesis16", "the thesis' 16 joints (Fig. 5.4 codes; the ICVL order)", icvl_joints(true)},
      {"icvl16", "ICVL hand posture dataset, labels.txt order", icvl_joints(false)},
      nyu14(),
      msra21()};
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
