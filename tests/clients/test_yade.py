"""YADE loads grainpack's ymport.text file and runs steps under gravity."""

from __future__ import annotations

import json
import subprocess

import numpy as np

from conftest import need_program, report_displacement

SCRIPT = """\
import json
from yade import ymport, utils
ids = O.bodies.append(ymport.text({path!r}))
O.bodies.append(utils.wall((0, 0, 0), axis=1))
O.bodies.append(utils.wall((0, 0, 0), axis=0))
O.bodies.append(utils.wall((10, 0, 0), axis=0))
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
    InteractionLoop(
        [Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
        [Ip2_FrictMat_FrictMat_FrictPhys()],
        [Law2_ScGeom_FrictPhys_CundallStrack()],
    ),
    NewtonIntegrator(gravity=(0, -9.81, 0), damping=0.4),
]
O.dt = 0.5 * PWaveTimeStep()
before = [list(O.bodies[i].state.pos) for i in ids]
O.run({steps}, True)
out = {{
    "n": len(ids), "iter": O.iter, "dt": O.dt,
    "radius": [O.bodies[i].shape.radius for i in ids],
    "before": before,
    "after": [list(O.bodies[i].state.pos) for i in ids],
}}
json.dump(out, open("yade_out.json", "w"))
"""


def test_yade_loads_the_text_file_and_runs_steps(packing, tmp_path):
    exe = need_program("yade", "yade")
    path = packing.to_yade(tmp_path / "clients.yade.txt")
    (tmp_path / "settle.py").write_text(SCRIPT.format(path=path.name, steps=2000))
    # -n: no GUI; -x: exit when the script ends
    run = subprocess.run([exe, "-n", "-x", "settle.py"], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    out = json.loads((tmp_path / "yade_out.json").read_text())
    n = len(packing)
    assert out["n"] == n and out["iter"] == 2000
    np.testing.assert_array_equal(np.asarray(out["radius"]), packing.radii)
    before, after = np.asarray(out["before"]), np.asarray(out["after"])
    np.testing.assert_array_equal(before[:, :2], packing.centers)
    assert (before[:, 2] == 0).all() and (after[:, 2] == 0).all(), "the single layer stays at z = 0"
    d = np.linalg.norm(after - before, axis=1)
    assert (after[:, 1] - before[:, 1]).mean() < 0.0, "gravity pulled the packing down"
    assert (after[:, 1] > 0).all()
    report_displacement("YADE", n, d, f"{out['iter']} steps of {out['dt']:.2e} s, damping 0.4, 3D spheres in one layer")
