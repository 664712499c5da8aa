"""No region left unfilled (issue 32): the largest empty disk of a 2D packing is at most
r_max.

``verify.py --empty`` on the box, circle and polygon scenarios of ``../shared/scenarios``
(the quick ones; ratio-1-2-strip's 350,000 disks and the Berea slice are left to
test_advancing_front.py and test_complex_domains.py for time) and on generated
containers with necks narrower than one particle; the outlines of ``../shared/data/shapes``
are checked by test_complex_domains.py, which packs them already. verify.py bounds a polygon's search by
the particles' own extent, which cannot see a region the front never entered; on the
neck containers the largest empty disk is therefore also measured here over the
container's whole box, against the exact distance to its rings.
"""
import json
import math

import pytest

from conftest import run_grainpack, verify

QUICK = [
    "bagi2005",
    "bagi2005-densify",
    "bagi2005-ols",
    "benabbou2008",
    "bidisperse-1.4",
    "lognormal-circle",
    "mono-circle",
    "uniform-rect",
    "ratio-1-6-strip",
    "af-holes-2d",
    "af-dragon-2d",
    "xps-bunny-2d",
]


def check_empty(shared, scen, out):
    v = verify(shared, scen, out / "particles.csv", "--empty")
    e = v["largest_empty"]
    assert e["radius"] <= v["radius"]["max"], e
    assert v["overlap"]["count"] == 0 or "xps" in scen.stem, v["overlap"]
    assert v["containment"]["violations"] == 0, v["containment"]
    return v


@pytest.mark.parametrize("name", QUICK)
def test_shared_scenarios_leave_no_region_empty(binary, shared, tmp_path, name):
    scen = shared / "scenarios" / f"{name}.toml"
    run_grainpack(binary, scen, tmp_path)
    check_empty(shared, scen, tmp_path)


def rooms(n, side, w, length):
    """`n` square rooms in a row joined by channels of width `w` (one ring, counter-clockwise)."""
    y0, y1 = 0.5 * (side - w), 0.5 * (side + w)
    bottom, top = [], []
    for k in range(n):
        x0 = k * (side + length)
        x1 = x0 + side
        if k > 0:
            bottom.append((x0, y0))
            top.append((x0, y1))
        bottom += [(x0, 0.0), (x1, 0.0)]
        top += [(x0, side), (x1, side)]
        if k + 1 < n:
            bottom.append((x1, y0))
            top.append((x1, y1))
    return bottom + top[::-1]


def dumbbell(big, gap, w, n=96):
    """Two disks of radius `big`, centres `gap` apart, joined by a channel of width `w`."""
    a0 = math.asin(0.5 * w / big)
    ring = []
    for cx, start in ((0.0, 0.0), (gap, math.pi)):
        for k in range(n + 1):
            a = start + a0 + (2 * math.pi - 2 * a0) * k / n
            ring.append((cx + big * math.cos(a), big * math.sin(a)))
    return ring


def largest_empty_in_ring(ring, particles, h):
    """Largest disk inside the ring touching no particle, on a grid of spacing `h` over the
    ring's box (exact distance to the ring's segments; even-odd inside test)."""
    import numpy as np
    from scipy.spatial import cKDTree

    data = np.loadtxt(particles, delimiter=",", skiprows=1, ndmin=2)
    pos, r = data[:, :2], data[:, 2]
    ring = np.array(ring)
    a, b = ring, np.roll(ring, -1, axis=0)
    lo, hi = ring.min(axis=0), ring.max(axis=0)
    xs, ys = np.arange(lo[0], hi[0] + h, h), np.arange(lo[1], hi[1] + h, h)
    g = np.stack(np.meshgrid(xs, ys, indexing="ij"), axis=-1).reshape(-1, 2)
    best = 0.0
    for q in np.array_split(g, max(1, len(g) // 20000)):
        d = b - a
        t = np.clip(((q[:, None, :] - a) * d).sum(-1) / (d * d).sum(-1), 0.0, 1.0)
        dist = np.linalg.norm(q[:, None, :] - (a + t[..., None] * d), axis=-1).min(axis=1)
        cross = ((a[:, 1] > q[:, None, 1]) != (b[:, 1] > q[:, None, 1])) & (
            q[:, None, 0] < a[:, 0] + (q[:, None, 1] - a[:, 1]) * d[:, 0] / np.where(d[:, 1] == 0, 1, d[:, 1])
        )
        inside = cross.sum(axis=1) % 2 == 1
        free = np.where(inside, dist, 0.0)
        dk, ik = cKDTree(pos).query(q, k=8)
        free = np.minimum(free, (dk - r[ik]).min(axis=1))
        best = max(best, float(free.max()))
    return best


NECKS = {
    # channels 0.4 wide, the smallest disk 0.6 across
    "rooms": (rooms(3, 12.0, 0.4, 4.0), 0.3, 0.5, "AFMesh"),
    "dumbbell": (dumbbell(8.0, 24.0, 0.5), 0.3, 0.6, "AFMeshOLSISBS"),
}


@pytest.mark.parametrize("name", sorted(NECKS))
def test_regions_behind_necks_are_filled(binary, shared, tmp_path, name):
    ring, rmin, rmax, variant = NECKS[name]
    scen = tmp_path / f"{name}.toml"
    rings = "[[" + ", ".join(f"[{x!r}, {y!r}]" for x, y in ring) + "]]"
    scen.write_text(
        f"""name = "{name}"
dimension = 2
seed = 3
[domain]
type = "polygon"
rings = {rings}
[radii]
type = "uniform"
min = {rmin}
max = {rmax}
[method]
algorithm = "advancing-front"
variant = "{variant}"
"""
    )
    out = tmp_path / "out"
    run_grainpack(binary, scen, out)
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["front"]["reseeded_fronts"] >= 1, metrics["front"]
    assert metrics["insertions"]["reseed"] > 100, metrics["insertions"]
    v = check_empty(shared, scen, out)
    assert v["density"] > 0.75, v["density"]
    assert largest_empty_in_ring(ring, out / "particles.csv", 0.5 * rmin) <= rmax
    # without reseeding the region behind the neck stays empty
    off = tmp_path / "off"
    run_grainpack(binary, scen, off, "method.reseed=false")
    assert largest_empty_in_ring(ring, off / "particles.csv", 0.5 * rmin) > 4 * rmax
