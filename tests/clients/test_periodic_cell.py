"""The DEM clients read a periodic cell as one: LIGGGHTS reads the 3D data file with the
input script written beside it (`boundary p p p`) and runs 1,000 steps with no particle
lost; YADE runs the loader written beside the text file and has a periodic cell holding
every sphere. The packing comes from `grainpack run` (XProtoSphere in a small periodic cell
whose corner is not the origin)."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from conftest import ROOT, need_program, report_displacement

SCENARIO = """\
name = "cell"
dimension = 3
seed = 2
[domain]
type = "periodic"
min = [0.5, 0.0, -0.25]
max = [0.9, 0.4, 0.15]
[radii]
type = "uniform"
min = 0.02
max = 0.04
[method]
algorithm = "xprotosphere"
[output]
formats = ["csv", "json", "liggghts", "yade", "vtk"]
"""
LO = np.array([0.5, 0.0, -0.25])
HI = np.array([0.9, 0.4, 0.15])


@pytest.fixture(scope="module")
def cell(tmp_path_factory):
    exe = os.environ.get("GRAINPACK_BIN", str(ROOT / "target" / "release" / "grainpack"))
    if not Path(exe).exists():
        pytest.skip(f"no grainpack binary at {exe} (cargo build --release, or set GRAINPACK_BIN)")
    d = tmp_path_factory.mktemp("periodic")
    (d / "cell.toml").write_text(SCENARIO)
    run = subprocess.run([exe, "run", "cell.toml", "--out", "out", "--quiet"], cwd=d, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    out = d / "out"
    data = np.loadtxt(out / "particles.csv", delimiter=",", skiprows=1)
    return out, data[:, :3], data[:, 3]


def test_the_files_carry_the_cell(cell):
    out, centers, _ = cell
    assert ((centers >= LO) & (centers < HI)).all()
    text = (out / "cell.data").read_text().splitlines()
    assert "periodic" in text[0]
    box = [tuple(map(float, l.split()[:2])) for l in text if l.endswith(("xlo xhi", "ylo yhi", "zlo zhi"))]
    np.testing.assert_array_equal(np.array(box), np.stack([LO, HI], axis=1))
    assert "boundary p p p" in (out / "cell.liggghts.in").read_text()
    assert "O.periodic = True" in (out / "cell.yade.py").read_text()
    vtk = (out / "cell.vtk").read_text().splitlines()
    at = vtk.index("periodic_cell 1 6 double")
    np.testing.assert_array_equal(np.array(vtk[at + 1].split(), float), np.concatenate([LO, HI]))


def test_liggghts_runs_the_periodic_cell_and_loses_nothing(cell):
    exe = need_program("liggghts", "liggghts")
    out, centers, radii = cell
    n = len(radii)
    script = (out / "cell.liggghts.in").read_text() + (
        "thermo_modify lost error\n"
        "timestep 1e-6\n"
        "thermo 500\n"
        "run 1000\n"
        'write_dump all custom cell.dump id radius x y z modify sort id format "%d %.17g %.17g %.17g %.17g"\n'
    )
    (out / "in.cell").write_text(script)
    run = subprocess.run([exe, "-in", "in.cell", "-echo", "none", "-log", "log.cell"], cwd=out,
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0 and "ERROR" not in run.stdout, run.stdout[-3000:] + run.stderr[-2000:]
    assert f"{n} atoms" in run.stdout, "read_data did not read every atom"
    lines = (out / "cell.dump").read_text().splitlines()
    count = int(lines[lines.index("ITEM: NUMBER OF ATOMS") + 1])
    assert count == n, f"{n - count} particles lost"
    start = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS")) + 1
    rows = np.array([[float(x) for x in l.split()] for l in lines[start:start + n]])
    np.testing.assert_allclose(rows[:, 1], radii, rtol=1e-15, atol=0)
    after = rows[:, 2:5]
    assert ((after >= LO - 1e-12) & (after <= HI + 1e-12)).all(), "every atom stays in the periodic box"
    L = HI - LO
    dv = after - centers
    dv -= L * np.round(dv / L)
    report_displacement("LIGGGHTS", n, np.linalg.norm(dv, axis=1), "periodic cell, boundary p p p, 1000 steps")


def test_yade_loads_the_periodic_cell_with_every_sphere(cell):
    exe = need_program("yade", "yade")
    out, centers, radii = cell
    check = (
        "exec(open('cell.yade.py').read())\n"
        "import json\n"
        "json.dump({'periodic': O.periodic, 'size': list(O.cell.size), 'n': len(SPHERES),\n"
        "           'radius': [O.bodies[i].shape.radius for i in SPHERES],\n"
        "           'pos': [list(O.bodies[i].state.pos) for i in SPHERES]}, open('yade_cell.json', 'w'))\n"
    )
    (out / "check.py").write_text(check)
    run = subprocess.run([exe, "-n", "-x", "check.py"], cwd=out, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    got = json.loads((out / "yade_cell.json").read_text())
    assert got["periodic"] is True
    np.testing.assert_allclose(got["size"], HI - LO, rtol=1e-12)
    assert got["n"] == len(radii)
    np.testing.assert_array_equal(np.asarray(got["radius"]), radii)
    pos = np.asarray(got["pos"]) + LO
    np.testing.assert_allclose(pos, centers, rtol=0, atol=1e-12)
    report_displacement("YADE", len(radii), np.zeros(len(radii)), "periodic cell loaded, no steps")
