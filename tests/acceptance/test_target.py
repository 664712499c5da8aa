"""Acceptance of `[target]` (issue 31): ../shared/scenarios/next/target-2d (a box, the 2D
advancing front) and target-3d (a periodic cell, the 3D advancing front) run as written and
reach their porosity within 0.002, by verify.py, with no overlap, every particle inside and
the size distribution at noise level; a sweep over each method's reachable range reaches
every target; a target denser than the method reaches is refused before packing with the
range in the message.

Homogeneity, over the 4 x 4 (x 4) parts of verify.py --strata 4: in the box, verify's own
spread (each particle counted whole in the part of its centre) is at most 0.015; in the
periodic cell, where that count alone spreads by about 0.024 for any arrangement of this
distribution (docs/scenarios.md, "Target"), the exact spread (each part's solid fraction
from the particles' intersection with it, on voxels) is at most 0.01, and verify's is
printed. Without the shake (`shake = 0`) both specimens exceed these limits: the limits see
the gradient the dense pass leaves.
"""
import json
import subprocess
import sys
import tomllib

import numpy as np
import pytest

from conftest import run_grainpack

TOLERANCE = 0.002
PSD_NOISE_MAX = 4.0
STRATA = 4
#: verify.py's spread (by centre) in a box, at most
BOX_CENTRE_SPREAD_MAX = 0.015
#: the exact spread (by intersection) in a periodic cell, at most
CELL_EXACT_SPREAD_MAX = 0.01
#: voxels along each axis of the exact spread (a voxel about a fifth of the smallest radius)
EXACT_VOXELS = {2: 2000, 3: 192}


def exact_strata_std(particles, domain, k=STRATA):
    """The spread (std) over the k^D equal parts of the box or cell of the solid fraction of
    each part, from the particles' intersection with it: a voxel is solid when its centre lies
    in a particle (periodic images wrapped, voxels beyond a wall dropped)."""
    a = np.genfromtxt(particles, delimiter=",", names=True)
    dim = 3 if "z" in a.dtype.names else 2
    pos = np.stack([a[c] for c in "xyz"[:dim]], 1)
    r = a["r"]
    lo, hi = np.array(domain["min"], float), np.array(domain["max"], float)
    periodic = domain["type"] == "periodic"
    n = EXACT_VOXELS[dim]
    h = (hi - lo) / n
    solid = np.zeros((n,) * dim, bool)
    for p, rr in zip(pos - lo, r):
        first = np.floor((p - rr) / h).astype(int)
        last = np.ceil((p + rr) / h).astype(int)
        idx = [np.arange(first[d], last[d]) for d in range(dim)]
        if not periodic:
            idx = [i[(i >= 0) & (i < n)] for i in idx]
        grid = np.meshgrid(*[(i + 0.5) * h[d] - p[d] for d, i in enumerate(idx)], indexing="ij")
        inside = sum(g * g for g in grid) <= rr * rr
        solid[np.ix_(*[np.mod(i, n) for i in idx])] |= inside
    m = n // k
    parts = solid[(slice(0, m * k),) * dim].reshape(*sum([[k, m]] * dim, []))
    return float(parts.mean(axis=tuple(range(1, 2 * dim, 2))).std())


def verify_strata(shared, scen, particles):
    p = subprocess.run(
        [sys.executable, str(shared / "tools" / "verify.py"), str(scen), str(particles), "--json", "--strata", "4"],
        capture_output=True, text=True, timeout=900,
    )
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


def run_target(binary, shared, scen, out, porosity=None):
    sets = [f"target.porosity={porosity}"] if porosity is not None else []
    run_grainpack(binary, scen, out, *sets)
    if porosity is None:
        porosity = tomllib.loads(scen.read_text())["target"]["porosity"]
    v = verify_strata(shared, scen, out / "particles.csv")
    metrics = json.loads((out / "metrics.json").read_text())
    assert abs((1 - v["density"]) - porosity) <= TOLERANCE, (porosity, 1 - v["density"])
    assert v["overlap"]["count"] == 0, v["overlap"]
    assert v["containment"]["violations"] == 0, v["containment"]
    assert v["psd"]["outside_range"] == 0 and v["psd"]["chi2_over_noise"] <= PSD_NOISE_MAX, v["psd"]
    assert abs(metrics["density"] - v["density"]) < 1e-9
    print(f"{scen.name} porosity {porosity}: reached {1 - v['density']:.4f}, n={v['n']}, "
          f"strata std {v['strata']['std']:.4f}, psd noise {v['psd']['chi2_over_noise']:.2f}")
    return v


@pytest.mark.parametrize("name", ["target-2d", "target-3d"])
def test_targets_as_written_are_homogeneous(binary, shared, tmp_path, name):
    scen = shared / "scenarios" / "next" / f"{name}.toml"
    v = run_target(binary, shared, scen, tmp_path)
    domain = tomllib.loads(scen.read_text())["domain"]
    exact = exact_strata_std(tmp_path / "particles.csv", domain)
    print(f"{name}: strata spread by centre (verify.py) {v['strata']['std']:.4f}, exact {exact:.4f}")
    if domain["type"] == "periodic":
        assert exact <= CELL_EXACT_SPREAD_MAX, exact
    else:
        assert v["strata"]["std"] <= BOX_CENTRE_SPREAD_MAX, v["strata"]
        assert exact <= CELL_EXACT_SPREAD_MAX, exact


@pytest.mark.parametrize("name", ["target-2d", "target-3d"])
def test_without_the_shake_the_limits_see_the_gradient(binary, shared, tmp_path, name):
    """The dense pass shrunk alone (`shake = 0`): the 3D front denser near its seed and looser
    where it meets itself across the cell, the 2D front loose along the walls."""
    scen = shared / "scenarios" / "next" / f"{name}.toml"
    run_grainpack(binary, scen, tmp_path, "target.shake=0")
    v = verify_strata(shared, scen, tmp_path / "particles.csv")
    domain = tomllib.loads(scen.read_text())["domain"]
    exact = exact_strata_std(tmp_path / "particles.csv", domain)
    print(f"{name} unshaken: strata spread by centre {v['strata']['std']:.4f}, exact {exact:.4f}")
    if domain["type"] == "periodic":
        assert exact > 1.5 * CELL_EXACT_SPREAD_MAX, exact
    else:
        assert v["strata"]["std"] > BOX_CENTRE_SPREAD_MAX, v["strata"]
    assert "shake" not in json.loads((tmp_path / "metrics.json").read_text())["target"]


@pytest.mark.parametrize("name, porosities", [
    ("target-2d", [0.21, 0.3, 0.45, 0.7]),
    ("target-3d", [0.45, 0.55, 0.7]),
])
def test_a_sweep_over_the_reachable_range(binary, shared, tmp_path, name, porosities):
    scen = shared / "scenarios" / "next" / f"{name}.toml"
    for k, porosity in enumerate(porosities):
        run_target(binary, shared, scen, tmp_path / str(k), porosity)


@pytest.mark.parametrize("name, porosity", [("target-2d", 0.1), ("target-3d", 0.3)])
def test_a_target_too_dense_is_refused_before_packing(binary, shared, tmp_path, name, porosity):
    scen = shared / "scenarios" / "next" / f"{name}.toml"
    p = run_grainpack(binary, scen, tmp_path, f"target.porosity={porosity}", check=False)
    assert p.returncode == 2, p.stderr
    assert "target.porosity" in p.stderr and "reaches solid fraction" in p.stderr, p.stderr
    assert not (tmp_path / "particles.csv").exists()
