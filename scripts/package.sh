#!/usr/bin/env bash
# Builds the Debian package of handforge (docs/design.md §1 "Installed layout"): a Release build, then
# CPack's DEB generator (cmake/install.cmake). The package installs /usr/bin/handforge and
# /usr/share/handforge/; its Depends line comes from dpkg-shlibdeps (the shared libraries the binary
# links). Prints the .deb's path.
#   scripts/package.sh            (build tree build/release, package under build/package/)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh release >&2
mkdir -p build/package
(cd build/package && cpack --config ../release/CPackConfig.cmake -G DEB > cpack.log) ||
  { cat build/package/cpack.log >&2; exit 1; }
ls build/package/handforge_*.deb
