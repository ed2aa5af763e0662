#!/usr/bin/env bash
# The installed layout (docs/design.md §1 "Installed layout"): `cmake --install` into a fresh
# prefix, that prefix copied elsewhere (so neither the checkout nor the install location is where
# the binary runs from), then `handforge render` and `handforge generate` run from an unrelated
# folder. Checks that the recorded model is the copy's, that generate writes the bytes of the
# build-tree binary, and that a binary without its share/handforge/ refuses with one line instead of
# reading the checkout.
#
# Usage: run.sh BUILD_DIR        (the build tree's handforge is BUILD_DIR/handforge)
set -euo pipefail
build=$(cd "$1" && pwd)
tmp=$(mktemp -d /tmp/handforge-install.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
unset HANDFORGE_MODEL

cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log"
for f in bin/handforge share/handforge/models/default_hand.glb share/handforge/models/fitting_hand.glb \
         share/handforge/models/coarse_fitting_hand.glb \
         share/handforge/configs/default.json share/handforge/third_party/libhand/hand_right.dae \
         share/handforge/third_party/libhand/NOTICE.md; do
  [ -f "$tmp/prefix/$f" ] || fail "cmake --install did not install $f"
done
cp -a "$tmp/prefix" "$tmp/moved"
rm -rf "$tmp/prefix"
hf=$tmp/moved/bin/handforge
mkdir "$tmp/work"
cd "$tmp/work"

"$hf" render --posture open --out hand > render.log
model=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["model"])' hand.json)
[ "$model" = "$tmp/moved/share/handforge/models/default_hand.glb" ] ||
  fail "render recorded model '$model', expected the installed copy's $tmp/moved/share/handforge/models/default_hand.glb"

config=$tmp/moved/share/handforge/configs/default.json
"$hf" generate --config "$config" --count 3 --out installed --quiet
"$build/handforge" generate --config "$config" --count 3 --out built --quiet
diff -r installed built > /dev/null || fail "the installed binary's corpus differs from the build tree's"

mkdir -p "$tmp/bare/bin"
cp "$hf" "$tmp/bare/bin/"
if "$tmp/bare/bin/handforge" render --posture open --out bare 2> bare.err; then
  fail "a binary without share/handforge/ rendered (it must not fall back to the checkout)"
fi
grep -q "no bundled data folder $tmp/bare/share/handforge" bare.err || fail "unexpected refusal: $(cat bare.err)"
[ "$(wc -l < bare.err)" -eq 1 ] || fail "refusal is not one line: $(cat bare.err)"
[ ! -e bare.json ] || fail "the refused render wrote bare.json"
echo "installed, moved and ran from $tmp/work: model $model"
