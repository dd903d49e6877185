#!/usr/bin/env bash
# Idempotent dependency installer for ridanet on Debian 12: installs only what is missing.
# Every dependency comes from Debian's apt (see DEVELOPERS.md, "Ground rules").
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git python3 iproute2 util-linux procps
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  cyclonedds-dev cyclonedds-tools
  libeigen3-dev libcli11-dev libtomlplusplus-dev nlohmann-json3-dev
  libspdlog-dev libfmt-dev libcpp-httplib-dev libboost-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev
  nodejs chromium
)

# ridanet monitor's browser assets (uPlot) and the browser test's driver (playwright-core), pinned
# in tools/monitor/package-lock.json; `npm ci` installs exactly those, from the npm registry.
npm_deps() {
  local dir
  dir="$(cd "$(dirname "$0")/.." && pwd)/tools/monitor"
  if [ -f "$dir/node_modules/.package-lock.json" ] &&
     [ ! "$dir/package-lock.json" -nt "$dir/node_modules/.package-lock.json" ]; then
    echo "install-deps: npm packages of tools/monitor present"
    return
  fi
  if ! command -v npm >/dev/null; then  # Debian packs npm apart from nodejs (18, enough here)
    echo "install-deps: installing npm"
    ${SUDO:-} apt-get install -y -qq --no-install-recommends npm
  fi
  echo "install-deps: npm ci in tools/monitor"
  (cd "$dir" && npm ci --no-audit --no-fund)
}

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  npm_deps
  exit 0
fi

echo "install-deps: installing ${#missing[@]} missing package(s): ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
npm_deps
echo "install-deps: done"
