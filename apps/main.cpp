// handforge: the command line. Verbs register themselves (apps/verb.h); main() only parses,
// dispatches and maps errors to one line on stderr and a non-zero exit (docs/design.md §3).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <exception>
#include <filesystem>
#include <new>
#include <iostream>
#include <string_view>

#include "apps/verb.h"
#include "core/error.h"
#include "handforge/version.h"

namespace handforge::apps {
std::vector<VerbEntry>& verb_registry() {
  static std::vector<VerbEntry> registry;
  return registry;
}
}  // namespace handforge::apps

int main(int argc, char** argv) {
  using namespace handforge;
  CLI::App app{"handforge: 3D hand pose from depth: render, generate, annotate, train, evaluate.\n"
               "Run 'handforge <verb> --help' for the options of a verb."};
  app.set_version_flag("--version", std::string("handforge ") + kVersion);
  app.require_subcommand(1);
  auto& registry = apps::verb_registry();
  std::sort(registry.begin(), registry.end(),
            [](const apps::VerbEntry& a, const apps::VerbEntry& b) { return a.name < b.name; });
  // Sorted, so a group ("dataset") is set up before its sub-verbs ("dataset merge").
  for (auto& verb : registry) {
    CLI::App* parent = &app;
    for (std::string_view rest = verb.name; rest.find(' ') != std::string_view::npos;) {
      const auto space = rest.find(' ');
      parent = parent->get_subcommand(std::string(rest.substr(0, space)));
      rest.remove_prefix(space + 1);
    }
    verb.setup(*parent);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // One line, like every other error (CLI11's own printer adds a second line).
    std::cerr << "handforge: " << e.what() << " (see --help)\n";
    return e.get_exit_code();
  } catch (const Error& e) {
    std::cerr << "handforge: " << e.what() << "\n";
    return 1;
  } catch (const std::filesystem::filesystem_error& e) {
    // The library names files in its own errors; this is a file operation it did not wrap.
    std::cerr << "handforge: " << e.path1().string() << ": " << e.code().message() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "handforge: out of memory: the input asks for more than this machine has (a count, an image "
                 "size or a file too large; docs/reliability.md \"Resource limits\")\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "handforge: unexpected error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
