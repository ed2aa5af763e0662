// handforge model info: load a skinned hand mesh (glTF 2 / .glb, FBX, Collada, ... through assimp)
// as the renderer would (render/hand/rig_loader) and report its size, the joint mapping found, what
// stayed unmapped, its bounds and hand length, and whether it is watertight.
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "apps/verb.h"
#include "core/error.h"
#include "render/hand/mesh_checks.h"
#include "render/hand/rig_loader.h"

namespace handforge::apps {
namespace {

using namespace handforge::render;

struct InfoArgs {
  std::string file;
  std::string bone_map;
  std::string side = "auto";
  double units = 0.0;
  bool json = false;
};

std::string side_text(Side s) { return s == Side::kLeft ? "left" : "right"; }

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

void run_info(const InfoArgs& args) {
  RigLoadOptions options;
  options.bone_map = args.bone_map;
  options.units_scale = args.units;
  if (args.side == "left") options.side = Side::kLeft;
  else if (args.side == "right") options.side = Side::kRight;
  RigLoadSummary s;
  const HandModel model = load_hand_model(args.file, options, &s);
  const MeshTopologyReport topo = check_topology(model.mesh);
  const PosedSkeleton rest = forward_kinematics(model.skeleton, HandPose{});
  std::vector<std::string> unmapped_joints;
  for (int j = 0; j < kJointCount; ++j)
    if (s.joint_node[j].empty()) unmapped_joints.emplace_back(joint_name(j));

  if (args.json) {
    nlohmann::json out;
    out["file"] = s.path;
    out["meshes"] = s.meshes;
    out["vertices"] = s.vertices;
    out["triangles"] = s.triangles;
    out["bones"] = s.rig_bones;
    out["convention"] = s.convention;
    out["side"] = side_text(s.side);
    out["side_reason"] = s.side_reason;
    out["units_scale"] = s.units_scale;
    out["units_reason"] = s.units_reason;
    out["parts_from_colours"] = s.parts_from_colours;
    out["mirrored_skin"] = s.mirrored_skin;
    for (int j = 0; j < kJointCount; ++j)
      out["joints"][std::string(joint_name(j))] = {{"node", s.joint_node[j]},
                                                   {"source", s.joint_source[j]},
                                                   {"position_m", vec(rest.joints[j])}};
    out["unmapped_joints"] = unmapped_joints;
    out["unmapped_bones"] = nlohmann::json::array();
    for (size_t i = 0; i < s.unmapped_bones.size(); ++i)
      out["unmapped_bones"].push_back(
          {{"bone", s.unmapped_bones[i]},
           {"weights_to_part", std::string(part_code(bone_part(s.unmapped_bone_target[i])))}});
    out["bounds_m"] = {{"min", vec(s.bounds.min())}, {"max", vec(s.bounds.max())}};
    out["hand_length_m"] = s.hand_length;
    out["watertight"] = topo.watertight;
    out["topology"] = {{"boundary_edges", topo.boundary_edges},
                       {"nonmanifold_edges", topo.nonmanifold_edges},
                       {"degenerate_triangles", topo.degenerate_triangles},
                       {"components", topo.components},
                       {"euler_characteristic", topo.euler_characteristic}};
    std::cout << out.dump(2) << "\n";
    return;
  }
  std::ostringstream o;
  o << std::fixed << std::setprecision(4);
  const Eigen::Vector3d lo = s.bounds.min(), hi = s.bounds.max(), size = hi - lo;
  o << "file          " << s.path << "\n"
    << "meshes        " << s.meshes << "\n"
    << "vertices      " << s.vertices << "\n"
    << "triangles     " << s.triangles << "\n"
    << "rig bones     " << s.rig_bones.size() << "\n"
    << "convention    " << s.convention << "\n"
    << "side          " << side_text(s.side) << " (" << s.side_reason << ")"
    << (s.mirrored_skin ? ", the file displays its mesh mirrored" : "") << "\n"
    << "units         " << s.units_scale << " m per file unit (" << s.units_reason << ")\n"
    << "parts         " << (s.parts_from_colours ? "from COLOR_0 part colours" : "from skin weights")
    << "\n"
    << "hand length   " << s.hand_length << " m (wrist to middle tip)\n"
    << "bounds        (" << lo.x() << ", " << lo.y() << ", " << lo.z() << ") .. (" << hi.x()
    << ", " << hi.y() << ", " << hi.z() << ") m, size " << size.x() << " x " << size.y() << " x "
    << size.z() << " m\n"
    << "watertight    " << (topo.watertight ? "yes" : "no") << " (boundary edges "
    << topo.boundary_edges << ", non-manifold edges " << topo.nonmanifold_edges
    << ", components " << topo.components << ")\n"
    << "joints (canonical -> rig node, how it was found):\n";
  for (int j = 0; j < kJointCount; ++j)
    o << "  " << std::left << std::setw(12) << joint_name(j) << " " << std::setw(24)
      << (s.joint_node[j].empty() ? "-" : s.joint_node[j]) << " " << s.joint_source[j] << "\n";
  o << "unmapped joints: " << (unmapped_joints.empty() ? "none" : "") ;
  for (size_t i = 0; i < unmapped_joints.size(); ++i)
    o << (i ? ", " : "") << unmapped_joints[i];
  o << (unmapped_joints.empty() ? "" : " (extrapolated from the last bone)") << "\n";
  o << "rig bones at no canonical joint (their weights go to part): "
    << (s.unmapped_bones.empty() ? "none" : "");
  for (size_t i = 0; i < s.unmapped_bones.size(); ++i)
    o << (i ? ", " : "") << s.unmapped_bones[i] << " -> "
      << part_code(bone_part(s.unmapped_bone_target[i]));
  o << "\n";
  std::cout << o.str();
}

const Verb model_info_verb("model info", [](CLI::App& model) {
  auto args = std::make_shared<InfoArgs>();
  auto* cmd = model.add_subcommand(
      "info",
      "Load a skinned hand mesh (glTF 2 / .glb, FBX, Collada .dae, anything assimp reads) as the\n"
      "renderer would and report triangles, vertices, bones, the mapping of its bones onto the 21\n"
      "canonical joints (and what stayed unmapped), the bounding box and hand length in metres, and\n"
      "whether the mesh is watertight. Bone names of LibHand, OpenXR/WebXR, Mixamo, rigify, MANO,\n"
      "Biped and generic thumb/index/middle/ring/pinky rigs are recognised; --bone-map fixes the\n"
      "rest.");
  cmd->add_option("file", args->file, "model file")->required();
  cmd->add_option("--bone-map", args->bone_map,
                  "JSON object {canonical joint name: rig bone name}, e.g. "
                  "{\"wrist\": \"Hand_R\", \"index_mcp\": \"Index1_R\"}; joint names: wrist, "
                  "thumb_cmc, thumb_mcp, thumb_ip, thumb_tip, index_mcp .. index_tip, middle_*, "
                  "ring_*, little_*");
  cmd->add_option("--side", args->side,
                  "which hand the rig is: auto (bone names, then bind pose, then file name), left, "
                  "right")
      ->check(CLI::IsMember({"auto", "left", "right"}))
      ->capture_default_str();
  cmd->add_option("--units", args->units,
                  "metres per file unit; 0 = automatic (m, cm or mm by hand size, else scaled to "
                  "the reference hand length)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "print the report as JSON");
  cmd->callback([args] { run_info(*args); });
});

}  // namespace
}  // namespace handforge::apps
