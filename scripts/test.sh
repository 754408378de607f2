#!/usr/bin/env bash
# The test job: install what is missing, build and run the whole suite with ctest, then again
# under AddressSanitizer + UndefinedBehaviorSanitizer (which fail the run on any report).
# Label "models" (the pipeline on every catalog model, ~80 s) runs in the Release pass only;
# label "datasets" (the shared models, tens of minutes) only in scripts/test-models.sh.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
jobs=$(nproc)

echo "== Release build and tests"
"$root/scripts/build.sh" "$root/build" -DCMAKE_BUILD_TYPE=Release -DHEXFLOW_BUILD_TESTS=ON -DHEXFLOW_BUILD_BENCH=ON \
  -DHEXFLOW_WERROR=ON
ctest --test-dir "$root/build" -j "$jobs" --output-on-failure -LE datasets

echo "== AddressSanitizer + UndefinedBehaviorSanitizer build and tests"
"$root/scripts/build.sh" "$root/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DHEXFLOW_BUILD_TESTS=ON \
  -DHEXFLOW_BUILD_BENCH=OFF -DHEXFLOW_SANITIZE="address;undefined"
export ASAN_OPTIONS=halt_on_error=1:abort_on_error=1:detect_leaks=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
ctest --test-dir "$root/build-asan" -j "$jobs" --output-on-failure -LE "models|datasets"
