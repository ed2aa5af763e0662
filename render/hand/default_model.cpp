#include "render/hand/default_model.h"

#include <cstdlib>

#include "render/hand/rig_loader.h"

#ifndef HANDFORGE_SOURCE_DIR
#error "HANDFORGE_SOURCE_DIR must be defined for the render library (CMakeLists.txt)"
#endif

namespace handforge::render {

std::string default_model_path() {
  if (const char* env = std::getenv("HANDFORGE_MODEL"); env && *env) return env;
  return std::string(HANDFORGE_SOURCE_DIR) + "/assets/models/default_hand.glb";
}

HandModel load_model_or_default(const std::string& path_or_empty, Side side) {
  const std::string path = path_or_empty.empty() ? default_model_path() : path_or_empty;
  HandModel model = load_hand_model(path);
  if (model.skeleton.side != side) model = mirrored(model);
  return model;
}

}  // namespace handforge::render
