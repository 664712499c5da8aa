#!/usr/bin/env bash
# Build grainpack and run every test: Rust unit, property and CLI tests, the Python API
# tests and doctests, the real-client tests (LIGGGHTS, YADE and Box2D read grainpack's
# files and simulate), and the acceptance tests over ../shared (skipped, with a note,
# where ../shared is absent), the examples/ scenarios, and the style checks (rustfmt,
# clippy with -D warnings, scripts/check_structure.py). Installs what it needs: the
# Debian packages liggghts and yade (when missing; as root or through sudo) and a Python
# virtual environment in .venv with the test and checker packages (box2d and meshio
# among them).
#
# Strict mode (GRAINPACK_STRICT=1, and always when CI=true, as .ci/run sets): a missing
# ../shared or DEM client (liggghts, yade) fails the run instead of skipping its tests.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
if [ "${CI:-}" = true ]; then
    export GRAINPACK_STRICT=1
fi
export GRAINPACK_STRICT=${GRAINPACK_STRICT:-0}

step() { printf '\n==> %s\n' "$*"; }

step "style: cargo fmt --check, scripts/check_structure.py"
cargo fmt --all --check
python3 scripts/check_structure.py

step "DEM clients (Debian packages liggghts, yade)"
# Idempotent: installs only what is missing. Without root or sudo the client tests
# skip with the reason instead of failing (in strict mode the run fails here).
missing=()
command -v liggghts >/dev/null 2>&1 || missing+=(liggghts)
command -v yade >/dev/null 2>&1 || missing+=(yade)
require_clients=1
if [ ${#missing[@]} -gt 0 ]; then
    if [ "$(id -u)" -eq 0 ]; then
        as_root=()
    elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
        as_root=(sudo -n)
    else
        as_root=(none)
    fi
    if [ "${as_root[*]-}" = none ]; then
        if [ "$GRAINPACK_STRICT" = 1 ]; then
            echo "cannot install ${missing[*]} (not root, no sudo) and GRAINPACK_STRICT=1: failing" >&2
            exit 1
        fi
        echo "cannot install ${missing[*]} (not root, no sudo): the client tests will skip" >&2
        require_clients=0
    else
        echo "installing ${missing[*]}"
        ${as_root[@]+"${as_root[@]}"} apt-get update -qq
        ${as_root[@]+"${as_root[@]}"} env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
    fi
fi

step "Python environment (.venv)"
if [ ! -x .venv/bin/python ]; then
    python3 -m venv .venv
fi
.venv/bin/python -m pip install --quiet --upgrade pip
.venv/bin/python -m pip install --quiet "maturin>=1.9.4,<2" numpy pytest hypothesis scipy shapely trimesh rtree pillow box2d meshio tqdm libigl tifffile pandas pyarrow "dask[dataframe,distributed]"

if [ "$GRAINPACK_STRICT" = 1 ]; then
    require_clients=1
fi

step "cargo build --release"
cargo build --release --locked

step "cargo clippy (every crate and target, -D warnings)"
cargo clippy --workspace --all-targets --release --locked -- -D warnings

step "cargo test (core, io, cli)"
cargo test --release --locked --workspace --exclude grainpack-py

step "Python package (maturin develop)"
VIRTUAL_ENV="$ROOT/.venv" PATH="$ROOT/.venv/bin:$PATH" .venv/bin/maturin develop --release --locked --quiet

export GRAINPACK_BIN="$ROOT/target/release/grainpack"
# two runs: each suite has its own conftest module
step "pytest: Python API and doctests"
.venv/bin/python -m pytest -q -rs python/tests --doctest-modules python/grainpack "$@"
step "pytest: real DEM clients (LIGGGHTS, YADE, Box2D) and report pictures"
GRAINPACK_REQUIRE_CLIENTS=$require_clients .venv/bin/python -m pytest -q -rs tests/clients "$@"
step "pytest: examples/ (every scenario runs from a clone, without ../shared)"
.venv/bin/python -m pytest -q -rs tests/examples "$@"
step "pytest: acceptance over ../shared (skipped where ../shared is absent; fails in strict mode)"
.venv/bin/python -m pytest -q -rs tests/acceptance "$@"
step "fuzz: every loader and the scenario parser, ${FUZZ_SECONDS:-15} s each (cargo-fuzz; GRAINPACK_SKIP_FUZZ=1 skips)"
if [ "${GRAINPACK_SKIP_FUZZ:-0}" = 1 ]; then
    echo "skipped (GRAINPACK_SKIP_FUZZ=1)"
else
    scripts/fuzz.sh --all "${FUZZ_SECONDS:-15}"
fi
