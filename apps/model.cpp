// handforge model: the group of hand-model operations (apps/model_build.cpp, apps/model_info.cpp).
#include "apps/verb.h"

namespace handforge::apps {
namespace {

const Verb model_verb("model", [](CLI::App& app) {
  app.add_subcommand("model", "Build or inspect hand models (skinned meshes).")->require_subcommand(1);
});

}  // namespace
}  // namespace handforge::apps
