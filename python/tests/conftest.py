"""Shared helpers of the grainpack Python tests."""

from __future__ import annotations

import signal

import numpy as np
import pytest


def pytest_configure(config):
    """Give Python its Ctrl-C back when the suite was started with SIGINT ignored.

    A shell starts background jobs (``cmd &``, ``setsid``) with SIGINT ignored, and Python
    then installs no ``KeyboardInterrupt`` handler: the Ctrl-C tests, which send SIGINT to
    their own process, would see nothing arrive.
    """
    if signal.getsignal(signal.SIGINT) == signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)


def box_scenario(width=10.0, height=10.0, rmin=0.2, rmax=0.4, seed=1, variant=None):
    """A small box scenario as a dict (a few hundred disks: fast)."""
    sc = {
        "seed": seed,
        "domain": {"type": "box", "min": [0.0, 0.0], "max": [width, height]},
        "radii": {"type": "uniform", "min": rmin, "max": rmax},
    }
    if variant is not None:
        sc["method"] = {"variant": variant}
    return sc


BOX_TOML = """\
name = "pybox"
dimension = 2
seed = 11

[domain]
type = "box"
min = [0.0, 0.0]
max = [12.0, 8.0]

[radii]
type = "uniform"
min = 0.15
max = 0.35

[method]
algorithm = "advancing-front"
variant = "AFMesh"

[output]
formats = ["csv", "json"]
"""


def max_relative_overlap(centers, radii):
    """Largest (r_i + r_j - d_ij) / (r_i + r_j) over all pairs i != j (negative: gaps)."""
    diff = centers[:, None, :] - centers[None, :, :]
    d = np.sqrt((diff**2).sum(axis=-1))
    s = radii[:, None] + radii[None, :]
    np.fill_diagonal(d, np.inf)
    return float(((s - d) / s).max())


def assert_valid_box_packing(p, lo, hi, rmin, rmax, tol=1e-9):
    """No overlaps, every disk inside the box [lo, hi], radii within [rmin, rmax]."""
    c, r = p.centers, p.radii
    assert len(p) > 0
    assert max_relative_overlap(c, r) <= tol
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    scale = float(np.abs(hi - lo).max())
    assert ((c - r[:, None]) >= lo - tol * scale).all(), "a disk sticks out of the box (min side)"
    assert ((c + r[:, None]) <= hi + tol * scale).all(), "a disk sticks out of the box (max side)"
    assert r.min() >= rmin * (1 - tol) and r.max() <= rmax * (1 + tol)


@pytest.fixture
def box():
    return box_scenario()


@pytest.fixture
def box_file(tmp_path):
    path = tmp_path / "pybox.toml"
    path.write_text(BOX_TOML)
    return path
