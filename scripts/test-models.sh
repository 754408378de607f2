#!/usr/bin/env bash
# The pipeline up to T' on every catalog model and every model of ../shared/datasets (issue 6's
# acceptance on real models; too long for the test command). Uses the Release build of
# scripts/test.sh (build/), building it first if absent.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
if [[ ! -x "$root/build/bin/test_remesh_models" ]]; then
  "$root/scripts/install-deps.sh"
  "$root/scripts/build.sh" "$root/build" -DCMAKE_BUILD_TYPE=Release -DHEXFLOW_BUILD_TESTS=ON
fi
ctest --test-dir "$root/build" --output-on-failure -L "models|datasets"
