// The module picture of docs/design.md §1, checked on every include of the source tree:
// core <- render <- generator <- {annotator, estimator} <- apps, and inside a module the folders
// form a directed acyclic graph (no folder includes from a folder that includes it back).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace handforge {
namespace {

namespace fs = std::filesystem;

// A module's level: a file may include only modules of a lower level, or its own.
const std::map<std::string, int> kLevel = {
    {"core", 0}, {"render", 1}, {"generator", 2}, {"annotator", 3}, {"estimator", 3}, {"apps", 4}};

struct Include {
  std::string from;  // repository path of the including file
  std::string to;    // the quoted include path
};

std::vector<Include> project_includes(const std::string& module) {
  static const std::regex include_line(R"(^\s*#\s*include\s+"([^"]+)\")");
  std::vector<Include> out;
  const fs::path root(HANDFORGE_SOURCE_DIR);
  for (const auto& entry : fs::recursive_directory_iterator(root / module)) {
    const std::string ext = entry.path().extension().string();
    if (!entry.is_regular_file() || (ext != ".h" && ext != ".cpp")) continue;
    std::ifstream in(entry.path());
    std::string line;
    std::smatch m;
    while (std::getline(in, line))
      if (std::regex_search(line, m, include_line))
        out.push_back({fs::relative(entry.path(), root).generic_string(), m[1].str()});
  }
  return out;
}

std::string first_component(const std::string& path) { return path.substr(0, path.find('/')); }
std::string folder_of(const std::string& path) { return fs::path(path).parent_path().generic_string(); }

TEST(Layering, NoModuleIncludesOneAboveOrBesideIt) {
  std::vector<std::string> violations;
  for (const auto& [module, level] : kLevel)
    for (const Include& inc : project_includes(module)) {
      const auto target = kLevel.find(first_component(inc.to));
      if (target == kLevel.end() || target->first == module) continue;
      if (target->second >= level) violations.push_back(inc.from + " -> " + inc.to);
    }
  EXPECT_TRUE(violations.empty()) << ::testing::PrintToString(violations);
}

// Depth-first search for a cycle in the folder graph of one module; returns the folders on it.
bool find_cycle(const std::map<std::string, std::set<std::string>>& edges, const std::string& node,
                std::map<std::string, int>& state, std::vector<std::string>& path) {
  state[node] = 1;  // on the current path
  path.push_back(node);
  const auto it = edges.find(node);
  if (it != edges.end())
    for (const std::string& next : it->second) {
      if (state[next] == 1) {
        path.push_back(next);
        return true;
      }
      if (state[next] == 0 && find_cycle(edges, next, state, path)) return true;
    }
  state[node] = 2;  // done, no cycle through it
  path.pop_back();
  return false;
}

TEST(Layering, FoldersOfAModuleFormNoCycle) {
  for (const auto& [module, level] : kLevel) {
    std::map<std::string, std::set<std::string>> edges;
    for (const Include& inc : project_includes(module))
      if (first_component(inc.to) == module && folder_of(inc.from) != folder_of(inc.to))
        edges[folder_of(inc.from)].insert(folder_of(inc.to));
    std::map<std::string, int> state;
    for (const auto& [folder, targets] : edges) {
      std::vector<std::string> path;
      if (state[folder] == 0 && find_cycle(edges, folder, state, path))
        ADD_FAILURE() << module << ": folders include each other: " << ::testing::PrintToString(path);
    }
  }
}

// The checks above must see the tree: a wrong root would pass them vacuously.
TEST(Layering, SeesTheSourceTree) {
  EXPECT_GT(project_includes("render").size(), 100u);
  EXPECT_GT(project_includes("estimator").size(), 100u);
}

}  // namespace
}  // namespace handforge
