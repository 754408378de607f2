#!/usr/bin/env bash
# install-deps.sh [--test]: installs the Debian 12 packages hexflow needs, only those that are
# missing; --test adds Clang 16 and its runtimes (the sanitizer and fuzzing builds of the tests)
# and what fetches the oneTBB source for the ThreadSanitizer build.
set -euo pipefail
pkgs=(build-essential cmake ninja-build
      libtbb-dev libeigen3-dev libtet1.5-dev libopenvdb-dev libboost-iostreams-dev
      libbenchmark-dev libgtest-dev libcli11-dev nlohmann-json3-dev libfmt-dev)
[ "${1:-}" = --test ] && pkgs+=(clang-16 libclang-rt-16-dev curl xz-utils)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "hexflow: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
