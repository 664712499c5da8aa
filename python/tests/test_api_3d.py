"""The Python API in three dimensions: XProtoSphere packings of a sphere and of a
generated triangle mesh, as numpy arrays, checked geometrically and for determinism."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import grainpack


def sphere_scenario(seed: int = 3) -> dict:
    return {
        "dimension": 3,
        "seed": seed,
        "domain": {"type": "sphere", "center": [0.5, 0.5, 0.5], "radius": 0.5},
        "radii": {"type": "uniform", "min": 0.06, "max": 0.1},
        "method": {"algorithm": "xprotosphere", "overlap_tolerance": 0.5, "relax": {"steps": 300}},
    }


def octahedron_obj(path: Path, size: float = 1.0) -> Path:
    """A regular octahedron (closed, outward) with vertices at distance `size` from 0."""
    v = [(size, 0, 0), (-size, 0, 0), (0, size, 0), (0, -size, 0), (0, 0, size), (0, 0, -size)]
    f = [(1, 3, 5), (3, 2, 5), (2, 4, 5), (4, 1, 5), (3, 1, 6), (2, 3, 6), (4, 2, 6), (1, 4, 6)]
    lines = [f"v {a} {b} {c}" for a, b, c in v] + [f"f {a} {b} {c}" for a, b, c in f]
    path.write_text("\n".join(lines) + "\n")
    return path


def pair_overlaps(c: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Relative overlaps (r_i + r_j - d) / (r_i + r_j) of every pair, shape (n*(n-1)/2,)."""
    i, j = np.triu_indices(len(r), 1)
    d = np.linalg.norm(c[i] - c[j], axis=1)
    s = r[i] + r[j]
    return (s - d) / s


def test_sphere_container_arrays_and_invariants():
    p = grainpack.pack(sphere_scenario())
    n = len(p)
    assert p.dimension == 3
    assert n > 30
    assert p.centers.shape == (n, 3) and p.centers.dtype == np.float64
    assert p.radii.shape == (n,)
    assert p.radii.min() >= 0.06 * (1 - 1e-9) and p.radii.max() <= 0.1 * (1 + 1e-9)
    # inside the ball
    dist = 0.5 - np.linalg.norm(p.centers - 0.5, axis=1)
    assert (dist >= p.radii * (1 - 1e-6)).all()
    # no pair overlaps beyond the final clean-up's tolerance
    assert pair_overlaps(p.centers, p.radii).max() <= 1e-4
    m = p.metrics
    assert m["algorithm"] == "xprotosphere" and m["n"] == n
    assert 0.0 < m["porosity"] < 1.0


def test_same_seed_same_spheres_other_seed_others():
    a = grainpack.pack(sphere_scenario(7))
    b = grainpack.pack(sphere_scenario(7))
    c = grainpack.pack(sphere_scenario(8))
    assert a.centers.tobytes() == b.centers.tobytes() and a.radii.tobytes() == b.radii.tobytes()
    assert a.centers.shape != c.centers.shape or a.centers.tobytes() != c.centers.tobytes()


def test_generated_mesh_container(tmp_path):
    obj = octahedron_obj(tmp_path / "octa.obj")
    sc = {
        "dimension": 3,
        "seed": 1,
        "domain": {"type": "mesh", "file": str(obj)},
        "radii": {"type": "uniform", "min": 0.07, "max": 0.12},
        "method": {"algorithm": "xprotosphere", "relax": {"steps": 200}},
    }
    p = grainpack.pack(sc)
    assert len(p) > 10
    # inside the octahedron |x| + |y| + |z| <= 1: distance to the faces is (1 - l1) / sqrt(3)
    l1 = np.abs(p.centers).sum(axis=1)
    assert ((1.0 - l1) / np.sqrt(3.0) >= p.radii * (1 - 1e-6)).all()
    assert pair_overlaps(p.centers, p.radii).max() <= 1e-4
    assert p.metrics["domain"]["type"] == "mesh"


def test_bad_3d_input_is_a_clear_error(tmp_path):
    bad = tmp_path / "open.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    sc = {
        "dimension": 3,
        "domain": {"type": "mesh", "file": str(bad)},
        "radii": {"type": "uniform", "min": 0.01, "max": 0.02},
        "method": {"algorithm": "xprotosphere"},
    }
    with pytest.raises(grainpack.GrainpackError) as e:
        grainpack.pack(sc)
    assert "domain.file" in str(e.value)
