#!/usr/bin/env bash
# Builds lightguide with its tests and runs the whole suite through CTest; then builds the
# libFuzzer targets in build-libfuzzer/ (clang, ASan+UBSan) and runs each for a short time on its
# seeds plus once over the kept crash inputs (ctest -L fuzz). Without clang it fails, unless
# LIGHTGUIDE_NO_FUZZ=1 asks to skip the fuzz smoke tests.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh -DLIGHTGUIDE_BUILD_TESTS=ON
(cd build && ctest --output-on-failure -j"$(nproc)" --timeout 900)

if command -v clang++ > /dev/null; then
  cmake -S . -B build-libfuzzer -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DLIGHTGUIDE_BUILD_FUZZ=ON -DLIGHTGUIDE_BUILD_TESTS=OFF -DLIGHTGUIDE_BUILD_BENCH=OFF \
    > build-libfuzzer.log 2>&1 || { cat build-libfuzzer.log; exit 1; }
  cmake --build build-libfuzzer -j"$(nproc)" --target fuzz_spec_loader fuzz_stl_reader fuzz_off_reader fuzz_checkpoint \
    fuzz_obj_reader >> build-libfuzzer.log 2>&1 || { tail -n 80 build-libfuzzer.log; exit 1; }
  # One at a time: each fuzzer uses a core, and the smoke time is wall-clock.
  (cd build-libfuzzer && ctest --output-on-failure -L fuzz -j1)
elif [ "${LIGHTGUIDE_NO_FUZZ:-}" = "1" ]; then
  echo "clang++ not found: fuzz smoke tests skipped (LIGHTGUIDE_NO_FUZZ=1)"
else
  # install-deps.sh installs clang; a missing compiler must not pass as a clean run.
  echo "clang++ not found: the fuzz smoke tests cannot run (set LIGHTGUIDE_NO_FUZZ=1 to skip them)" >&2
  exit 1
fi
