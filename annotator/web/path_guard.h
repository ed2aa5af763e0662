#pragma once
// Request path safety of the annotator's web server (docs/annotator.md, browser UI): every file the server
// reads on behalf of a request is named relative to the dataset folder and must stay inside it.
// Refused: absolute paths, any ".." component, empty components beyond a trailing slash, NUL or
// backslash characters, and paths whose resolution (following every symlink) leaves the dataset's
// own resolved folder, so a symlink inside the dataset pointing elsewhere does not open it up.
#include <filesystem>
#include <string>

namespace handforge::annotator::web {

class PathGuard {
 public:
  // root: the dataset folder; resolved once (symlinks followed) so checks compare real paths.
  explicit PathGuard(const std::string& root);

  // The real path of `relative` inside the root. Throws Error("<relative>: <why>") naming the rule
  // the path broke: "absolute path", "'..' component", "leaves the dataset folder (symlink)", ...
  // The file need not exist (a missing file is the caller's 404).
  std::filesystem::path resolve(const std::string& relative) const;

  const std::filesystem::path& root() const { return root_; }

 private:
  std::filesystem::path root_;
};

}  // namespace handforge::annotator::web
