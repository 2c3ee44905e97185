#!/usr/bin/env bash
# Writes fuzz/corpus/checkpoint/: for each method, the solver state of a run of
# fuzz/checkpoint_specs/METHOD.json stopped after one pass (round), as the checkpoint fuzzer
# reads it: one byte 2*method+1 (forward 0, sppm 1, auto 2, path 3), then the state.
# Usage: fuzz/make_checkpoint_seeds.sh [LIGHTGUIDE]   (default build/cli/lightguide)
set -euo pipefail
cd "$(dirname "$0")/.."
exe=${1:-build/cli/lightguide}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p fuzz/corpus/checkpoint
k=0
for m in forward sppm auto path; do
  "$exe" run "fuzz/checkpoint_specs/$m.json" -o "$tmp/$m" -q --stop-after 1 > /dev/null 2>&1 || [ $? = 130 ]
  python3 - "$tmp/$m/checkpoint.lgck" "fuzz/corpus/checkpoint/$m" "$k" <<'PY'
import struct, sys
data = open(sys.argv[1], "rb").read()
body = data.split(b"\n", 2)[2]            # after the magic and checksum lines
n = struct.unpack("<Q", body[:8])[0]      # the header JSON, length-prefixed
state_len = struct.unpack("<Q", body[8 + n:16 + n])[0]
state = body[16 + n:16 + n + state_len]
open(sys.argv[2], "wb").write(bytes([2 * int(sys.argv[3]) + 1]) + state)
PY
  k=$((k + 1))
done
ls -l fuzz/corpus/checkpoint
