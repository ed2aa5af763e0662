// handforge bench: the group of end-to-end performance reports (apps/bench_<name>.cpp).
#include "apps/verb.h"

namespace handforge::apps {
namespace {

const Verb bench_verb("bench", [](CLI::App& app) {
  app.add_subcommand("bench", "End-to-end performance reports (docs/PERFORMANCE.md)")->require_subcommand(1);
});

}  // namespace
}  // namespace handforge::apps
