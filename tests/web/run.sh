#!/usr/bin/env bash
# ctest entry of the browser test: installs playwright-core from the committed lock file (npm ci,
# into tests/web/node_modules, git-ignored; no browser is downloaded: Debian's /usr/bin/chromium is
# driven), then runs annotate_ui.test.mjs.
#   tests/web/run.sh HANDFORGE_BINARY WORK_DIR [--screenshots DIR]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
if [ ! -f "$here/node_modules/playwright-core/package.json" ] || [ "$here/package-lock.json" -nt "$here/node_modules/.package-lock.json" ]; then
  (cd "$here" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error)
fi
[ -x /usr/bin/chromium ] || { echo "run.sh: /usr/bin/chromium missing (scripts/install-deps.sh installs it)" >&2; exit 1; }
exec node "$here/annotate_ui.test.mjs" "$@"
