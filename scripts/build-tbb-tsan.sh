#!/usr/bin/env bash
# build-tbb-tsan.sh PREFIX: oneTBB built with ThreadSanitizer, installed under PREFIX.
# ThreadSanitizer only sees synchronization in instrumented code: with Debian's libtbb (not
# instrumented) every hand-off between TBB worker threads looks like a data race. So the TSan
# pass builds the very source of Debian's libtbb-dev (onetbb 2021.8.0, pinned by its checksum;
# Debian's patches touch only tests and other architectures) with -fsanitize=thread.
# Idempotent: does nothing when PREFIX already holds it.
set -euo pipefail
prefix=$1
version=2021.8.0
sha256=7e9111b8bb59c8800bf6d0b06afe7b0891937443d2dae1ee1101c8e2ede6a7ef
url=http://deb.debian.org/debian/pool/main/o/onetbb/onetbb_${version}.orig.tar.xz
[ -f "$prefix/lib/cmake/TBB/TBBConfig.cmake" ] && exit 0
work=$prefix.src
rm -rf "$work" && mkdir -p "$work"
echo "hexflow: building oneTBB $version with ThreadSanitizer (Debian's source)"
curl -fsSL --retry 3 -o "$work/tbb.tar.xz" "$url"
echo "$sha256  $work/tbb.tar.xz" | sha256sum -c --quiet
tar -xJf "$work/tbb.tar.xz" -C "$work"
cmake -S "$work/oneTBB-$version" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang-16 -DCMAKE_CXX_COMPILER=clang++-16 -DCMAKE_INSTALL_PREFIX="$prefix" \
  -DTBB_SANITIZE=thread -DTBB_TEST=OFF -DTBB_EXAMPLES=OFF -DTBBMALLOC_BUILD=OFF -DTBB_STRICT=OFF \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" >/dev/null
cmake --build "$work/build" -j "$(nproc)"
cmake --install "$work/build" >/dev/null
rm -rf "$work"
