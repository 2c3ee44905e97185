#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer build of the core library and its test suite
# (the reduced set CI runs: the CGAL-heavy spec and generator suites take ~20 min under ASan;
# run them with `cmake --build build-asan --target lightguide_tests cli_tests` when needed).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLIGHTGUIDE_SANITIZE=ON \
  -DLIGHTGUIDE_BUILD_BENCH=OFF > build-asan.log 2>&1 || { cat build-asan.log; exit 1; }
cmake --build build-asan -j"$(nproc)" --target core_tests >> build-asan.log 2>&1 ||
  { tail -n 80 build-asan.log; exit 1; }
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
# The convergence-rate tests, the error-honesty suite and the scale checks that need millions of
# photons for their power are statistics, not memory: left to the optimised suite (lighter tests
# run the same code paths here).
./build-asan/tests/core/core_tests --gtest_filter='-sppm.*kernel_rmse*:error_honesty.*:sppm.plane_mirror*:sppm.classic_kernels*:sppm.wide_cones*:path_tracer.camera_inside*:path_tracer.light_passes*:lens_guiding.guided_images*:lens_guiding.guided_rod*:lens_guiding.a_lone*'
