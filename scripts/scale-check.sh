#!/usr/bin/env bash
# Builds lightguide and runs the two scale examples (examples/scale/: a 5.7 million triangle prism
# film pipe and a panel with 10,000 holes), printing per case: triangles, build time (wall clock
# of the run minus the tracing), tracing time, peak resident memory (GNU time), photons/s and ray
# segments/s (timing.json). Not part of the test suite: about 10 minutes on 2 cores, under 3 GiB.
#
#   bash scripts/scale-check.sh [PHOTONS]     (default 100000 per case)
#   LIGHTGUIDE=path/to/lightguide bash scripts/scale-check.sh   uses that binary, no build
#   SCALE_OUT=dir                             where runs go (default results/scale)
set -euo pipefail
cd "$(dirname "$0")/.."
photons=${1:-100000}
out=${SCALE_OUT:-results/scale}
if [ -z "${LIGHTGUIDE:-}" ]; then
  bash scripts/build.sh -DLIGHTGUIDE_BUILD_TESTS=OFF -DLIGHTGUIDE_BUILD_BENCH=OFF
  LIGHTGUIDE=./build/cli/lightguide
fi
[ -x /usr/bin/time ] || { echo "scale-check: /usr/bin/time missing (Debian package time)" >&2; exit 1; }
mkdir -p "$out"
printf '%-22s %10s %9s %9s %9s %11s %13s\n' case triangles build_s trace_s peak_GiB photons/s segments/s
for spec in examples/scale/prism_pipe_5M.json examples/scale/perforated_10k_holes.json; do
  name=$(basename "$spec" .json)
  rm -rf "${out:?}/$name"
  /usr/bin/time -v -o "$out/$name.time" "$LIGHTGUIDE" run "$spec" -o "$out/$name" \
    --photons "$photons" --quiet
  python3 - "$out/$name" "$out/$name.time" "$name" "$photons" <<'EOF'
import json, re, sys
run, time_file, name, photons = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
t = open(time_file).read()
rss_kib = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", t).group(1))
wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): ([\d:.]+)", t).group(1)
secs = 0.0
for part in wall.split(":"):
    secs = secs * 60 + float(part)
timing = json.load(open(run + "/timing.json"))
summary = json.load(open(run + "/summary.json"))
triangles = sum(p["triangles"] for g in summary["resolved_spec"]["geometry"]
                for p in g.get("derived", {}).get("parts", {}).values())
trace = timing["seconds"]
print(f"{name:22s} {triangles:10d} {secs - trace:9.1f} {trace:9.1f} {rss_kib / 2**20:9.2f} "
      f"{photons / trace:11.0f} {timing['segments_per_second']:13.0f}")
EOF
done
