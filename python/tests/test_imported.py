"""Packing.from_arrays and grainpack.measure: particles that came from elsewhere."""

from __future__ import annotations

import math

import numpy as np
import pytest

import grainpack
from grainpack import Distribution, Domain
from conftest import box_scenario

BOX = Domain.box([0.0, 0.0], [10.0, 10.0])
CUBE = {
    "dimension": 3,
    "seed": 5,
    "domain": {"type": "box", "min": [0.0, 0.0, 0.0], "max": [3.0, 3.0, 3.0]},
    "radii": {"type": "uniform", "min": 0.2, "max": 0.35},
    "method": {"algorithm": "xprotosphere", "insertions": 3},
}
SAME_KEYS = ["n", "dimension", "density", "porosity", "coordination", "contact_threshold", "contacts", "radius"]


@pytest.fixture(scope="module")
def disks():
    return grainpack.pack(box_scenario())


@pytest.fixture(scope="module")
def spheres():
    return grainpack.pack(CUBE)


def test_a_2d_packing_measured_again_gives_its_own_metrics(disks):
    m = grainpack.measure(disks.centers, disks.radii, BOX, target=Distribution.uniform(0.2, 0.4))
    run = disks.metrics
    for key in [*SAME_KEYS, "fabric_eigenvalues", "contact_angles", "psd"]:
        assert m[key] == run[key], key
    for key in ("count", "max_rel", "mean_rel"):
        assert m["overlap"][key] == run["overlap"][key]
    assert m["algorithm"] == "imported" and m["partial"] is False
    assert m["domain"] == {"type": "box", "area": 100.0}
    assert m["containment_worst_rel"] == 0.0


def test_a_3d_packing_measured_again_gives_its_own_metrics(spheres):
    m = grainpack.measure(spheres.centers, spheres.radii, CUBE["domain"], target=CUBE["radii"])
    run = spheres.metrics
    for key in [*SAME_KEYS, "psd"]:
        assert m[key] == run[key], key
    np.testing.assert_allclose(m["fabric_eigenvalues"], run["fabric_eigenvalues"], rtol=1e-12)
    assert m["overlap"] == run["overlap"]
    assert m["domain"] == {"type": "box", "volume": 27.0}
    assert math.isclose(m["containment_worst_rel"], run["containment_worst_rel"], abs_tol=1e-9)


def test_measure_is_the_metrics_of_from_arrays(disks):
    p = grainpack.Packing.from_arrays(disks.centers, disks.radii, BOX)
    m = grainpack.measure(disks.centers, disks.radii, BOX)
    p.metrics.pop("time_s"), m.pop("time_s")
    assert m == {k: v for k, v in p.metrics.items() if k != "time_s"}
    assert "psd" not in m  # no target given: the section is absent, as in metrics.json


def test_arrays_and_properties_of_an_imported_packing(spheres):
    p = grainpack.Packing.from_arrays(spheres.centers.tolist(), list(spheres.radii), CUBE["domain"], name="dump")
    assert p.dimension == 3 and len(p) == len(spheres) and p.name == "dump"
    assert p.centers.tobytes() == spheres.centers.tobytes()
    assert p.radii.tobytes() == spheres.radii.tobytes()
    assert (p.contacts == spheres.contacts).all() and (p.coordination == spheres.coordination).all()
    assert p.polygons is None and p.partial is False
    assert p.bounds.tolist() == [[0.0, 0.0, 0.0], [3.0, 3.0, 3.0]]
    assert p.scenario["domain"]["type"] == "box" and p.scenario["radii"]["type"] == "histogram"
    assert "dump" in repr(p)


def test_writers_and_pictures_work_on_imported_particles(disks, tmp_path):
    p = grainpack.Packing.from_arrays(disks.centers, disks.radii, BOX)
    written = p.write(tmp_path / "imported")
    disks.write(tmp_path / "packed")
    assert {w.name for w in written} == {"particles.csv", "metrics.json"}
    imported, packed = tmp_path / "imported" / "particles.csv", tmp_path / "packed" / "particles.csv"
    assert imported.read_bytes() == packed.read_bytes()
    for method, name in [("to_vtk", "a.vtk"), ("to_liggghts", "a.data"), ("to_yade", "a.txt"), ("to_svg", "a.svg"),
                         ("to_png", "a.png"), ("to_contacts", "c.csv"), ("to_json", "m.json")]:
        path = getattr(p, method)(tmp_path / name)
        assert path.stat().st_size > 0, method
    pictures = grainpack.report(tmp_path / "imported")
    assert [q.name for q in pictures] == ["packing.png", "psd.png", "rose.png"]


