#!/usr/bin/env bash
# Builds lightguide and runs it on the bundled PMMA rod example.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh -DLIGHTGUIDE_BUILD_TESTS=OFF -DLIGHTGUIDE_BUILD_BENCH=OFF
out=results/pmma_rod_led
./build/cli/lightguide run examples/pmma_rod_led.json -o "$out"
echo "results written to $(pwd)/$out (summary.json, exit.csv, exit.exr)"
