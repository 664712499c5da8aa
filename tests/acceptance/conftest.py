"""Shared fixtures of the acceptance tests: the grainpack binary, ../shared, verify.py.

Where ../shared is absent (a user's clone) the tests skip with a note; in strict mode
(``GRAINPACK_STRICT=1``, or ``CI=true``, as ``.ci/run`` sets) they fail instead, so CI
cannot pass green without its acceptance data.
"""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SHARED = Path(os.environ.get("GRAINPACK_SHARED", REPO.parent / "shared"))
STRICT = os.environ.get("GRAINPACK_STRICT") == "1" or os.environ.get("CI") == "true"


def grainpack_bin() -> Path:
    b = os.environ.get("GRAINPACK_BIN")
    return Path(b) if b else REPO / "target" / "release" / "grainpack"


@pytest.fixture(scope="session")
def binary():
    b = grainpack_bin()
    if not b.exists():
        pytest.fail(f"grainpack binary not found at {b}: run `cargo build --release` first")
    return b


@pytest.fixture(scope="session")
def shared():
    if not (SHARED / "scenarios").is_dir():
        message = f"acceptance data not found at {SHARED} (../shared is only present in the project's CI)"
        if STRICT:
            pytest.fail(f"{message}; GRAINPACK_STRICT=1 makes this a failure")
        pytest.skip(f"{message}: skipped")
    return SHARED


def run_grainpack(binary, scenario, out, *sets, check=True, timeout=900):
    cmd = [str(binary), "run", str(scenario), "--out", str(out), "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    if check and p.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} exited {p.returncode}: {p.stderr}")
    return p


def verify(shared, scenario, particles, *flags):
    p = subprocess.run(
        [sys.executable, str(shared / "tools" / "verify.py"), str(scenario), str(particles), "--json", *flags],
        capture_output=True, text=True, timeout=900,
    )
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


def max_abs_overlap(particles):
    """Largest overlap |ci - cj| < ri + rj (absolute length), recomputed from the CSV."""
    import numpy as np
    from scipy.spatial import cKDTree

    data = np.loadtxt(particles, delimiter=",", skiprows=1, ndmin=2)
    pos, r = data[:, :-1], data[:, -1]
    tree = cKDTree(pos)
    pairs = tree.query_pairs(2.0 * r.max() * 1.001, output_type="ndarray")
    if len(pairs) == 0:
        return 0.0, float(r.min())
    i, j = pairs[:, 0], pairs[:, 1]
    gap = np.linalg.norm(pos[i] - pos[j], axis=1) - (r[i] + r[j])
    return float(max(0.0, -gap.min())), float(r.min())


#: The 2D outlines of ../shared/data/shapes (issue 4), packed by shape_scenario.
SHAPES = sorted((SHARED / "data" / "shapes" / "kiri2d_alpha_shapes").glob("*.geojson")) if SHARED.is_dir() else []


def shape_scenario(shared, folder, shape):
    """A scenario file in `folder` packing outline `shape` as issue 4 did (scale 100, radii
    0.2-0.8, AFMeshOLSISBS)."""
    src = shared / "data" / "shapes" / "kiri2d_alpha_shapes" / f"{shape}.geojson"
    scen = folder / f"{shape}.toml"
    scen.write_text(
        f"""name = "{shape}"
dimension = 2
seed = 1
[domain]
type = "polygon"
file = "{src}"
scale = 100.0
[radii]
type = "uniform"
min = 0.2
max = 0.8
[method]
algorithm = "advancing-front"
variant = "AFMeshOLSISBS"
ols_trigger = {{ porosity = 0.222, sides = 5 }}
"""
    )
    return scen
