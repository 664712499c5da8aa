#!/usr/bin/env bash
# Benchmarks behind BENCHMARKS.md (not part of the test suite). Needs ../shared/scenarios.
# Each case: wall time, peak memory (/usr/bin/time -v) and the run's own figures.
# usage: scripts/bench.sh [RUNS]      (default 5 runs a case; the median is quoted)
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS=${1:-5}
S=../shared/scenarios
BIN=target/release/grainpack
cargo build --release --locked -q
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT

case_() {
    local label=$1; shift
    local walls=() peaks=()
    for i in $(seq "$RUNS"); do
        /usr/bin/time -v -o "$OUT/time.txt" "$BIN" run "$@" --out "$OUT/run" -q
        walls+=("$(awk -F': ' '/Elapsed \(wall clock\)/ {n=split($2,a,":"); s=0; for(k=1;k<=n;k++) s=s*60+a[k]; print s}' "$OUT/time.txt")")
        peaks+=("$(awk -F': ' '/Maximum resident set size/ {print $2}' "$OUT/time.txt")")
    done
    local wall peak
    wall=$(printf '%s\n' "${walls[@]}" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
    peak=$(printf '%s\n' "${peaks[@]}" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
    python3 - "$label" "$wall" "$peak" "$OUT/run/metrics.json" <<'PY'
import json, sys
label, wall, peak, path = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
m = json.load(open(path))
t = m["time_s"]
n = m["n"]
print(f"| {label} | {n} | {m['density']:.4f} | {m['coordination']:.3f} | {wall:.2f} | {t['packing']:.2f} "
      f"| {n / t['packing']:.0f} | {peak / 1024:.0f} | {peak * 1024 / n:.0f} |")
PY
}

echo "| case | disks | density | Z | wall s (median of $RUNS) | packing s | disks/s | peak MiB | bytes/disk |"
echo "|---|---|---|---|---|---|---|---|---|"
case_ "bagi2005 AF16" $S/bagi2005.toml --set method.variant=AF16
case_ "bagi2005 AFMesh" $S/bagi2005.toml --set method.variant=AFMesh
case_ "bagi2005 AFMeshOLS" $S/bagi2005-ols.toml
case_ "bagi2005 AFMeshOLSIS" $S/bagi2005.toml
case_ "bagi2005-densify" $S/bagi2005-densify.toml
case_ "ratio-1-6-strip AFMeshOLSIS" $S/ratio-1-6-strip.toml
case_ "strip 2500x50 AF16" $S/ratio-1-2-strip.toml --set method.variant=AF16
case_ "strip 2500x50 AFMesh" $S/ratio-1-2-strip.toml --set method.variant=AFMesh
case_ "strip 2500x50 AFMeshOLSIS" $S/ratio-1-2-strip.toml
RUNS=1
# scaling: squares holding about 10^4, 10^5 and 10^6 disks (radii 0.2-0.4)
for side in 59.4 188 594; do
    case_ "square ${side} AFMeshOLSIS" $S/ratio-1-2-strip.toml --set "domain.max=[$side, $side]"
done
for side in 59.4 188 594; do
    case_ "square ${side} AFMesh" $S/ratio-1-2-strip.toml --set "domain.max=[$side, $side]" --set method.variant=AFMesh
done
# complex containers (polygons with holes, silhouettes, the Berea micro-CT slice)
RUNS=${1:-5}
case_ "af-holes-2d AFMeshOLSISBS" $S/af-holes-2d.toml
case_ "af-dragon-2d AFMeshOLSISBS" $S/af-dragon-2d.toml
RUNS=${BEREA_RUNS:-3}
case_ "af-berea-slice AFMeshOLSIS" $S/af-berea-slice.toml
