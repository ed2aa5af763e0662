#pragma once
// Joint orders of other datasets as tables over the canonical 21 joints (docs/design.md §4). Each
// dataset joint is an affine combination of canonical joints (weights summing to 1), so a mapping
// commutes with rigid motion and scaling; most are a single canonical joint.
#include <Eigen/Core>
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "render/hand/skeleton.h"

namespace handforge::render {

struct JointTerm {
  int joint;      // canonical joint 0..20
  double weight;  // weights of one dataset joint sum to 1
};

struct DatasetJoint {
  std::string_view name;        // the dataset's own name of the joint
  std::vector<JointTerm> terms;
};

struct JointSet {
  std::string_view name;         // "canonical21", "thesis16", "icvl16", "nyu14", "nyu36", "msra21", "hands21"
  std::string_view description;  // where the order comes from
  std::vector<DatasetJoint> joints;  // in the dataset's file order
};

const std::vector<JointSet>& joint_sets();
// Throws Error listing the known names on an unknown one.
const JointSet& joint_set(std::string_view name);

// The dataset joints (in its order) from the 21 canonical joints.
std::vector<Eigen::Vector3d> map_joints(const JointSet& set,
                                        const std::array<Eigen::Vector3d, kJointCount>& joints);

}  // namespace handforge::render
