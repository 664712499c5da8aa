"""Tests of the Python exports: Packing.to_* files, VTK read back with meshio, the
pictures, grainpack.report and the scenario builders."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import grainpack
from grainpack import Distribution, Domain, Method, Scenario
from conftest import box_scenario

SHARED = Path(os.environ.get("GRAINPACK_SHARED", Path(__file__).resolve().parents[2].parent / "shared"))
VIRIDIS_LOW, VIRIDIS_HIGH = (68, 1, 84), (253, 231, 37)


@pytest.fixture(scope="module")
def packing():
    return grainpack.pack(box_scenario(seed=5))


def read_csv(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    return header, np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


def image(path):
    from PIL import Image

    with Image.open(path) as im:
        return np.asarray(im.convert("RGB"))


def has_colour(img, rgb):
    return bool((img == np.array(rgb, dtype=img.dtype)).all(axis=-1).any())


def assert_real_picture(path, min_w=800, min_h=500):
    """A PNG of a sensible size that is not blank: many grey levels, much ink."""
    img = image(path)
    h, w, _ = img.shape
    assert w >= min_w and h >= min_h, f"{path}: {w} x {h}"
    grey = img.mean(axis=-1)
    assert grey.std() > 10.0, f"{path} looks blank (grey-level deviation {grey.std():.2f})"
    assert (grey < 250).mean() > 0.02, f"{path} is almost all background"
    return img


# --- files for other programs ---------------------------------------------------------


def test_to_csv_matches_write(packing, tmp_path):
    path = packing.to_csv(tmp_path / "p.csv")
    packing.write(tmp_path / "run")
    assert path.read_bytes() == (tmp_path / "run" / "particles.csv").read_bytes()
    header, rows = read_csv(path)
    assert header == ["x", "y", "r"]
    assert np.array_equal(rows[:, :2], packing.centers) and np.array_equal(rows[:, 2], packing.radii)


def test_to_contacts_has_branch_vectors(packing, tmp_path):
    header, rows = read_csv(packing.to_contacts(tmp_path / "c.csv"))
    assert header == ["i", "j", "branch_x", "branch_y", "distance", "gap"]
    ij = rows[:, :2].astype(np.int64)
    assert np.array_equal(ij, packing.contacts)
    branch = packing.centers[ij[:, 1]] - packing.centers[ij[:, 0]]
    np.testing.assert_allclose(rows[:, 2:4], branch, rtol=0, atol=1e-12)
    np.testing.assert_allclose(rows[:, 4], np.linalg.norm(branch, axis=1), rtol=1e-14)
    np.testing.assert_allclose(rows[:, 5], rows[:, 4] - packing.radii[ij].sum(axis=1), atol=1e-12)


def test_to_liggghts_atoms(packing, tmp_path):
    text = packing.to_liggghts(tmp_path / "p.data", density=2650.0).read_text().splitlines()
    n = len(packing)
    assert f"{n} atoms" in text and "1 atom types" in text
    atoms = np.array([[float(x) for x in line.split()] for line in text[text.index("Atoms") + 2 :]])
    assert atoms.shape == (n, 7)
    assert np.array_equal(atoms[:, 0], np.arange(1, n + 1))
    assert np.array_equal(atoms[:, 2], 2 * packing.radii) and (atoms[:, 3] == 2650.0).all()
    assert np.array_equal(atoms[:, 4:6], packing.centers) and (atoms[:, 6] == 0).all()
    with pytest.raises(grainpack.ScenarioError, match="to_liggghts: density must be positive"):
        packing.to_liggghts(tmp_path / "bad.data", density=0.0)
    assert not (tmp_path / "bad.data").exists()


def test_to_yade_and_json(packing, tmp_path):
    rows = np.loadtxt(packing.to_yade(tmp_path / "p.yade.txt"), comments="#", ndmin=2)
    assert np.array_equal(rows[:, :2], packing.centers) and (rows[:, 2] == 0).all()
    assert np.array_equal(rows[:, 3], packing.radii)
    meta = json.loads(packing.to_json(tmp_path / "m.json").read_text())
    assert meta["n"] == len(packing) and meta["seed"] == 5
    assert meta["scenario"]["radii"] == {"type": "uniform", "min": 0.2, "max": 0.4}
    assert meta["grainpack_version"] == grainpack.__version__


def test_vtk_reads_back_with_meshio(packing, tmp_path):
    meshio = pytest.importorskip("meshio", reason="meshio reads the legacy VTK back (pip install meshio)")
    mesh = meshio.read(packing.to_vtk(tmp_path / "p.vtk"))
    n = len(packing)
    assert mesh.points.shape == (n, 3)
    np.testing.assert_array_equal(mesh.points[:, :2], packing.centers)
    assert (mesh.points[:, 2] == 0).all()
    data = {k: np.asarray(v).reshape(n) for k, v in mesh.point_data.items()}
    np.testing.assert_array_equal(data["radius"], packing.radii)
    np.testing.assert_array_equal(data["id"], np.arange(n))
    np.testing.assert_array_equal(data["coordination"], packing.coordination)
    cells = {}
    for block in mesh.cells:
        cells.setdefault(block.type, []).extend(block.data.tolist())
    assert len(cells["vertex"]) == n
    # the contact polygons, whatever their number of sides, as cells
    polys = [c for kind, data in cells.items() if kind != "vertex" for c in data]
    assert sorted(map(sorted, polys)) == sorted(map(sorted, packing.polygons))
    # the polygons' numbers of sides as cell data (meshio leaves out cell data of
    # polygon cells, so read the section itself)
    text = (tmp_path / "p.vtk").read_text().splitlines()
    at = text.index(f"CELL_DATA {n + len(polys)}")
    assert text[at + 1 : at + 3] == ["SCALARS sides int 1", "LOOKUP_TABLE default"]
    sides = [int(x) for x in text[at + 3 : at + 3 + n + len(polys)]]
    assert sides[:n] == [1] * n and sides[n:] == [len(p) for p in packing.polygons]


def test_pictures_of_a_packing(packing, tmp_path):
    img = assert_real_picture(packing.to_png(tmp_path / "p.png"), 1200, 1200)
    assert has_colour(img, VIRIDIS_HIGH) and has_colour(img, VIRIDIS_LOW), "the radius scale's ends are drawn"
    triangles = (0xBF, 0xE3, 0xB4)
    assert has_colour(img, triangles), "triangular contact polygons show in their colour"
    plain = image(packing.to_png(tmp_path / "plain.png", polygons=False, size=600))
    assert not has_colour(plain, triangles) and plain.shape[1] < img.shape[1]
    svg = packing.to_svg(tmp_path / "p.svg").read_text()
    assert svg.count("<circle ") == len(packing)


def test_report_from_a_run_folder(packing, tmp_path):
    packing.write(tmp_path)
    written = grainpack.report(tmp_path, tmp_path / "pics")
    assert [p.name for p in written] == ["packing.png", "psd.png", "rose.png"]
    for p in written:
        assert_real_picture(p)
    psd = image(written[1])
    assert has_colour(psd, (70, 110, 180)) and has_colour(psd, (215, 50, 40)), "achieved bars and target line"
    with pytest.raises(grainpack.ScenarioError, match="metrics.json"):
        grainpack.report(tmp_path / "nowhere")


def test_report_3d_from_synthetic_particles(tmp_path):
    # a cubic lattice of spheres with the histogram PSD of xps-bunny-A, as a 3D run writes it
    g = np.arange(8) * 0.02 + 0.01
    x, y, z = np.meshgrid(g, g, g, indexing="ij")
    centers = np.column_stack([x.ravel(), y.ravel(), z.ravel()])
    r = np.where(np.arange(len(centers)) % 10 == 0, 0.012, 0.005)
    np.savetxt(tmp_path / "particles.csv", np.column_stack([centers, r]), delimiter=",", header="x,y,z,r", comments="")
    metrics = {
        "name": "cubic", "dimension": 3, "n": len(r),
        "scenario": {"dimension": 3, "domain": {"type": "mesh", "file": "bunny.obj"},
                     "radii": {"type": "histogram", "edges": [0.003, 0.006, 0.010, 0.015], "weights": [0.9, 0.09, 0.01]},
                     "method": {"algorithm": "xprotosphere"}},
    }
    (tmp_path / "metrics.json").write_text(json.dumps(metrics))
    written = grainpack.report(tmp_path)
    assert [p.name for p in written] == ["slice.png", "psd.png", "rose.png"]
    img = assert_real_picture(written[0], 1500, 500)
    assert has_colour(img, VIRIDIS_HIGH) and has_colour(img, VIRIDIS_LOW)


def test_cli_and_python_give_the_same_particles_for_bagi2005(tmp_path):
    scenario = SHARED / "scenarios" / "bagi2005.toml"
    if not scenario.is_file():
        pytest.skip(f"{scenario} not found (the shared folder is absent)")
    exe = os.environ.get("GRAINPACK_BIN", "grainpack")
    run = subprocess.run([exe, "run", str(scenario), "--out", str(tmp_path), "--quiet", "--set", "seed=4"], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    p = grainpack.pack(str(scenario), seed=4)
    _, rows = read_csv(tmp_path / "particles.csv")
    assert np.array_equal(rows[:, :2], p.centers) and np.array_equal(rows[:, 2], p.radii)


# --- scenario builders ----------------------------------------------------------------


def test_builders_make_the_same_scenario_as_a_dict():
    sc = Scenario(Domain.box([0.0, 0.0], [10.0, 10.0]), Distribution.uniform(0.2, 0.4), seed=5)
    assert sc.to_dict() == {"dimension": 2, "seed": 5, "domain": {"type": "box", "min": [0.0, 0.0], "max": [10.0, 10.0]},
                            "radii": {"type": "uniform", "min": 0.2, "max": 0.4}}
    a, b = grainpack.pack(sc), grainpack.pack(box_scenario(seed=5))
    assert np.array_equal(a.centers, b.centers) and np.array_equal(a.radii, b.radii)


def test_builders_round_trip_through_toml(tmp_path):
    sc = Scenario(
        Domain.circle(np.array([0.0, 0.0]), 4.0, seed_position=[0.5, 0.0]),
        Distribution.lognormal(-1.5, 0.3, 0.1, 0.4),
        Method.advancing_front("AFMeshOLSIS", ols_trigger={"porosity": 0.222, "sides": 5}),
        name="built", seed=2, formats=["csv", "json", "vtk"],
    )
    path = sc.write(tmp_path / "built.toml")
    tomllib = pytest.importorskip("tomllib", reason="tomllib is in Python 3.11 and later")
    assert tomllib.loads(Path(path).read_text()) == sc.to_dict()
    p, q = grainpack.pack(sc), grainpack.pack(path)
    assert p.name == q.name == "built"
    assert np.array_equal(p.centers, q.centers)
    assert p.metrics["variant"] == "AFMeshOLSIS"


def test_builder_mistakes_are_scenario_errors_naming_the_key():
    with pytest.raises(grainpack.ScenarioError, match="radii.min"):
        grainpack.pack(Scenario(Domain.box([0, 0], [5, 5]), Distribution.uniform(0.5, 0.1)))
    with pytest.raises(ValueError, match="domain"):
        grainpack.pack(Scenario(Domain.box([0, 0], [5, 5, 5]), Distribution.uniform(0.1, 0.2)))


def test_domain_dimensions_and_mapping_behaviour():
    assert Domain.box([0, 0], [1, 1]).dimension == 2
    assert Domain.sphere([0, 0, 0], 1).dimension == 3
    assert Domain.mesh("bunny.obj", fit=1.0).dimension == 3
    d = Domain.mesh(Path("m.stl"), scale=2.0)
    assert d["file"] == "m.stl" and "fit" not in d and len(d) == 3
    assert Distribution.sieve([0.1, 0.2], [10, 100]) == {"type": "sieve", "diameters": [0.1, 0.2], "passing": [10, 100]}
    with pytest.raises(TypeError):
        d["file"] = "other"  # read-only
