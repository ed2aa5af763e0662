// handforge posedb: the group of pose database operations (generator/posedb); each sub-verb is its
// own file (apps/posedb_<name>.cpp, registered as "posedb <name>").
#include "apps/verb.h"

namespace handforge::apps {
namespace {

const Verb posedb_verb("posedb", [](CLI::App& app) {
  auto* cmd = app.add_subcommand("posedb", "Pose database of the annotator (thesis §4.1.1, §5.4.3): build one from a "
                                           "pose sampler, query the nearest poses to observed 3D joints (docs/annotator.md)");
  cmd->require_subcommand(1);
});

}  // namespace
}  // namespace handforge::apps
