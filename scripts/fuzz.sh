#!/usr/bin/env bash
# Fuzz grainpack's input parsers with cargo-fuzz (libFuzzer), one target at a time.
#
#   scripts/fuzz.sh TARGET SECONDS     one target for SECONDS (default 60)
#   scripts/fuzz.sh --all SECONDS      every target for SECONDS each (also: no arguments)
#   scripts/fuzz.sh --list             the targets
#
# Targets: scenario geojson wkt svg image raw mesh (fuzz/fuzz_targets/). Seed corpora are built
# at run time under fuzz/corpus/ (git-ignored) from generated inputs and ../shared when it
# is there. A crash leaves its input in fuzz/artifacts/TARGET/ and makes the script exit 1;
# reproduce with `RUSTC_BOOTSTRAP=1 cargo fuzz run -s none TARGET fuzz/artifacts/TARGET/crash-...`.
#
# Needs: cargo-fuzz (installed here with `cargo install cargo-fuzz --locked` when missing,
# unless FUZZ_NO_INSTALL=1) and a C++ compiler (libFuzzer is built from source by
# libfuzzer-sys). Works on a stable toolchain: RUSTC_BOOTSTRAP=1 enables the nightly flags
# cargo-fuzz passes; no sanitizer is used (the code under test is safe Rust; debug
# assertions are on). Runs under `nice`.
set -euo pipefail
cd "$(dirname "$0")/.."

TARGETS=(scenario geojson wkt svg image raw mesh)
SECONDS_EACH=60
SELECTED=()
case "${1:-}" in
  --list) printf '%s\n' "${TARGETS[@]}"; exit 0 ;;
  ""|--all) SELECTED=("${TARGETS[@]}"); SECONDS_EACH="${2:-60}" ;;
  *)
    if [[ ! " ${TARGETS[*]} " == *" $1 "* ]]; then
      echo "fuzz.sh: unknown target '$1' (targets: ${TARGETS[*]})" >&2; exit 2
    fi
    SELECTED=("$1"); SECONDS_EACH="${2:-60}" ;;
esac
[[ "$SECONDS_EACH" =~ ^[0-9]+$ ]] || { echo "fuzz.sh: SECONDS must be a whole number, got '$SECONDS_EACH'" >&2; exit 2; }

if ! cargo fuzz --version >/dev/null 2>&1; then
  if [[ "${FUZZ_NO_INSTALL:-0}" == 1 ]]; then
    echo "fuzz.sh: cargo-fuzz is not installed (cargo install cargo-fuzz --locked)" >&2; exit 3
  fi
  echo "fuzz.sh: installing cargo-fuzz" >&2
  nice cargo install cargo-fuzz --locked
fi
export RUSTC_BOOTSTRAP=1

SHARED=../shared
echo "fuzz.sh: building seed corpora" >&2
nice cargo run --quiet --release --locked -p grainpack-io --example fuzz_seeds -- fuzz/corpus "$SHARED"

echo "fuzz.sh: building the fuzz targets" >&2
if [[ ${#SELECTED[@]} -eq 1 ]]; then
  nice cargo fuzz build --sanitizer none "${SELECTED[0]}"
else
  nice cargo fuzz build --sanitizer none
fi

failed=()
for t in "${SELECTED[@]}"; do
  mkdir -p "fuzz/corpus/$t" "fuzz/artifacts/$t"
  log="fuzz/artifacts/$t/last-run.log"
  start=$(date +%s)
  touch "$log.start"
  set +e
  nice cargo fuzz run --sanitizer none "$t" "fuzz/corpus/$t" -- \
    -max_total_time="$SECONDS_EACH" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
    -artifact_prefix="fuzz/artifacts/$t/" -print_final_stats=1 >"$log" 2>&1
  rc=$?
  set -e
  took=$(( $(date +%s) - start ))
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1 || true)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || true)
  if [[ $rc -eq 0 ]]; then
    echo "fuzz: $t ok: ${took} s, ${runs:-?} runs, cov ${cov:-?}"
  else
    echo "fuzz: $t FAILED (exit $rc) after ${took} s; log $log; inputs in fuzz/artifacts/$t/"
    grep -E 'panicked|ERROR|SUMMARY|Test unit written' "$log" | head -8 || true
    if ! find "fuzz/artifacts/$t" -type f ! -name 'last-run.log*' -newer "$log.start" | grep -q .; then
      # a stack overflow kills the target before libFuzzer can save the input (its handler
      # runs on the overflowed stack): cargo-fuzz then names the log as the failing input
      echo "fuzz: $t: no input was saved (a SIGSEGV without a report is usually a stack overflow); see docs/fuzzing.md"
    fi
    failed+=("$t")
  fi
  rm -f "$log.start"
done
if [[ ${#failed[@]} -gt 0 ]]; then
  echo "fuzz: ${#failed[@]} target(s) failed: ${failed[*]}"
  exit 1
fi
echo "fuzz: all ${#SELECTED[@]} target(s) ok"
