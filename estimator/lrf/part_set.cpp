#include "estimator/lrf/part_set.h"

#include "core/error.h"
#include "generator/formats/joint_conversion.h"
#include "render/hand/joint_sets.h"
#include "render/hand/skeleton.h"

namespace handforge::estimator {

void check_part_set(const std::string& name) {
  if (name != "thesis16" && name != "canonical21")
    throw Error("part set '" + name + "': expected thesis16 or canonical21");
}

std::vector<std::string> part_names(const std::string& set) {
  check_part_set(set);
  std::vector<std::string> out;
  if (set == "canonical21") {
    for (int j = 0; j < render::kJointCount; ++j) out.emplace_back(render::joint_name(j));
  } else {
    for (const auto& j : render::joint_set("thesis16").joints) out.emplace_back(j.name);
  }
  return out;
}

std::vector<Eigen::Vector3d> parts_from_joints(const std::string& set, const CanonicalXyz& joints) {
  check_part_set(set);
  if (set == "canonical21") return {joints.begin(), joints.end()};
  return render::map_joints(render::joint_set("thesis16"), joints);
}

std::vector<Eigen::Vector3d> phalanx_centres(const CanonicalXyz& joints) {
  using namespace render;
  static constexpr int kChains[5][4] = {{kThumbCmc, kThumbMcp, kThumbIp, kThumbTip},
                                        {kIndexMcp, kIndexPip, kIndexDip, kIndexTip},
                                        {kMiddleMcp, kMiddlePip, kMiddleDip, kMiddleTip},
                                        {kRingMcp, kRingPip, kRingDip, kRingTip},
                                        {kLittleMcp, kLittlePip, kLittleDip, kLittleTip}};
  std::vector<Eigen::Vector3d> out{parts_from_joints("thesis16", joints).front()};
  for (const auto& chain : kChains)
    for (int bone = 0; bone < 3; ++bone) out.push_back(0.5 * (joints[chain[bone]] + joints[chain[bone + 1]]));
  return out;
}

CanonicalXyz joints_from_parts(const std::string& set, const std::vector<Eigen::Vector3d>& parts) {
  check_part_set(set);
  if (set == "canonical21") {
    CanonicalXyz out;
    for (int j = 0; j < render::kJointCount; ++j) out[j] = parts[j];
    return out;
  }
  return generator::canonical_joints(generator::PublicFormat::kIcvl, parts);  // thesis16 is ICVL's order
}

}  // namespace handforge::estimator
