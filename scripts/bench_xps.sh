#!/usr/bin/env bash
# XProtoSphere heavy runs checked with verify.py (not part of scripts/test.sh; the tables of
# BENCHMARKS.md come from scripts/bench.sh, this script adds verify.py's figures):
#   scripts/bench_xps.sh [scenarios|meshes|all] [OUT_DIR]
# scenarios: xps-box-3d, xps-armadillo-small, xps-bunny-A/B/C as written, each timed with
#            /usr/bin/time -v and checked with ../shared/tools/verify.py;
# meshes:    every mesh of ../shared/data/meshes/ with distribution A scaled by 1.58 (about
#            50,000 spheres in the bunny at fit = 1 when the sizes follow the target):
#            packs, or is refused with its defect
#            (a mesh refused because its parts overlap is then packed with
#            domain.allow_self_intersection = true, for the record, unless
#            XPS_ALLOWED=0).
# Needs a release build and a Python with numpy, scipy, trimesh, rtree (.venv by default).
set -uo pipefail
cd "$(dirname "$0")/.."
WHAT=${1:-all}
OUT=${2:-target/bench-xps}
BIN=${GRAINPACK_BIN:-target/release/grainpack}
PY=${PYTHON:-.venv/bin/python}
SHARED=${GRAINPACK_SHARED:-../shared}
mkdir -p "$OUT"
cargo build --release --locked -q

summary() { # dir scenario
    "$PY" - "$1" "$2" <<'PYEOF'
import json, sys
d, scen = sys.argv[1], sys.argv[2]
m = json.load(open(f"{d}/metrics.json"))
try:
    v = json.load(open(f"{d}/verify.json"))
except Exception:
    v = {}
t = m["time_s"]
print(f"{m['name']}: n={m['n']} porosity={m['porosity']:.4f} mean_rel_overlap={m['overlap']['mean_rel']:.3e} "
      f"max_rel={m['overlap']['max_rel']:.3e} bhd={m['psd']['bhattacharyya']:.3e} jsd={m['psd']['jensen_shannon']:.3e} "
      f"kld={m['psd']['kullback_leibler']:.3e} time={t['total']:.1f}s (setup {t['setup']:.1f}, prototypes {t['prototypes']:.1f}, "
      f"relaxation {t['relaxation']:.1f}) verify: outside_worst={v.get('containment', {}).get('worst_rel')} "
      f"mean_overlap={v.get('overlap', {}).get('mean_rel_over_all_particles')}")
PYEOF
}

if [ "$WHAT" = scenarios ] || [ "$WHAT" = all ]; then
    for s in xps-box-3d xps-armadillo-small xps-bunny-A xps-bunny-B xps-bunny-C; do
        d="$OUT/$s"
        /usr/bin/time -v "$BIN" run "$SHARED/scenarios/$s.toml" --out "$d" --quiet 2> "$d.time" || echo "$s: exit $?"
        grep -E "Elapsed|Maximum resident" "$d.time"
        "$PY" "$SHARED/tools/verify.py" "$SHARED/scenarios/$s.toml" "$d/particles.csv" --json > "$d/verify.json"
        summary "$d" "$s"
    done
fi

if [ "$WHAT" = meshes ] || [ "$WHAT" = all ]; then
    for m in "$SHARED"/data/meshes/*.obj "$SHARED"/data/meshes/*.ply; do
        name=$(basename "$m")
        d="$OUT/mesh-${name%.*}"
        mkdir -p "$d"
        cat > "$d/scenario.toml" <<TOML
name = "mesh-${name%.*}"
dimension = 3
seed = 1
[domain]
type = "mesh"
file = "$(realpath "$m")"
fit = 1.0
[radii]
type = "histogram"
edges   = [0.00474, 0.00948, 0.0158, 0.0237]
weights = [0.90, 0.09, 0.01]
[method]
algorithm = "xprotosphere"
overlap_tolerance = 0.6
relax = { steps = 1000 }
TOML
        if "$BIN" run "$d/scenario.toml" --out "$d" --quiet 2> "$d/stderr"; then
            "$PY" "$SHARED/tools/verify.py" "$d/scenario.toml" "$d/particles.csv" --json > "$d/verify.json"
            summary "$d" "$name"
        else
            echo "$name: refused: $(cat "$d/stderr")"
            if [ "${XPS_ALLOWED:-1}" != 0 ] && grep -q "intersects itself" "$d/stderr"; then
                # for the record: packed anyway (verify.py's closest-face sign calls the
                # spheres beside a buried surface outside)
                a="$d-allowed"
                mkdir -p "$a"
                if "$BIN" run "$d/scenario.toml" --out "$a" --quiet --set domain.allow_self_intersection=true 2> "$a/stderr"; then
                    "$PY" "$SHARED/tools/verify.py" "$d/scenario.toml" "$a/particles.csv" --json > "$a/verify.json"
                    summary "$a" "$name (allow_self_intersection)"
                fi
            fi
        fi
    done
fi
