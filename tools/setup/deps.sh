#!/usr/bin/env bash
# Installs everything strata needs from Debian 12 packages. Idempotent; needs root (or sudo).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
packages=(
  build-essential cmake ninja-build pkg-config git
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers vulkan-tools glslang-tools
  libglm-dev libtinygltf-dev libeigen3-dev nlohmann-json3-dev libstb-dev libgtest-dev
  assimp-testmodels  # real glTF/PLY models (and broken ones) for scenes, tests and fuzz seeds
  clang-14 libfuzzer-14-dev  # the loaders' libFuzzer targets (tools/setup/fuzz.sh)
  libglfw3-dev libimgui-dev xvfb xauth  # strata-view (GLFW window, Dear ImGui panel), its tests under xvfb-run
  libcli11-dev  # the command lines of vkbench and strata-anim (tools/common/cli_support.h)
  python3-matplotlib  # vkbench --charts draws with tools/vkbench/plot_charts.py
)
command -v npm >/dev/null || packages+=(npm)  # fetches the Stanford bunny (npm "bunny") and gltf-validator

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
fetch_npm() {
  # The Stanford bunny for the bunny-in-a-cube scene, into third_party/ (not committed).
  if [ ! -f "$root/third_party/npm/node_modules/bunny/index.js" ]; then
    echo "deps: fetching the npm package bunny"
    npm install --prefix "$root/third_party/npm" --no-audit --no-fund --silent bunny@1.0.1 >/dev/null ||
      echo "deps: could not fetch the npm package bunny; the bunny scene and its tests will be skipped" >&2
  fi
  # The Khronos glTF validator (npm package gltf-validator) for the skin export test.
  if [ ! -f "$root/third_party/npm/node_modules/gltf-validator/package.json" ]; then
    echo "deps: fetching the npm package gltf-validator"
    npm install --prefix "$root/third_party/npm" --no-audit --no-fund --silent gltf-validator@2.0.0-dev.3.10 >/dev/null ||
      echo "deps: could not fetch the npm package gltf-validator; the glTF validator test will be skipped" >&2
  fi
}
if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#packages[@]} packages already installed"
  fetch_npm
  exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "deps: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  SUDO="sudo"
fi
echo "deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fetch_npm
