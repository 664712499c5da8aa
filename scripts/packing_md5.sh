#!/usr/bin/env bash
# md5 of particles.csv for every scenario of ../shared/scenarios: the check that a change
# which should not move a particle moves none. The three full bunnies run in a quick form
# (three insertion rounds of 100 relaxation steps); the rest as written.
#   scripts/packing_md5.sh [BINARY] > md5.txt      then diff two such lists
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BIN=${1:-$ROOT/target/release/grainpack}
SHARED=${GRAINPACK_SHARED:-$ROOT/../shared}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
for scen in "$SHARED"/scenarios/*.toml; do
    name=$(basename "$scen" .toml)
    sets=()
    case "$name" in
        xps-bunny-A|xps-bunny-B|xps-bunny-C) sets=(--set method.insertions=3 --set method.relax.steps=100); name="$name (quick)";;
    esac
    if "$BIN" run "$scen" --out "$TMP/$name" --quiet "${sets[@]}" >/dev/null 2>"$TMP/err"; then
        printf '%s  %s\n' "$(md5sum < "$TMP/$name/particles.csv" | cut -d' ' -f1)" "$name"
    else
        printf 'FAILED  %s: %s\n' "$name" "$(tail -1 "$TMP/err")"
    fi
done
