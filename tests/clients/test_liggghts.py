"""LIGGGHTS reads grainpack's read_data file and settles the packing under gravity."""

from __future__ import annotations

import subprocess

import numpy as np

from conftest import need_program, report_displacement

#: A 2D granular settle: Hertz contacts with friction, walls at x = 0, x = 10, y = 0,
#: gravity along -y, 0.6 s (stiff enough that contacts overlap a few percent of a radius). Positions are dumped at full precision.
SCRIPT = """\
dimension 2
atom_style sphere
atom_modify map array
boundary f f p
newton off
communicate single vel yes
units si
read_data {data}
neighbor 0.05 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 5.e8
fix m2 all property/global poissonsRatio peratomtype 0.45
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.3
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
pair_style gran model hertz tangential history
pair_coeff * *
timestep 3e-5
fix gravi all gravity 9.81 vector 0.0 -1.0 0.0
fix floor all wall/gran model hertz tangential history primitive type 1 yplane 0.0
fix left all wall/gran model hertz tangential history primitive type 1 xplane 0.0
fix right all wall/gran model hertz tangential history primitive type 1 xplane 10.0
fix integr all nve/sphere
fix twod all enforce2d
thermo 1000
run {steps}
write_dump all custom settled.dump id radius x y z modify sort id format "%d %.17g %.17g %.17g %.17g"
"""


def read_dump(path):
    lines = path.read_text().splitlines()
    n = int(lines[lines.index("ITEM: NUMBER OF ATOMS") + 1])
    start = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS")) + 1
    rows = np.array([[float(x) for x in l.split()] for l in lines[start : start + n]])
    return n, rows


def test_liggghts_reads_the_data_file_and_settles(packing, tmp_path):
    exe = need_program("liggghts", "liggghts")
    data = packing.to_liggghts(tmp_path / "clients.data", density=2500.0)
    (tmp_path / "in.settle").write_text(SCRIPT.format(data=data.name, steps=20000))
    run = subprocess.run([exe, "-in", "in.settle", "-echo", "none", "-log", "log.liggghts"], cwd=tmp_path,
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0 and "ERROR" not in run.stdout, run.stdout[-3000:] + run.stderr[-2000:]
    n = len(packing)
    assert f"{n} atoms" in run.stdout, "read_data did not read every atom"
    count, rows = read_dump(tmp_path / "settled.dump")
    assert count == n
    assert np.array_equal(rows[:, 0], np.arange(1, n + 1)), "ids 1..n, in the order of particles.csv"
    # radius = diameter / 2 exactly, printed with 17 digits
    np.testing.assert_allclose(rows[:, 1], packing.radii, rtol=1e-15, atol=0)
    after = rows[:, 2:4]
    assert (rows[:, 4] == 0.0).all(), "a 2D packing stays in its plane"
    d = np.linalg.norm(after - packing.centers, axis=1)
    dy = after[:, 1] - packing.centers[:, 1]
    assert dy.mean() < 0.0, "gravity pulled the packing down"
    # settled inside the walls (contacts overlap a few percent of a radius at most)
    r = packing.radii
    assert (after[:, 0] - r > -0.1 * r).all() and (after[:, 0] + r < 10.0 + 0.1 * r).all()
    assert (after[:, 1] - r > -0.1 * r).all()
    report_displacement("LIGGGHTS", n, d, "0.6 s, Hertz E = 500 MPa, mu 0.5, 2D")
