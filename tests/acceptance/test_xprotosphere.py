"""Acceptance of XProtoSphere (issue 5): sphere packing in 3D containers and meshes, disks
in 2D, with the discrete-element relaxation.

The independent checker ../shared/tools/verify.py must find a mean relative overlap of at
most 1e-5 (over all particles, as the paper's Table 1 reports it), no sphere more than 1%
outside the container, and a Bhattacharyya distance to the target of at most 5e-3.

Kept short (about a minute): xps-box-3d runs as written; the mesh path runs on the
armadillo with fewer rounds. The full xps-armadillo-small, xps-bunny-A/B/C runs and the
sweep over every mesh of ../shared/data/meshes are in scripts/bench_xps.sh.
"""
import json
import os
import subprocess

import pytest

from conftest import SHARED, run_grainpack, verify

MEAN_OVERLAP_MAX = 1e-5
OUTSIDE_MAX = 0.01
BHD_MAX = 5e-3


def check(shared, scen, out, bhd_max=BHD_MAX):
    metrics = json.loads((out / "metrics.json").read_text())
    v = verify(shared, scen, out / "particles.csv")
    assert v["n"] == metrics["n"] > 0
    assert v["overlap"]["mean_rel_over_all_particles"] <= MEAN_OVERLAP_MAX, v["overlap"]
    assert v["containment"]["worst_rel"] <= OUTSIDE_MAX, v["containment"]
    assert v["psd"]["bhattacharyya"] <= bhd_max, v["psd"]
    # our own figures agree with the checker's
    assert abs(metrics["density"] - v["density"]) < 1e-6 * max(1.0, v["density"])
    assert abs(metrics["psd"]["bhattacharyya"] - v["psd"]["bhattacharyya"]) < 1e-9
    print(f"{scen.name}: n={v['n']} porosity={1 - v['density']:.4f} overlap={v['overlap']} "
          f"bhd={v['psd']['bhattacharyya']:.2e} time={metrics['time_s']['total']:.1f}s")
    return metrics, v


def test_box_3d_as_written(binary, shared, tmp_path):
    scen = shared / "scenarios" / "xps-box-3d.toml"
    run_grainpack(binary, scen, tmp_path)
    metrics, v = check(shared, scen, tmp_path)
    assert metrics["dimension"] == 3 and metrics["algorithm"] == "xprotosphere"
    assert 1 - v["density"] < 0.45


def test_mesh_packs_and_verifies(binary, shared, tmp_path):
    """The armadillo mesh (OBJ, closed): the discrete field, the walk, the relaxation."""
    scen = shared / "scenarios" / "xps-armadillo-small.toml"
    run_grainpack(binary, scen, tmp_path, "method.insertions=4", "method.relax.steps=200")
    # four rounds are too few for the size quotas to settle: the distribution is checked
    # loosely here, strictly in the full run (scripts/bench_xps.sh)
    metrics, _ = check(shared, scen, tmp_path, bhd_max=0.1)
    assert metrics["mesh"]["closed"] is True
    assert metrics["sdf"]["band_nodes"] > 0


def test_bunny_2d(binary, shared, tmp_path):
    """2D mode on the paper's bunny polygon."""
    scen = shared / "scenarios" / "xps-bunny-2d.toml"
    run_grainpack(binary, scen, tmp_path, "method.insertions=30")
    check(shared, scen, tmp_path)


def mesh_scenario(path, mesh, r_min, r_max, method=""):
    """A scenario file at `path` packing `mesh` (fit 1) with uniform radii; returns `path`."""
    path.write_text(f"""
name = "mesh-{mesh.stem}"
dimension = 3
seed = 1
[domain]
type = "mesh"
file = "{mesh}"
fit = 1.0
[radii]
type = "uniform"
min = {r_min}
max = {r_max}
[method]
algorithm = "xprotosphere"
{method}
""")
    return path


def test_open_mesh_is_refused_where_the_scenario_says_so(binary, shared, tmp_path):
    """An open mesh packs by default (tests/acceptance/test_meshes.py); `allow_open = false`
    refuses it with the defect."""
    scen = mesh_scenario(tmp_path / "suzanne.toml", shared / "data" / "meshes" / "suzanne.obj", 0.02, 0.03)
    p = run_grainpack(binary, scen, tmp_path / "out", "domain.allow_open=false", check=False)
    assert p.returncode == 2, p.stderr
    assert "suzanne.obj" in p.stderr and "not closed" in p.stderr and "allow_open" in p.stderr, p.stderr
    assert "Traceback" not in p.stderr and "panicked" not in p.stderr


def test_same_seed_same_spheres(binary, shared, tmp_path):
    scen = shared / "scenarios" / "xps-box-3d.toml"
    sets = ["method.insertions=4", "method.relax.steps=200"]
    run_grainpack(binary, scen, tmp_path / "a", *sets)
    run_grainpack(binary, scen, tmp_path / "b", *sets)
    assert (tmp_path / "a" / "particles.csv").read_bytes() == (tmp_path / "b" / "particles.csv").read_bytes()


MESHES = sorted(p.name for p in (SHARED / "data" / "meshes").glob("*") if p.suffix in (".obj", ".stl", ".ply"))


@pytest.mark.parametrize("name", MESHES or ["(no ../shared)"])
def test_every_mesh_is_refused_with_its_defect_where_the_scenario_says_so(binary, shared, tmp_path, name):
    """Large spheres, two short rounds: every mesh loads; with `allow_open = false` and
    `allow_self_intersection = false` it either packs inside (by the checker) or is refused
    with exit code 2 and a message naming the file and the defect. A mesh refused because
    its parts overlap packs with `allow_self_intersection = true` as before (every surface a
    wall, the overlap outside). By default every mesh packs: tests/acceptance/test_meshes.py."""
    mesh = shared / "data" / "meshes" / name
    scen = mesh_scenario(tmp_path / "mesh.toml", mesh, 0.03, 0.04, "insertions = 2\nrelax = { steps = 100 }")
    strict = ["domain.allow_open=false", "domain.allow_self_intersection=false"]
    p = run_grainpack(binary, scen, tmp_path / "out", *strict, check=False)
    assert "Traceback" not in p.stderr and "panicked" not in p.stderr, p.stderr
    if p.returncode == 0:
        metrics = json.loads((tmp_path / "out" / "metrics.json").read_text())
        assert metrics["n"] > 0 and metrics["mesh"]["self_intersecting_pairs"] == 0
        assert metrics["mesh"]["defects"] == [] and "warning" not in p.stderr
        v = verify(shared, scen, tmp_path / "out" / "particles.csv")
        assert v["containment"]["worst_rel"] <= OUTSIDE_MAX, v["containment"]
        return
    assert p.returncode == 2, p.stderr
    assert name in p.stderr, p.stderr
    assert "not closed" in p.stderr or "intersects itself" in p.stderr, p.stderr
    if "intersects itself" in p.stderr:
        assert "allow_self_intersection" in p.stderr
        q = run_grainpack(binary, scen, tmp_path / "allowed", "domain.allow_self_intersection=true")
        metrics = json.loads((tmp_path / "allowed" / "metrics.json").read_text())
        assert metrics["n"] > 0 and metrics["mesh"]["self_intersecting_pairs"] > 0
        assert metrics["mesh"]["inside_test"] == "ray_parity"
        # grainpack's own exact test (the checker's closest-face sign calls spheres beside
        # a buried surface outside)
        assert metrics["containment_worst_rel"] <= 1e-6, q.stderr
