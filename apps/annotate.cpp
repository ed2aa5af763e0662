// handforge annotate: the group of annotator operations; each sub-verb is its own file
// (apps/annotate_<name>.cpp, registered as "annotate <name>").
#include "apps/verb.h"

namespace handforge::apps {
namespace {

const Verb annotate_verb("annotate", [](CLI::App& app) {
  auto* cmd = app.add_subcommand("annotate",
                                 "Label real depth captures from a few clicks (thesis §4.1.1, docs/annotator.md): fit "
                                 "(NN pose database match + PSO, tracking), report, simulate-clicks");
  cmd->require_subcommand(1);
});

}  // namespace
}  // namespace handforge::apps
