#!/usr/bin/env bash
# Peer benchmark: Blender Cycles against lightguide's luminance camera at equal time (not in CI).
# See bench/cycles/README.md. Run as root on Debian (installs blender with apt-get if missing):
#   bash scripts/bench-cycles.sh
# Environment (all optional):
#   LIGHTGUIDE    lightguide binary (build/cli/lightguide)
#   OUT           work folder (build/bench-cycles; build/ is git-ignored)
#   CACHE         reference-image cache (OUT/cache)
#   SCENES        which scenes: "end lens" (both)
#   SAMPLES       Cycles samples per pixel of the timed render (256); SEED its seed (1)
#   REF_SAMPLES   samples of each reference render of the lens scene (16384)
#   REF_SPLITS    independent reference renders (seeds 1001...), averaged; their spread
#                 estimates the reference's own noise (4)
#   REF_CSVS      space-separated reference images to use instead of rendering them
#                 (e.g. a long lightguide run's eye.csv, which carries stderr_cd_m2)
#   LG_METHODS    lightguide runs: space-separated NAME=SOLVER_JSON (JSON without spaces); each
#                 gets time_limit_s = the Cycles render time (with no passes or photons given, a
#                 run goes on until the time limit). Default: the default method (auto) and path.
#   LG_THREADS    lightguide --threads (2: what Cycles gets)
#   CALIBRATE     0 skips the calibration renders (bench/cycles/calibrate.py) run first
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
LIGHTGUIDE=${LIGHTGUIDE:-$ROOT/build/cli/lightguide}
OUT=${OUT:-$ROOT/build/bench-cycles}
CACHE=${CACHE:-$OUT/cache}
SCENES=${SCENES:-end lens}
SAMPLES=${SAMPLES:-256}
SEED=${SEED:-1}
REF_SAMPLES=${REF_SAMPLES:-16384}
REF_SPLITS=${REF_SPLITS:-4}
REF_CSVS=${REF_CSVS:-}
LG_THREADS=${LG_THREADS:-2}
if [ -z "${LG_METHODS:-}" ]; then
  LG_METHODS='default={} path={"method":"path"}'
fi

CY="$ROOT/bench/cycles"
COMPARE=(python3 "$CY/compare.py")

if ! command -v blender >/dev/null 2>&1; then
  echo "== installing blender (apt-get)"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends blender
fi
if [ ! -x "$LIGHTGUIDE" ]; then
  echo "lightguide binary not found: $LIGHTGUIDE (set LIGHTGUIDE, or build first)" >&2
  exit 1
fi
mkdir -p "$OUT" "$CACHE"

if [ "${CALIBRATE:-1}" != 0 ]; then
  echo "== calibration (bench/cycles/calibrate.py): emission factor and thin-lens aperture"
  blender -b --factory-startup -noaudio -P "$CY/calibrate.py" -- "$OUT/calibration.json" >"$OUT/calibration.log" 2>&1 ||
    { tail -20 "$OUT/calibration.log" >&2; exit 1; }
  grep '^calibrate.py:' "$OUT/calibration.log"
  echo
fi

cycles() {  # cycles SPEC PREFIX SAMPLES SEED
  blender -b --factory-startup -noaudio -P "$CY/render_rod.py" -- "$1" "$2" "$3" "$4" >"$2.log" 2>&1 ||
    { tail -20 "$2.log" >&2; echo "cycles render failed: $2.log" >&2; exit 1; }
  grep '^render_rod.py:' "$2.log" || true
}

render_seconds() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["render_seconds"])' "$1"; }

with_solver() {  # with_solver SPEC SOLVER_JSON T OUT_SPEC
  python3 - "$@" <<'EOF'
import json, sys
spec, solver, t, out = sys.argv[1], json.loads(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
with open(spec) as f:
    s = json.load(f)
solver["time_limit_s"] = t
s["solver"] = solver
with open(out, "w") as f:
    json.dump(s, f, indent=1)
EOF
}

# lightguide_runs SPEC TAG T: runs every LG_METHODS entry for T seconds; appends NAME=CSV,TIMING to RUNS
lightguide_runs() {
  local spec=$1 tag=$2 t=$3 entry name solver dir
  for entry in $LG_METHODS; do
    name=${entry%%=*}
    solver=${entry#*=}
    dir="$OUT/$tag-lg-$name"
    rm -rf "$dir" "$dir.json"
    with_solver "$spec" "$solver" "$t" "$dir.json"
    if ! msg=$("$LIGHTGUIDE" validate "$dir.json" 2>&1); then
      echo "   lightguide ($name) cannot run this spec yet: $msg"
      continue
    fi
    echo "== lightguide $name, time limit $t s"
    "$LIGHTGUIDE" run "$dir.json" -o "$dir" --quiet --threads "$LG_THREADS" >"$dir.log" 2>&1 ||
      { tail -20 "$dir.log" >&2; echo "lightguide run failed: $dir.log" >&2; exit 1; }
    RUNS+=("lightguide-$name=$dir/eye.csv,$dir/timing.json")
  done
}

if [[ " $SCENES " == *" end "* ]]; then
  spec="$ROOT/examples/bench/rod_end_view.json"
  echo "== rod_end_view: Cycles $SAMPLES spp"
  cycles "$spec" "$OUT/end-cycles" "$SAMPLES" "$SEED"
  T=$(render_seconds "$OUT/end-cycles.json")
  RUNS=("cycles-$SAMPLES=$OUT/end-cycles.csv,$OUT/end-cycles.json")
  lightguide_runs "$spec" end "$T"
  echo
  echo "rod_end_view: every pixel against the exact Le (1-R)/(1+R), Le = 100 cd/m^2, n = 1.49, 30 deg"
  "${COMPARE[@]}" exact --ior 1.49 --incidence-deg 30 --le 100 --json "$OUT/end-compare.json" "${RUNS[@]}"
  echo
fi

if [[ " $SCENES " == *" lens "* ]]; then
  spec="$ROOT/examples/bench/rod_small_led_lens.json"
  REFS=()
  if [ -n "$REF_CSVS" ]; then
    read -r -a REFS <<<"$REF_CSVS"
  else
    key=$( (cat "$spec" "$CY/render_rod.py"; blender --version 2>/dev/null | head -1; echo "$REF_SAMPLES") | sha256sum | cut -c1-16)
    for ((i = 1; i <= REF_SPLITS; i++)); do
      ref="$CACHE/lens-ref-$key-$REF_SAMPLES-s$((1000 + i))"
      if [ ! -f "$ref.csv" ]; then
        echo "== rod_small_led_lens: reference $i/$REF_SPLITS, Cycles $REF_SAMPLES spp (cached in $CACHE)"
        cycles "$spec" "$ref" "$REF_SAMPLES" $((1000 + i))
      fi
      REFS+=("$ref.csv")
    done
  fi
  echo "== rod_small_led_lens: Cycles $SAMPLES spp"
  cycles "$spec" "$OUT/lens-cycles" "$SAMPLES" "$SEED"
  T=$(render_seconds "$OUT/lens-cycles.json")
  RUNS=("cycles-$SAMPLES=$OUT/lens-cycles.csv,$OUT/lens-cycles.json")
  lightguide_runs "$spec" lens "$T"
  echo
  echo "rod_small_led_lens: 8 x 8-pixel block means against the reference's"
  REFARGS=()
  for r in "${REFS[@]}"; do REFARGS+=(--ref "$r"); done
  "${COMPARE[@]}" blocks "${REFARGS[@]}" --block 8 --json "$OUT/lens-compare.json" "${RUNS[@]}"
fi
