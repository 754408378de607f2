#!/usr/bin/env bash
# The main job: install what is missing, build (Release), and mesh the embedded default model
# (the catalog's L-shaped block) end to end: the model is generated as a closed surface,
# tetrahedralized (the paper's "tet input"), then `hexflow mesh` runs the whole method (frame
# field, curl correction, PGP, point set, boundary remeshing, T', recombination) and writes the
# hex-dominant mesh, a JSON report of every stage and the intermediates, prints the paper's
# Table I row and checks the result against the input.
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
"$hexflow" mesh "$out/model.mesh" -o "$out/hexdom.mesh" --report "$out/report.json" --dump "$out/stages" --force
"$hexflow" check "$out/hexdom.mesh" --ref "$out/model.off"
echo "results in $out: hexdom.mesh (open it in Gmsh or convert it to .vtu with 'hexflow convert'), report.json, stages/"
