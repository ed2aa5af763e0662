#pragma once
// Each verb of the `handforge` command line lives in its own file under apps/ and registers itself
// here with a static Verb object; main.cpp builds the CLI11 app from the registry.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace handforge::apps {

// Adds the verb's subcommand to `app`; the subcommand's callback does the work and may throw
// handforge::Error, which main() prints as one line and turns into exit code 1.
// A name with spaces is a sub-verb: "dataset stats" is set up inside the subcommand "dataset"
// (which its own file registers as the verb "dataset"), so each sub-verb has a file of its own.
using VerbSetup = std::function<void(CLI::App& app)>;

struct VerbEntry {
  std::string name;
  VerbSetup setup;
};

std::vector<VerbEntry>& verb_registry();

struct Verb {
  Verb(std::string name, VerbSetup setup) {
    verb_registry().push_back({std::move(name), std::move(setup)});
  }
};

}  // namespace handforge::apps
