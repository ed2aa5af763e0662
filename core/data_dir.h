#pragma once
// Where the bundled data lives (models/, configs/, third_party/libhand/; docs/design.md §1
// "Installed layout"): an installed binary <prefix>/bin/handforge finds it in
// <prefix>/share/handforge/, relative to its own location, so a prefix may be moved or copied; a
// binary inside the build tree it was built in uses that checkout's assets/ instead.
#include <string>

namespace handforge {

// The folder holding models/, configs/ and third_party/ (no trailing slash). Throws Error naming
// the running binary and the folder it looked for when there is none.
std::string data_dir();

}  // namespace handforge
