"""Fixtures of the real-client tests: the DEM programs grainpack's files are made for
(LIGGGHTS, YADE, Box2D) read them and simulate.

The programs are installed by ``scripts/test.sh`` (Debian packages ``liggghts`` and
``yade``, PyPI ``box2d``). Run by hand without them, a test skips with the reason;
with ``GRAINPACK_REQUIRE_CLIENTS=1`` (as ``scripts/test.sh`` sets where it could install
them) it fails instead. In strict mode (``GRAINPACK_STRICT=1`` or ``CI=true``, as
``.ci/run`` sets) every skip here is a failure, the shared folder's absence included.
Each test reports the particles' displacement; the table is printed at the end.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import numpy as np
import pytest

import grainpack

ROOT = Path(__file__).resolve().parents[2]
SHARED = Path(os.environ.get("GRAINPACK_SHARED", ROOT.parent / "shared"))
STRICT = os.environ.get("GRAINPACK_STRICT") == "1" or os.environ.get("CI") == "true"
REQUIRE = os.environ.get("GRAINPACK_REQUIRE_CLIENTS") == "1" or STRICT

#: The small packing every client gets: a 10 x 10 box, radii 0.2 to 0.4 (about 280 disks).
BOX = {
    "name": "clients",
    "seed": 3,
    "domain": {"type": "box", "min": [0.0, 0.0], "max": [10.0, 10.0]},
    "radii": {"type": "uniform", "min": 0.2, "max": 0.4},
    "method": {"variant": "AFMeshOLSIS"},
}

_RESULTS = []


def missing(what: str, how: str):
    """Skip (or fail under GRAINPACK_REQUIRE_CLIENTS=1 or strict mode) for a client that is not installed."""
    message = f"{what} is not installed ({how}; scripts/test.sh installs it)"
    if REQUIRE:
        pytest.fail(message)
    pytest.skip(message)


def need_program(name: str, package: str) -> str:
    path = shutil.which(name)
    if path is None:
        missing(f"the `{name}` program", f"Debian package {package}")
    return path


def report_displacement(client: str, n: int, displacement, note: str = "") -> None:
    """Record the displacement of one client run for the summary table."""
    d = np.asarray(displacement, dtype=float)
    _RESULTS.append((client, n, float(d.max()) if d.size else 0.0, float(d.mean()) if d.size else 0.0, note))


def pytest_terminal_summary(terminalreporter):
    if not _RESULTS:
        return
    terminalreporter.section("DEM clients: particle displacement after the settle")
    terminalreporter.write_line(f"{'client':<10} {'n':>6} {'max':>10} {'mean':>10}  note")
    for client, n, mx, mean, note in _RESULTS:
        terminalreporter.write_line(f"{client:<10} {n:>6} {mx:>10.4f} {mean:>10.4f}  {note}")


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    """In strict mode a skipped client test (a missing program or ../shared) fails the run."""
    outcome = yield
    report = outcome.get_result()
    if STRICT and report.skipped and not hasattr(report, "wasxfail"):
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else str(report.longrepr)
        report.outcome = "failed"
        report.longrepr = f"skipped in strict mode (GRAINPACK_STRICT=1): {reason}"


@pytest.fixture(scope="session")
def packing():
    return grainpack.pack(BOX)
