#!/usr/bin/env bash
# Installs the Debian packages m3po builds with, only those that are missing.
# Idempotent and silent when everything is present.
set -euo pipefail
packages=(
  cmake g++ make
  libeigen3-dev
  libboost-dev libboost-program-options-dev libboost-iostreams-dev libboost-filesystem-dev
  libgtest-dev
  libmujoco-dev libqhull-dev
  libegl-dev libegl-mesa0 libgl1-mesa-dri libpng-dev
  gnuplot-nox libgnuplot-iostream-dev
  libxml2-utils
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib
  clang libclang-rt-14-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
