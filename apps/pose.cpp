// handforge pose: forward kinematics of a named posture or a pose file.
#include <iomanip>
#include <iostream>
#include <numbers>

#include "apps/verb.h"
#include "core/error.h"
#include "render/hand/joint_limits.h"
#include "render/hand/joint_sets.h"
#include "render/hand/kinematics.h"
#include "render/hand/pose_io.h"
#include "render/hand/postures.h"

namespace handforge::apps {
namespace {

using namespace handforge::render;

struct PoseArgs {
  std::string posture;
  std::string file;
  std::string shape_file;
  std::string side;
  std::string joint_set = "canonical21";
  bool clamp = false;
  bool dip_coupling = false;
  bool json = false;
};

nlohmann::json points_json(const std::vector<Eigen::Vector3d>& points) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& p : points) out.push_back({p.x(), p.y(), p.z()});
  return out;
}

void run(const PoseArgs& args) {
  HandPose pose = args.file.empty() ? posture(args.posture) : read_pose_json(args.file);
  const std::string source = args.file.empty() ? "posture " + args.posture : args.file;
  HandShape shape = args.shape_file.empty() ? HandShape{} : read_shape_json(args.shape_file);
  if (!args.side.empty()) shape.side = side_from_name(args.side, "--side");
  LimitOptions limits;
  limits.dip_coupling = args.dip_coupling;
  limits.extra_thumb_dof = pose.angles[kThumbMcpAbd] != 0.0;
  if (args.clamp) pose = clamp_to_limits(pose, limits);
  std::string violation;
  if (!within_limits(pose, limits, &violation))
    throw Error(source + ": " + violation + " (pass --clamp to clamp it into the limits)");

  const RestSkeleton skeleton = make_rest_skeleton(shape);
  HandPose local = pose;
  local.translation.setZero();
  local.rotation.setIdentity();
  const JointSet& set = joint_set(args.joint_set);
  const auto model_joints = map_joints(set, forward_kinematics(skeleton, local).joints);
  const auto camera_joints = map_joints(set, forward_kinematics(skeleton, pose).joints);
  const Eigen::VectorXd params = pose_to_vector(pose, limits.extra_thumb_dof);

  if (args.json) {
    nlohmann::json names = nlohmann::json::array();
    for (const auto& j : set.joints) names.push_back(j.name);
    nlohmann::json out = {{"source", source},
                          {"joint_set", set.name},
                          {"joint_names", names},
                          {"joints_model_m", points_json(model_joints)},
                          {"joints_camera_m", points_json(camera_joints)},
                          {"params", std::vector<double>(params.data(), params.data() + params.size())},
                          {"pose", pose_to_json(pose)},
                          {"shape", shape_to_json(shape)}};
    std::cout << out.dump(2) << "\n";
    return;
  }
  std::cout << source << " (" << side_name(shape.side) << " hand, joint set " << set.name
            << "), joints in the model frame (m):\n";
  std::cout << std::fixed << std::setprecision(4);
  for (size_t i = 0; i < model_joints.size(); ++i)
    std::cout << "  " << std::setw(2) << i << " " << std::left << std::setw(18) << set.joints[i].name
              << std::right << std::setw(9) << model_joints[i].x() << std::setw(9)
              << model_joints[i].y() << std::setw(9) << model_joints[i].z() << "\n";
  std::cout << "parameters (translation m, quaternion wxyz, angles deg):\n  ";
  std::cout << std::setprecision(3);
  for (int i = 0; i < params.size(); ++i)
    std::cout << (i < 7 ? params[i] : params[i] * 180.0 / std::numbers::pi)
              << (i + 1 < params.size() ? " " : "\n");
}

const Verb pose_verb("pose", [](CLI::App& app) {
  auto args = std::make_shared<PoseArgs>();
  auto* cmd = app.add_subcommand(
      "pose", "Forward kinematics: print the joints and parameter vector of a posture or pose file");
  auto* p = cmd->add_option("--posture", args->posture, "Named posture (see 'handforge pose --list')");
  auto* f = cmd->add_option("--file", args->file, "Pose JSON file (translation_m, rotation_wxyz, angles_rad|angles_deg)")
                ->check(CLI::ExistingFile);
  p->excludes(f);
  cmd->add_option("--shape", args->shape_file, "Shape JSON file (default: the reference hand)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--side", args->side, "left or right (overrides the shape's side)")
      ->check(CLI::IsMember({"left", "right"}));
  cmd->add_option("--joint-set", args->joint_set,
                  "Joint order to print: canonical21, thesis16, icvl16, nyu14, msra21")
      ->capture_default_str();
  cmd->add_flag("--clamp", args->clamp, "Clamp angles into the anatomical limits instead of failing");
  cmd->add_flag("--dip-coupling", args->dip_coupling, "Require / apply DIP = 2/3 PIP");
  cmd->add_flag("--json", args->json, "Print JSON instead of a table");
  auto list = std::make_shared<bool>(false);
  cmd->add_flag("--list", *list, "List the named postures and exit");
  cmd->callback([args, list] {
    if (*list) {
      for (const auto& n : posture_names()) std::cout << n << "\n";
      return;
    }
    if (args->posture.empty() && args->file.empty())
      throw Error("pose: give --posture NAME or --file POSE.json (see --help)");
    run(*args);
  });
});

}  // namespace
}  // namespace handforge::apps
