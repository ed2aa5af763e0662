#!/usr/bin/env bash
# Installs every build, test and tool dependency of handforge from Debian's packages (docs/design.md §2).
# Safe to run repeatedly; skips apt-get when everything is already present.
set -euo pipefail
packages=(
  build-essential cmake pkg-config git
  libassimp-dev libembree-dev libopenexr-dev libopenimageio-dev libeigen3-dev libopencv-dev
  libtbb-dev libcgal-dev libgmp-dev libmpfr-dev openimageio-tools
  libcli11-dev nlohmann-json3-dev libspdlog-dev libfmt-dev libcpp-httplib-dev
  libmatio-dev zlib1g-dev
  libdeflate-dev
  # `handforge run --source openni2|oni:FILE` (optional in CMake; installed so that path is built and
  # tested: the package's test device "Dummy" stands in for a sensor)
  libopenni2-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  # the sanitized test run and the libFuzzer harnesses (scripts/build.sh fuzz, scripts/fuzz.sh)
  clang
  # the annotator's browser test (tests/web): Playwright (playwright-core from npm) drives Debian's Chromium
  chromium
  # the Python package (python/, docs/python.md): its runtime, the torch adapter, its tests and an
  # offline venv install
  python3-numpy python3-pil python3-pytest python3-torch python3-venv python3-setuptools python3-pip
  # the real Slurm test (tests/slurm/run.sh): a one-node cluster of Debian's Slurm and munge
  slurm-wlm munge
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js >= 20 with npm for the browser test; an existing installation (e.g. NodeSource's, which
# bundles npm) is kept, Debian's packages are installed only when there is none.
command -v node >/dev/null && command -v npm >/dev/null || missing+=(nodejs npm)
if [ ${#missing[@]} -gt 0 ]; then
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $sudo_cmd apt-get update -qq
  $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "install-deps: all ${#packages[@]} packages present"
fi
