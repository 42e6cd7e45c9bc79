#!/usr/bin/env bash
# Installs twintrace's Debian 12 build and test dependencies when they are missing.
# Idempotent and quiet when there is nothing to do. Needs root (or sudo) only to install.
set -euo pipefail

PACKAGES=(build-essential cmake ninja-build pkg-config python3
          libembree-dev libtbb-dev libglm-dev libopenimageio-dev openimageio-tools libpng-dev libopenexr-dev
          libtinyxml2-dev libgtest-dev libbenchmark-dev libcli11-dev nlohmann-json3-dev
          python3-venv python3-pip
          libglfw3-dev libgl-dev libimgui-dev xvfb xauth xdotool libgl1-mesa-dri)  # viewer + its window tests

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "setup: installing ${missing[*]}" >&2
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done" >&2
