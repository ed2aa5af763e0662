#include "render/hand/default_model.h"

#include <cstdlib>

#include "core/data_dir.h"
#include "core/error.h"
#include "render/hand/mesh_order.h"
#include "render/hand/rig_loader.h"

namespace handforge::render {

namespace {
std::string bundled_default_path() { return data_dir() + "/models/default_hand.glb"; }
}  // namespace

std::string default_model_path() {
  if (const char* env = std::getenv("HANDFORGE_MODEL"); env && *env) return env;
  return bundled_default_path();
}

std::string fitting_model_path() { return data_dir() + "/models/fitting_hand.glb"; }

std::string coarse_fitting_model_path() { return data_dir() + "/models/coarse_fitting_hand.glb"; }

bool adopt_parametric_skeleton(HandModel& model, double tolerance_m) {
  if (model.shape) return true;
  HandShape reference;
  reference.side = model.skeleton.side;
  const RestSkeleton parametric = make_rest_skeleton(reference);
  const auto a = forward_kinematics(model.skeleton, HandPose{}).joints;
  const auto b = forward_kinematics(parametric, HandPose{}).joints;
  for (int j = 0; j < kJointCount; ++j)
    if ((a[j] - b[j]).norm() > tolerance_m) return false;
  model.skeleton = parametric;
  model.shape = reference;
  model.bind();
  return true;
}

namespace {

HandModel load_of_side(const std::string& path, Side side, bool must_be_parametric) {
  HandModel model = load_hand_model(path);
  model.mesh = spatially_ordered(model.mesh);  // cache-friendly order for skinning and the BVH
  if (!adopt_parametric_skeleton(model) && must_be_parametric)
    throw Error(path + ": its rest joints do not match the parametric hand skeleton, expected the "
                "output of 'handforge model build' (rebuild it)");
  if (model.skeleton.side != side) model = mirrored(model);
  return model;
}

}  // namespace

HandModel load_model_or_default(const std::string& path_or_empty, Side side) {
  const std::string path = path_or_empty.empty() ? default_model_path() : path_or_empty;
  return load_of_side(path, side, path_or_empty.empty() || path == default_model_path());
}

HandModel load_fitting_model(const std::string& path_or_empty, Side side, bool full_mesh) {
  const std::string path = path_or_empty.empty() ? default_model_path() : path_or_empty;
  if (full_mesh || path != bundled_default_path()) return load_model_or_default(path_or_empty, side);
  return load_of_side(fitting_model_path(), side, true);
}

std::optional<HandModel> load_coarse_fitting_model(const HandModel& fitting_model) {
  if (fitting_model.source != fitting_model_path()) return std::nullopt;
  return load_of_side(coarse_fitting_model_path(), fitting_model.skeleton.side, true);
}

}  // namespace handforge::render
