"""Every scenario of ``examples/`` runs with ``grainpack run`` from a user's clone.

Each example is copied, with its ``data/`` folder, into a temporary folder outside the
repository (so that nothing can come from ``../shared``) and run there with the
grainpack binary (``GRAINPACK_BIN``, else ``target/release/grainpack``). The run must
exit 0, pack at least one particle, write every file its ``[output] formats`` names,
and leave no pair overlapping by more than ``OVERLAP_REL_MAX`` of ``r_i + r_j``
(recomputed here from ``particles.csv``) and, for the domains simple enough to test
here, no particle across the wall.
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial import cKDTree

try:
    import tomllib
except ImportError:  # Python < 3.11
    import tomli as tomllib

REPO = Path(__file__).resolve().parents[2]
EXAMPLES = REPO / "examples"
SCENARIOS = sorted(EXAMPLES.glob("*.toml"))

#: Largest overlap a pair may keep, relative to ``r_i + r_j`` (XProtoSphere's final passes
#: leave at most 1e-4; the advancing front places disks tangent to round-off).
OVERLAP_REL_MAX = 1e-4
#: How far a particle may reach across a box, circle, sphere or cylinder wall, relative
#: to its radius.
OUTSIDE_REL_MAX = 1e-6
#: Seconds an example may take (each runs in a few seconds on the project's machine).
TIMEOUT_S = 120


def grainpack_bin() -> Path:
    b = os.environ.get("GRAINPACK_BIN")
    return Path(b) if b else REPO / "target" / "release" / "grainpack"


def output_file(fmt: str, name: str) -> str:
    """The file a format writes, as the README's output table names it."""
    return {
        "csv": "particles.csv",
        "json": "metrics.json",
        "contacts": "contacts.csv",
        "vtk": f"{name}.vtk",
        "liggghts": f"{name}.data",
        "yade": f"{name}.yade.txt",
        "svg": f"{name}.svg",
        "png": f"{name}.png",
    }[fmt]


def worst_overlap(pos: np.ndarray, r: np.ndarray) -> float:
    """Largest ``(r_i + r_j - |c_i - c_j|) / (r_i + r_j)`` over all pairs (0 when none overlap)."""
    pairs = cKDTree(pos).query_pairs(2.0 * r.max() * 1.001, output_type="ndarray")
    if len(pairs) == 0:
        return 0.0
    i, j = pairs[:, 0], pairs[:, 1]
    s = r[i] + r[j]
    return float(max(0.0, ((s - np.linalg.norm(pos[i] - pos[j], axis=1)) / s).max()))


def worst_outside(domain: dict, pos: np.ndarray, r: np.ndarray) -> float | None:
    """Largest reach across the wall relative to the radius; None for domains not tested here."""
    t = domain["type"]
    if t == "box":
        lo, hi = np.array(domain["min"], float), np.array(domain["max"], float)
        reach = np.maximum(lo - (pos - r[:, None]), (pos + r[:, None]) - hi).max(axis=1)
    elif t in ("circle", "sphere"):
        reach = np.linalg.norm(pos - np.array(domain["center"], float), axis=1) + r - domain["radius"]
    elif t == "cylinder":
        c = np.array(domain["center"], float)
        radial = np.linalg.norm(pos[:, :2] - c[:2], axis=1) + r - domain["radius"]
        below = c[2] - (pos[:, 2] - r)
        above = pos[:, 2] + r - (c[2] + domain["height"])
        reach = np.maximum(radial, np.maximum(below, above))
    else:
        return None
    return float(max(0.0, (reach / r).max()))


@pytest.fixture(scope="module")
def binary():
    b = grainpack_bin()
    if not b.exists():
        pytest.fail(f"grainpack binary not found at {b}: run `cargo build --release` first")
    return b


@pytest.fixture(scope="module")
def clone(tmp_path_factory):
    """A copy of examples/ outside the repository, as a user's clone has it."""
    dst = tmp_path_factory.mktemp("clone") / "examples"
    shutil.copytree(EXAMPLES, dst)
    return dst


def test_there_are_a_dozen_examples_and_each_is_listed():
    assert len(SCENARIOS) >= 12
    listing = (EXAMPLES / "README.md").read_text()
    for s in SCENARIOS:
        assert f"`{s.name}`" in listing, f"{s.name} is missing from examples/README.md"


@pytest.mark.parametrize("scenario", SCENARIOS, ids=[s.stem for s in SCENARIOS])
def test_example_runs(binary, clone, tmp_path, scenario):
    text = scenario.read_text()
    assert "../shared" not in text, "an example must run from a clone, without ../shared"
    sc = tomllib.loads(text)
    out = tmp_path / "out"
    p = subprocess.run(
        [str(binary), "run", str(clone / scenario.name), "--out", str(out), "--quiet"],
        cwd=tmp_path, capture_output=True, text=True, timeout=TIMEOUT_S,
    )
    assert p.returncode == 0, f"exit {p.returncode}: {p.stderr}"

    name = sc.get("name", scenario.stem)
    formats = sc.get("output", {}).get("formats", ["csv", "json"])
    for fmt in {"csv", "json", *formats}:
        f = out / output_file(fmt, name)
        assert f.is_file() and f.stat().st_size > 0, f"{fmt}: {f.name} not written"

    metrics = json.loads((out / "metrics.json").read_text())
    data = np.loadtxt(out / "particles.csv", delimiter=",", skiprows=1, ndmin=2)
    assert metrics["n"] == len(data) > 0
    dim = sc.get("dimension", 2)
    assert data.shape[1] == dim + 1
    pos, r = data[:, :-1], data[:, -1]
    assert (r > 0).all()
    assert worst_overlap(pos, r) <= OVERLAP_REL_MAX
    outside = worst_outside(sc["domain"], pos, r)
    assert outside is None or outside <= OUTSIDE_REL_MAX, f"a particle reaches {outside} r across the wall"
