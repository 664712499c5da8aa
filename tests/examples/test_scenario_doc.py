"""docs/scenarios.md names every key, type and name the scenario reader accepts.

The reader lists the keys it allows in a table when it meets an unknown one
(``KEY: unknown key ... (allowed here: a, b, c)``), and the names it allows for a type,
variant or format when it meets an unknown name (``(allowed: a, b, c)``). Each case here
plants an unknown key or name in one table of ``examples/box-2d.toml`` with ``--set`` and
checks that every allowed entry of the message appears in docs/scenarios.md in code
(`` `entry` ``, `` `"entry"` ``, `` `[entry]` ``, `` `entry = ...` ``): a key added to the reader without its documentation fails this test.
"""
from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

from test_examples import EXAMPLES, REPO, binary  # noqa: F401  (the fixture)

DOC = (REPO / "docs" / "scenarios.md").read_text()
BASE = EXAMPLES / "box-2d.toml"
XPS = ["method.algorithm=xprotosphere"]
DOMAINS = ["box", "periodic", "circle", "sphere", "cylinder", "polygon", "image", "volume", "mesh"]
RADII = ["constant", "uniform", "lognormal", "normal", "discrete", "histogram", "sieve"]

#: (what, the overrides that plant it, the key or name whose message lists what is allowed)
CASES = (
    [("top level", ["zzz=1"], "zzz")]
    + [(f"domain {t}", [f"domain.type={t}", "domain.zzz=1"], "domain.zzz") for t in DOMAINS]
    + [(f"radii {t}", [f"radii.type={t}", "radii.zzz=1"], "radii.zzz") for t in RADII]
    + [
        ("advancing front", ["method.zzz=1"], "method.zzz"),
        ("ols_trigger", ["method.ols_trigger.zzz=1"], "method.ols_trigger.zzz"),
        ("densify", ["method.densify.zzz=1"], "method.densify.zzz"),
        ("xprotosphere", XPS + ["method.zzz=1"], "method.zzz"),
        ("relax", XPS + ["method.relax.zzz=1"], "method.relax.zzz"),
        ("oddf", XPS + ["method.oddf.zzz=1"], "method.oddf.zzz"),
        ("output", ["output.zzz=1"], "output.zzz"),
        ("target", ["target.porosity=0.3", "target.zzz=1"], "target.zzz"),
        ("domain types", ["domain.type=zzz"], "domain.type"),
        ("radii types", ["radii.type=zzz"], "radii.type"),
        ("algorithms", ["method.algorithm=zzz"], "method.algorithm"),
        ("variants", ["method.variant=zzz"], "method.variant"),
        ("rankings", ["method.ranking=zzz"], "method.ranking"),
        ("integrators", XPS + ["method.relax.integrator=zzz"], "method.relax.integrator"),
        ("basis", ["radii.basis=zzz"], "radii.basis"),
        ("formats", ["output.formats=zzz"], "output.formats"),
    ]
)


def named(entry: str) -> bool:
    """Whether the doc has `entry` in code: alone, quoted, as a `[table]`, or as `entry = ...`."""
    return re.search(r"`(\[[\w.]+\] )?[\[\"]?" + re.escape(entry) + r"([\]\"]|\b)[^`]*`", DOC) is not None


def allowed(stderr: str, key: str) -> list[str]:
    for line in stderr.splitlines():
        if f": {key}: " in line:
            m = re.search(r"\(allowed(?: here)?: ([^)]*)\)\s*$", line)
            if m:
                return [a.strip() for a in m.group(1).split(",")]
    raise AssertionError(f"no `allowed` list for {key} in:\n{stderr}")


@pytest.mark.parametrize("what,sets,key", CASES, ids=[c[0] for c in CASES])
def test_docs_name_everything_the_reader_allows(binary, tmp_path, what, sets, key):  # noqa: F811
    cmd = [str(binary), "run", str(BASE), "--out", str(tmp_path), "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    assert p.returncode == 2, p.stderr
    missing = [a for a in allowed(p.stderr, key) if not named(a)]
    assert not missing, f"docs/scenarios.md does not name {missing} ({what})"
