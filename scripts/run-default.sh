#!/usr/bin/env bash
# The main job: install what is missing, build (Release), and mesh the embedded default model
# (the catalog's engine block) end to end: the model is generated as a TetGen mesh of about
# 20 k tets (the paper's "tet input"), then `hexflow mesh` runs the whole method (frame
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
# The default model: the catalog's engine block (bores, crank tunnel, crankcase) at 20 k tets.
"$hexflow" gen engine_block -o "$out/model.mesh" --tets 20000 --force
"$hexflow" info "$out/model.mesh"
"$hexflow" mesh "$out/model.mesh" -o "$out/hexdom.mesh" --report "$out/report.json" --dump "$out/stages" --force
"$hexflow" check "$out/hexdom.mesh" --ref "$out/model.mesh" --tets "$out/stages/tprime.mesh"
echo "results in $out: hexdom.mesh (open it in Gmsh or convert it to .vtu with 'hexflow convert'), report.json, stages/"
