#include "render/hand/bone_mapping.h"

#include <gtest/gtest.h>

#include <functional>

#include "core/error.h"
#include "render/hand/kinematics.h"

namespace handforge::render {
namespace {

// Rest joints of the reference right hand (m, model frame) as positions for synthetic rigs.
std::array<Eigen::Vector3d, kJointCount> reference_joints() {
  return forward_kinematics(make_rest_skeleton(HandShape{}), HandPose{}).joints;
}

// A rig with one node per canonical joint named by `name_of` ("" = no node for that joint),
// parented as the canonical skeleton, plus `extra` nodes; `parent_override` re-parents a joint's
// node (e.g. below a metacarpal helper).
struct SyntheticRig {
  std::vector<RigNode> nodes;
  std::array<std::string, kJointCount> names;
};

SyntheticRig make_rig(const std::function<std::string(int)>& name_of,
                      const std::vector<RigNode>& extra = {},
                      const std::function<std::string(int)>& parent_override = {}) {
  SyntheticRig r;
  const auto p = reference_joints();
  for (int j = 0; j < kJointCount; ++j) r.names[j] = name_of(j);
  r.nodes = extra;
  for (int j = 0; j < kJointCount; ++j) {
    if (r.names[j].empty()) continue;
    RigNode n;
    n.name = r.names[j];
    n.parent = joint_parent(j) < 0 ? "" : r.names[joint_parent(j)];
    if (parent_override && !parent_override(j).empty()) n.parent = parent_override(j);
    n.position = p[j];
    n.skin_bone = joint_index_in_finger(j) != 3;
    r.nodes.push_back(n);
  }
  return r;
}

int node_index(const std::vector<RigNode>& nodes, const std::string& name) {
  for (size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].name == name) return static_cast<int>(i);
  return -1;
}

// Every joint with a name maps to exactly that node.
void expect_maps_names(const SyntheticRig& rig, const BoneMapping& m) {
  for (int j = 0; j < kJointCount; ++j) {
    if (rig.names[j].empty()) {
      EXPECT_EQ(m.node[j], -1) << joint_name(j);
      continue;
    }
    ASSERT_GE(m.node[j], 0) << joint_name(j) << " unmapped, expected " << rig.names[j];
    EXPECT_EQ(rig.nodes[m.node[j]].name, rig.names[j]) << joint_name(j);
  }
}

const char* kFingerWord[] = {"thumb", "index", "middle", "ring", "pinky"};

// Numbers in names too long for an int are no joint indices (std::stoi would throw out_of_range,
// which reached main as "unexpected error: stoi").
TEST(BoneMapping, OverlongNumbersInNamesAreNotIndices) {
  const std::vector<RigNode> nodes = {{"root", ""}, {"finger99999999999joint1", "root"}, {"finger1joint99999999999", "root"}};
  EXPECT_NO_THROW(map_bones(nodes));
}

TEST(BoneMapping, Mixamo) {
  const std::string caps[] = {"Thumb", "Index", "Middle", "Ring", "Pinky"};
  auto names = [&](const std::string& side) {
    return [=](int j) {
      if (j == kWrist) return "mixamorig:" + side + "Hand";
      return "mixamorig:" + side + "Hand" + caps[joint_finger(j)] +
             std::to_string(joint_index_in_finger(j) + 1);
    };
  };
  const SyntheticRig right = make_rig(names("Right"), {{"mixamorig:RightForeArm", "", {0, 0.2, 0}}},
                                      [](int j) { return j == kWrist ? "mixamorig:RightForeArm" : ""; });
  const BoneMapping m = map_bones(right.nodes);
  expect_maps_names(right, m);
  EXPECT_EQ(m.convention, "Mixamo");
  ASSERT_TRUE(m.side_from_names.has_value());
  EXPECT_EQ(*m.side_from_names, Side::kRight);

  // A rig with both hands: the requested side's bones are chosen.
  SyntheticRig both = make_rig(names("Left"));
  const SyntheticRig r2 = make_rig(names("Right"));
  both.nodes.insert(both.nodes.end(), r2.nodes.begin(), r2.nodes.end());
  const BoneMapping left = map_bones(both.nodes, {}, Side::kLeft);
  expect_maps_names(both, left);
  EXPECT_EQ(*left.side_from_names, Side::kLeft);
  const BoneMapping def = map_bones(both.nodes);
  EXPECT_EQ(both.nodes[def.node[kIndexPip]].name, "mixamorig:RightHandIndex2");
}

TEST(BoneMapping, OpenXrAndWebXr) {
  // WebXR joint names; the long fingers' metacarpal joints sit between the wrist and the MCPs.
  const char* webxr_finger[] = {"thumb", "index-finger", "middle-finger", "ring-finger",
                                "pinky-finger"};
  const char* long_slot[] = {"phalanx-proximal", "phalanx-intermediate", "phalanx-distal", "tip"};
  const char* thumb_slot[] = {"metacarpal", "phalanx-proximal", "phalanx-distal", "tip"};
  std::vector<RigNode> metacarpals;
  for (int f = 1; f < kFingerCount; ++f)
    metacarpals.push_back({std::string(webxr_finger[f]) + "-metacarpal", "wrist",
                           reference_joints()[finger_root_joint(f)] * 0.3, true});
  const SyntheticRig web = make_rig(
      [&](int j) -> std::string {
        if (j == kWrist) return "wrist";
        const int f = joint_finger(j), k = joint_index_in_finger(j);
        return std::string(webxr_finger[f]) + "-" + (f == kThumb ? thumb_slot[k] : long_slot[k]);
      },
      metacarpals, [&](int j) -> std::string {
        const int f = joint_finger(j);
        if (f > 0 && joint_index_in_finger(j) == 0) return std::string(webxr_finger[f]) + "-metacarpal";
        return "";
      });
  // make_rig lists the extras first, with a parent ("wrist") that comes later: order is free.
  const BoneMapping m = map_bones(web.nodes);
  expect_maps_names(web, m);
  EXPECT_EQ(m.convention, "OpenXR");

  // OpenXR enum names, with the palm joint as a sibling that must not become the wrist.
  const char* xr_finger[] = {"THUMB", "INDEX", "MIDDLE", "RING", "LITTLE"};
  const char* xr_long[] = {"PROXIMAL", "INTERMEDIATE", "DISTAL", "TIP"};
  const char* xr_thumb[] = {"METACARPAL", "PROXIMAL", "DISTAL", "TIP"};
  const SyntheticRig xr = make_rig(
      [&](int j) -> std::string {
        if (j == kWrist) return "XR_HAND_JOINT_WRIST_EXT";
        const int f = joint_finger(j), k = joint_index_in_finger(j);
        return std::string("XR_HAND_JOINT_") + xr_finger[f] + "_" +
               (f == kThumb ? xr_thumb[k] : xr_long[k]) + "_EXT";
      },
      {{"XR_HAND_JOINT_PALM_EXT", "", {0, -0.05, 0}, true}});
  const BoneMapping mx = map_bones(xr.nodes);
  expect_maps_names(xr, mx);
  EXPECT_EQ(mx.convention, "OpenXR");
}

TEST(BoneMapping, RigifyWithPalmBonesAndEndNodes) {
  // hand.R > palm.0N.R > f_<finger>.01.R > .02 > .03 > .03.R_end; thumb.01.R hangs from palm.01.R.
  const char* rig_finger[] = {"thumb", "f_index", "f_middle", "f_ring", "f_pinky"};
  std::vector<RigNode> palms;
  for (int k = 1; k <= 4; ++k)
    palms.push_back({"DEF-palm.0" + std::to_string(k) + ".R", "DEF-hand.R",
                     reference_joints()[finger_root_joint(k)] * 0.2, true});
  const SyntheticRig r = make_rig(
      [&](int j) -> std::string {
        if (j == kWrist) return "DEF-hand.R";
        const int f = joint_finger(j), k = joint_index_in_finger(j);
        const std::string base = std::string("DEF-") + rig_finger[f];
        return k == 3 ? base + ".03.R_end" : base + ".0" + std::to_string(k + 1) + ".R";
      },
      palms, [](int j) -> std::string {
        if (joint_index_in_finger(j) != 0) return "";
        const int f = joint_finger(j);
        return "DEF-palm.0" + std::to_string(f == kThumb ? 1 : f) + ".R";
      });
  const BoneMapping m = map_bones(r.nodes);
  expect_maps_names(r, m);
  EXPECT_EQ(m.convention, "rigify");
  EXPECT_EQ(*m.side_from_names, Side::kRight);
}

TEST(BoneMapping, ManoWithoutTips) {
  const SyntheticRig r = make_rig([](int j) -> std::string {
    if (j == kWrist) return "wrist";
    if (joint_index_in_finger(j) == 3) return "";  // MANO has no tip joints
    return kFingerWord[joint_finger(j)] + std::to_string(joint_index_in_finger(j) + 1);
  });
  const BoneMapping m = map_bones(r.nodes);
  expect_maps_names(r, m);
  EXPECT_EQ(m.convention, "MANO");
  EXPECT_EQ(m.unmapped_joints(), (std::vector<int>{kThumbTip, kIndexTip, kMiddleTip, kRingTip,
                                                   kLittleTip}));
}

TEST(BoneMapping, GenericTokensAndSide) {
  const char* slot_thumb[] = {"CMC", "MCP", "IP", "Tip"};
  const char* slot_long[] = {"MCP", "PIP", "DIP", "Tip"};
  const char* finger[] = {"Thumb", "Index", "Middle", "Ring", "Little"};
  const SyntheticRig r = make_rig([&](int j) -> std::string {
    if (j == kWrist) return "L_Wrist";
    const int f = joint_finger(j), k = joint_index_in_finger(j);
    return std::string("L_") + finger[f] + "_" + (f == kThumb ? slot_thumb[k] : slot_long[k]);
  });
  const BoneMapping m = map_bones(r.nodes);
  expect_maps_names(r, m);
  EXPECT_EQ(m.convention, "generic");
  EXPECT_EQ(*m.side_from_names, Side::kLeft);
  EXPECT_EQ(side_from_name("hand_left.dae"), Side::kLeft);
  EXPECT_EQ(side_from_name("RightHand"), Side::kRight);
  EXPECT_EQ(side_from_name("f_index.01.R"), Side::kRight);
  EXPECT_FALSE(side_from_name("finger1joint1").has_value());

  // Biped names and "Nub" ends.
  const SyntheticRig b = make_rig([](int j) -> std::string {
    if (j == kWrist) return "Bip01 R Hand";
    const int f = joint_finger(j), k = joint_index_in_finger(j);
    const std::string base = "Bip01 R Finger" + std::to_string(f);
    return k == 0 ? base : k == 3 ? base + "Nub" : base + std::to_string(k);
  });
  const BoneMapping mb = map_bones(b.nodes);
  expect_maps_names(b, mb);
  EXPECT_EQ(mb.convention, "Biped");
}

// LibHand (NYU ModelFit export): root > metacarpals > {carpals > finger5 (thumb), Bone* > finger4
// .. finger1 (little)}; joint3 leaves, no tips.
SyntheticRig libhand_rig(bool thumb_is_finger1) {
  const auto p = reference_joints();
  std::vector<RigNode> extra = {{"root", "", Eigen::Vector3d(0, -0.08, 0), false},
                                {"metacarpals", "root", p[kWrist], true},
                                {"carpals", "metacarpals", p[kWrist], true}};
  for (int f = 1; f < kFingerCount; ++f)
    extra.push_back({"Bone." + std::to_string(f), "metacarpals", Eigen::Vector3d(0, -0.08, 0), true});
  auto number = [=](int f) { return thumb_is_finger1 ? f + 1 : 5 - f; };
  return make_rig(
      [&](int j) -> std::string {
        if (j == kWrist || joint_index_in_finger(j) == 3) return "";
        return "finger" + std::to_string(number(joint_finger(j))) + "joint" +
               std::to_string(joint_index_in_finger(j) + 1);
      },
      extra, [](int j) -> std::string {
        if (joint_index_in_finger(j) != 0) return "";
        return joint_finger(j) == kThumb ? "carpals" : "Bone." + std::to_string(joint_finger(j));
      });
}

TEST(BoneMapping, LibHandNumberingFromGeometry) {
  for (const bool thumb_is_finger1 : {false, true}) {
    SyntheticRig r = libhand_rig(thumb_is_finger1);
    r.names[kWrist] = "metacarpals";  // found as the common ancestor of the finger chains
    const BoneMapping m = map_bones(r.nodes);
    expect_maps_names(r, m);
    EXPECT_EQ(m.convention, "LibHand");
    EXPECT_EQ(m.source[kWrist], MappingSource::kHierarchy);
    EXPECT_EQ(m.source[kThumbCmc], MappingSource::kName);
  }
}

TEST(BoneMapping, HierarchyOnlyFindsFingersByPosition) {
  // Meaningless names, children listed in a scrambled order: the wrist is the deepest node with
  // five chains below it, the thumb the chain rooted nearest the wrist, the others follow across
  // the knuckles.
  const int order[kJointCount] = {0, 17, 18, 19, 20, 9, 10, 11, 12, 1, 2, 3, 4, 13, 14, 15, 16,
                                  5, 6, 7, 8};
  const auto p = reference_joints();
  std::vector<RigNode> nodes = {{"Armature", "", Eigen::Vector3d::Zero(), false}};
  std::array<std::string, kJointCount> names;
  for (int j : order) names[j] = "Bone." + std::to_string(100 + j * 7 % 23);
  for (int j : order)
    nodes.push_back({names[j], joint_parent(j) < 0 ? "Armature" : names[joint_parent(j)], p[j],
                     joint_index_in_finger(j) != 3});
  const BoneMapping m = map_bones(nodes);
  for (int j = 0; j < kJointCount; ++j) {
    ASSERT_GE(m.node[j], 0) << joint_name(j);
    EXPECT_EQ(nodes[m.node[j]].name, names[j]) << joint_name(j);
    EXPECT_EQ(m.source[j], MappingSource::kHierarchy);
  }
  EXPECT_EQ(m.convention, "none");
  // Naming the wrist in a bone map gives the same fingers.
  std::map<std::string, std::string> wrist = {{"wrist", names[kWrist]}};
  const BoneMapping with_wrist = map_bones(nodes, wrist);
  for (int j = 0; j < kJointCount; ++j) EXPECT_EQ(nodes[with_wrist.node[j]].name, names[j]);
  EXPECT_EQ(with_wrist.source[kWrist], MappingSource::kBoneMap);
}

TEST(BoneMapping, GapsFilledFromHierarchy) {
  // The index PIP and all tips carry meaningless names; the PIP lies between two named joints and
  // each tip is the single child of a named DIP.
  const SyntheticRig r = make_rig([](int j) -> std::string {
    if (j == kWrist) return "wrist";
    if (j == kIndexPip) return "joint_17";
    if (joint_index_in_finger(j) == 3) return "end_" + std::to_string(j);
    return kFingerWord[joint_finger(j)] + std::to_string(joint_index_in_finger(j) + 1);
  });
  const BoneMapping m = map_bones(r.nodes);
  expect_maps_names(r, m);
  EXPECT_EQ(m.source[kIndexPip], MappingSource::kHierarchy);
  EXPECT_EQ(m.source[kRingTip], MappingSource::kHierarchy);
}

TEST(BoneMapping, BoneMapOverridesAndErrors) {
  const SyntheticRig r = make_rig([](int j) -> std::string {
    if (j == kWrist) return "wrist";
    return kFingerWord[joint_finger(j)] + std::to_string(joint_index_in_finger(j) + 1);
  });
  // Swap two names through the map: the map wins.
  const BoneMapping m = map_bones(r.nodes, {{"ring_mcp", "middle1"}, {"middle_mcp", "ring1"}});
  EXPECT_EQ(r.nodes[m.node[kRingMcp]].name, "middle1");
  EXPECT_EQ(r.nodes[m.node[kMiddleMcp]].name, "ring1");
  EXPECT_EQ(m.source[kRingMcp], MappingSource::kBoneMap);
  try {
    map_bones(r.nodes, {{"index_mcp", "NoSuchBone"}});
    FAIL() << "expected Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("NoSuchBone"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("index_mcp"), std::string::npos) << e.what();
  }
  try {
    map_bones(r.nodes, {{"index_knuckle", "index1"}});
    FAIL() << "expected Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown canonical joint 'index_knuckle'"),
              std::string::npos)
        << e.what();
  }
  // A broken hierarchy is reported, not crashed on.
  std::vector<RigNode> bad = {{"a", "missing", {}, true}};
  EXPECT_THROW(map_bones(bad), Error);
  EXPECT_EQ(node_index(r.nodes, "wrist") >= 0, true);
}

}  // namespace
}  // namespace handforge::render
