"""A Box2D world built from a 2D packing settles under gravity."""

from __future__ import annotations

import numpy as np
import pytest

from box2d_settle import settle
from conftest import missing, report_displacement


def test_box2d_world_from_a_packing_settles(packing):
    try:
        import Box2D  # noqa: F401
    except ImportError:
        missing("the Box2D Python module", "PyPI package box2d")
    s = settle(packing.centers, packing.radii, ("box", (0.0, 0.0), (10.0, 10.0)), seconds=10.0)
    n = len(packing)
    assert len(s.radii) == n and s.after.shape == (n, 2)
    # Box2D keeps radii as float32
    np.testing.assert_allclose(s.radii, packing.radii, rtol=1e-7)
    np.testing.assert_array_equal(s.before, packing.centers)
    dy = s.after[:, 1] - s.before[:, 1]
    assert dy.mean() < 0.0, "gravity pulled the packing down"
    r = packing.radii
    assert (s.after[:, 0] - r > -0.05 * r).all() and (s.after[:, 0] + r < 10.0 + 0.05 * r).all()
    assert (s.after[:, 1] - r > -0.05 * r).all()
    # a dense packing hardly moves: nothing travels more than a few mean radii
    assert s.displacement.max() < 10 * r.mean()
    report_displacement("Box2D", n, s.displacement, f"{s.steps} steps of 1/60 s{', all asleep' if s.asleep else ''}")
