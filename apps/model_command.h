#pragma once
// The `model` verb groups subcommands defined in several files (apps/model.cpp: `build`,
// apps/model_info.cpp: `info`). CLI11 lets only one place create a subcommand, so every file asks
// for it here: the first call creates it, later calls return the same one.
#include <CLI/CLI.hpp>

namespace handforge::apps {

// Creates the `model` subcommand of `app`, or returns it when it already exists.
CLI::App& model_command(CLI::App& app);

}  // namespace handforge::apps
