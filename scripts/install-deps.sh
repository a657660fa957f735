#!/usr/bin/env bash
# Installs every Debian 12 package Tandem needs to build, test and run, then the front end's npm
# packages (web/package.json, versions pinned by web/package-lock.json) into <build dir>/npm.
# Idempotent: packages already present are not touched, apt is not called at all when nothing
# is missing, and npm only when the lock file changed. Usage: install-deps.sh [build dir]
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${1:-build}"

packages=(
  build-essential cmake pkg-config clang-format
  libeigen3-dev libmujoco-dev libqhull-dev libgl-dev
  liborocos-kdl-dev liburdfdom-dev liburdfdom-headers-dev
  coinor-libcbc-dev libalglib-dev cyclonedds-dev cyclonedds-tools
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libfmt-dev libboost-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libfastrtps-dev libfastcdr-dev
  chromium
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# Node and npm may come from Debian (nodejs, npm) or from NodeSource (nodejs alone): ask for
# Debian's only when there is no npm at all.
command -v npm >/dev/null || missing+=(nodejs npm)

if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}" >&2
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
    sudo="sudo"
  fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -q
  $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# npm packages: the page's three.js and uPlot, and the ecosystem libraries the Node tests check
# our formats with. Installed from the lock file (npm ci) into the build, once per lock file.
npm_dir="$build_dir/npm"
if ! cmp -s web/package-lock.json "$npm_dir/package-lock.json"; then
  echo "install-deps: npm packages into $npm_dir" >&2
  mkdir -p "$npm_dir"
  cp web/package.json web/package-lock.json "$npm_dir/"
  (cd "$npm_dir" && npm ci --no-audit --no-fund --loglevel=error)
fi
