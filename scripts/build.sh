#!/usr/bin/env bash
# build.sh DIR [cmake args...]: configure (Ninja) and build hexflow into DIR.
set -euo pipefail
dir=$1; shift
cmake -S "$(dirname "$0")/.." -B "$dir" -G Ninja "$@" >/dev/null
cmake --build "$dir" -j "$(nproc)"
