// handforge model: hand models (apps/model_build.cpp, apps/model_info.cpp) and the estimator model
// files handforge train writes (apps/model_merge.cpp, apps/model_refine.cpp).
#include "apps/verb.h"

namespace handforge::apps {
namespace {

const Verb model_verb("model", [](CLI::App& app) {
  app.add_subcommand("model", "Build or inspect hand models (skinned meshes); merge the model shards of handforge train --shard; refit an STR model's kinematic refinement.")->require_subcommand(1);
});

}  // namespace
}  // namespace handforge::apps
