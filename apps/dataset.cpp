// handforge dataset: the group of dataset operations; each sub-verb is its own file
// (apps/dataset_<name>.cpp, registered as "dataset <name>").
#include "apps/verb.h"

namespace handforge::apps {
namespace {

const Verb dataset_verb("dataset", [](CLI::App& app) {
  auto* cmd = app.add_subcommand("dataset", "Operations on datasets: verify, merge shards, statistics, "
                                            "previews, export to and import from public layouts (docs/formats.md)");
  cmd->require_subcommand(1);
});

}  // namespace
}  // namespace handforge::apps
