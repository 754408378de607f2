#!/usr/bin/env bash
# The main job: install what is missing, build (Release), and run hexflow end to end on the
# embedded default model. Until the whole pipeline lands this runs its furthest stages: the
# model is generated, tetrahedralized (the paper's "tet input"), described, its frame field
# (stage 1) computed, and its tets recombined (stage 3b; on TetGen's tets rather than on the
# PGP point set's T', which needs the stages still to come, so few hexes are expected).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" "$root/build" -DCMAKE_BUILD_TYPE=Release -DHEXFLOW_BUILD_TESTS=OFF -DHEXFLOW_BUILD_BENCH=OFF
out="$root/build/default"
mkdir -p "$out"
hexflow="$root/build/bin/hexflow"
"$hexflow" gen lblock -o "$out/model.off" --force
"$hexflow" tetrahedralize "$out/model.off" -o "$out/model.mesh" --force
"$hexflow" info "$out/model.mesh"
"$hexflow" frames "$out/model.mesh" -o "$out/frames.vtu" --report "$out/frames.json" --force
"$hexflow" recombine "$out/model.mesh" -o "$out/hexdom.mesh" --report "$out/recombine.json" --force
"$hexflow" info "$out/hexdom.mesh"
