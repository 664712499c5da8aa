"""Acceptance of periodic cells (issue 31): ../shared/scenarios/next/periodic-3d and
periodic-3d-A run as written with XProtoSphere. The independent checker
../shared/tools/verify.py (minimum image across the faces) must find no overlap beyond
round-off, every centre inside the cell, the size distribution at noise level, and the solid
fraction within 0.01 of the jammed bulk density of the distribution (packing-generation):
at least 0.648 for periodic-3d (jammed 0.6585), 0.671 for periodic-3d-A (jammed 0.6814),
with a mean relative overlap of at most 1e-5. The 3D advancing front packs the periodic cell
of target-3d (without its target) clean too. periodic-2d runs as written with the 2D advancing
front (AFMeshOLSIS): no overlap, every centre in the cell, the distribution at noise level,
denser than the same distribution in a box of the same size (no walls), and its contact
polygons across the sides written like the others.

periodic-3d-A takes a few minutes (about 16,000 spheres).
"""
import json

import pytest

from conftest import run_grainpack, verify

MEAN_OVERLAP_MAX = 1e-5
#: chi2 * N / (k - 1) of the size distribution: about 1 for pure sampling noise
PSD_NOISE_MAX = 4.0


def check(shared, scen, out):
    metrics = json.loads((out / "metrics.json").read_text())
    v = verify(shared, scen, out / "particles.csv")
    assert v["n"] == metrics["n"] > 0
    assert v["overlap"]["count"] == 0, v["overlap"]
    assert v["overlap"]["mean_rel_over_all_particles"] <= MEAN_OVERLAP_MAX, v["overlap"]
    assert v["containment"]["violations"] == 0, v["containment"]
    assert v["psd"]["outside_range"] == 0 and v["psd"]["chi2_over_noise"] <= PSD_NOISE_MAX, v["psd"]
    # our own figures agree with the checker's (coordination and fabric over the torus)
    assert metrics["domain"]["type"] == "periodic"
    assert abs(metrics["density"] - v["density"]) < 1e-9
    assert abs(metrics["coordination"] - v["coordination"]) < 1e-9
    print(f"{scen.name}: n={v['n']} solid fraction={v['density']:.4f} coordination={v['coordination']:.3f} "
          f"psd noise={v['psd']['chi2_over_noise']:.2f} time={metrics['time_s']['total']:.1f}s")
    return metrics, v


@pytest.mark.parametrize("name, floor", [("periodic-3d", 0.648), ("periodic-3d-A", 0.671)])
def test_periodic_3d_reaches_the_jammed_density(binary, shared, tmp_path, name, floor):
    scen = shared / "scenarios" / "next" / f"{name}.toml"
    run_grainpack(binary, scen, tmp_path)
    _, v = check(shared, scen, tmp_path)
    assert v["density"] >= floor, v["density"]


def test_the_3d_front_packs_a_periodic_cell(binary, shared, tmp_path):
    src = (shared / "scenarios" / "next" / "target-3d.toml").read_text()
    scen = tmp_path / "front-periodic.toml"
    scen.write_text(src.split("[target]")[0])
    run_grainpack(binary, scen, tmp_path / "out")
    _, v = check(shared, scen, tmp_path / "out")
    assert v["density"] > 0.58


def test_periodic_2d_front_packs_the_cell_denser_than_a_box(binary, shared, tmp_path):
    scen = shared / "scenarios" / "next" / "periodic-2d.toml"
    run_grainpack(binary, scen, tmp_path / "cell", 'output.formats=["csv","json","vtk"]')
    metrics, v = check(shared, scen, tmp_path / "cell")
    assert metrics["algorithm"] == "advancing-front" and metrics["variant"] == "AFMeshOLSIS"
    # the same run in a box of the same size: the cell has no wall layer to lose
    boxed = tmp_path / "box.toml"
    boxed.write_text(scen.read_text().replace('type = "periodic"', 'type = "box"'))
    run_grainpack(binary, boxed, tmp_path / "box")
    box = json.loads((tmp_path / "box" / "metrics.json").read_text())
    assert v["density"] > box["density"] + 0.005, (v["density"], box["density"])
    # no polygon is lost at the sides: on a torus the mesh's V - E + F is 0, so the polygons
    # number the mesh's edges less its vertices, about the contacts less the particles (the
    # exact count is checked on the mesh itself by crates/grainpack-core/tests/periodic_front_2d.rs)
    assert metrics["polygon_count"] > 0.9 * (metrics["contacts"] - metrics["n"]), metrics["polygon_count"]
    vtk = (tmp_path / "cell" / "periodic-2d.vtk").read_text()
    assert "periodic_cell" in vtk