def test_a_yade_dump_read_back(spheres, tmp_path):
    path = spheres.to_yade(tmp_path / "dump.txt")
    rows = np.loadtxt(path, comments="#")
    m = grainpack.measure(rows[:, :3], rows[:, 3], CUBE["domain"])
    assert m["n"] == len(spheres)
    assert math.isclose(m["density"], spheres.metrics["density"], rel_tol=1e-9)


def test_circle_and_polygon_containers():
    centers = np.array([[0.0, 0.0], [2.0, 0.0]])
    m = grainpack.measure(centers, [1.0, 1.0], Domain.circle([1.0, 0.0], 3.0))
    assert math.isclose(m["density"], 2 / 9) and m["contacts"] == 1
    m = grainpack.measure(centers, [1.0, 1.0], Domain.polygon([[(-1, -1), (3, -1), (3, 1), (-1, 1)]]))
    assert math.isclose(m["density"], 2 * math.pi / 8)
    # a particle sticking out by half its radius
    m = grainpack.measure([[0.0, 0.5]], [1.0], Domain.box([-2, -2], [2, 1]))
    assert math.isclose(m["containment_worst_rel"], 0.5)


@pytest.mark.parametrize(
    "centers, radii, message",
    [
        (np.zeros(3), np.ones(3), r"centers: expected shape \(n, 2\) or \(n, 3\), got \(3,\)"),
        (np.zeros((3, 4)), np.ones(3), r"centers: expected shape \(n, 2\) or \(n, 3\), got \(3, 4\)"),
        (np.zeros((0, 2)), np.ones(0), r"centers: expected at least one particle"),
        ([[0.0, np.nan], [1.0, 1.0]], [1.0, 1.0], r"centers: every coordinate must be finite, centers\[0, 1\] = nan"),
        ([["a", "b"]], [1.0], r"centers: expected an array of numbers"),
        (np.zeros((3, 2)), np.ones(2), r"radii: expected shape \(n,\) = \(3,\) as centers has, got \(2,\)"),
        (np.zeros((2, 2)), np.ones((2, 1)), r"radii: expected shape \(n,\) = \(2,\) as centers has, got \(2, 1\)"),
        (np.zeros((2, 2)), [1.0, -1.0], r"radii: every radius must be positive and finite, radii\[1\] = -1.0"),
        (np.zeros((2, 2)), [1.0, np.inf], r"radii: every radius must be positive and finite, radii\[1\] = inf"),
    ],
)
def test_bad_arrays_are_value_errors_naming_the_parameter(centers, radii, message):
    with pytest.raises(ValueError, match=message):
        grainpack.Packing.from_arrays(centers, radii, BOX)


def test_bad_options_name_the_parameter():
    with pytest.raises(ValueError, match=r"contact_tolerance: must lie in \(0, 1\], got 2"):
        grainpack.measure([[1.0, 1.0]], [0.5], BOX, contact_tolerance=2.0)
    with pytest.raises(TypeError, match=r"domain: expected a Domain or a dict"):
        grainpack.measure([[1.0, 1.0]], [0.5], "box")
    with pytest.raises(grainpack.ScenarioError) as info:
        grainpack.measure([[1.0, 1.0]], [0.5], {"type": "box", "min": [0, 0], "max": [-1, 4]})
    assert any(key.startswith("domain.") for _, key, _ in info.value.problems)
    with pytest.raises(grainpack.ScenarioError, match="domain"):
        grainpack.measure([[1.0, 1.0, 1.0]], [0.5], Domain.circle([0, 0], 3.0))
    with pytest.raises(grainpack.ScenarioError, match="radii"):
        grainpack.measure([[1.0, 1.0]], [0.5], BOX, target={"type": "uniform", "min": 0.5, "max": 0.1})
