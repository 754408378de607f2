#!/usr/bin/env bash
# The test job: install what is missing, then three builds of the suite, each run with ctest:
#  1. Release (GCC, -Werror): every test but label "datasets" (the shared models: only in
#     test-models.sh).
#  2. Clang with AddressSanitizer + UndefinedBehaviorSanitizer + libFuzzer coverage: the same
#     tests again (the CAD parts of the catalog through the pipeline included), and each fuzz
#     target for HEXFLOW_FUZZ_SECONDS from its seed corpus.
#  3. Clang with ThreadSanitizer, oneTBB rebuilt with it: the parallel kernels' tests.
# Any sanitizer report fails the run. Unity builds (CMAKE_UNITY_BUILD) halve the build time
# on two cores; everyday builds (build.sh alone) compile file by file.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh" --test
jobs=$(nproc)
start=$SECONDS
stamp() { echo "== [$((SECONDS - start)) s] $*"; }

stamp "Release build and tests"
"$root/scripts/build.sh" "$root/build" -DCMAKE_BUILD_TYPE=Release -DHEXFLOW_BUILD_TESTS=ON -DHEXFLOW_BUILD_BENCH=ON \
  -DHEXFLOW_WERROR=ON -DCMAKE_UNITY_BUILD=ON
ctest --test-dir "$root/build" -j "$jobs" --output-on-failure -LE datasets

clang=(-DCMAKE_CXX_COMPILER=clang++-16 -DCMAKE_BUILD_TYPE=RelWithDebInfo
       -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" -DHEXFLOW_BUILD_TESTS=ON -DHEXFLOW_BUILD_BENCH=OFF
       -DHEXFLOW_WERROR=ON -DCMAKE_UNITY_BUILD=ON)

stamp "AddressSanitizer + UndefinedBehaviorSanitizer build, tests and fuzzing"
"$root/scripts/build.sh" "$root/build-asan" "${clang[@]}" -DHEXFLOW_SANITIZE="address;undefined" -DHEXFLOW_FUZZ=ON
export ASAN_OPTIONS=halt_on_error=1:abort_on_error=1:detect_leaks=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export LSAN_OPTIONS=suppressions=$root/cmake/lsan-suppressions.txt:print_suppressions=0
ctest --test-dir "$root/build-asan" -j "$jobs" --output-on-failure -LE datasets

stamp "ThreadSanitizer build and tests"
"$root/scripts/build-tbb-tsan.sh" "$root/build-tsan-tbb"
"$root/scripts/build.sh" "$root/build-tsan" "${clang[@]}" -DHEXFLOW_SANITIZE=thread \
  -DTBB_DIR="$root/build-tsan-tbb/lib/cmake/TBB"
export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1
ctest --test-dir "$root/build-tsan" -j "$jobs" --output-on-failure
stamp "all passed"
