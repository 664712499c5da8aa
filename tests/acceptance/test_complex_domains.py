"""Acceptance of complex 2D containers (issue: polygons with holes, many components,
micro-CT images).

af-holes-2d, af-dragon-2d and af-berea-slice run as written and the independent checker
finds nothing outside and no overlap; Berea reaches the thesis's density and coordination
(Table 6.17); every outline of ../shared/data/shapes packs at density 0.80 or more with
AFMeshOLSISBS; containers that cannot hold three particles, and images without solid
pixels, are refused with a message instead of an empty file.
"""
import json

import pytest

from conftest import SHAPES, max_abs_overlap, run_grainpack, shape_scenario, verify


def check_clean(shared, scen, out, *flags):
    metrics = json.loads((out / "metrics.json").read_text())
    v = verify(shared, scen, out / "particles.csv", *flags)
    assert v["n"] == metrics["n"] > 0
    assert v["overlap"]["count"] == 0, v["overlap"]
    assert v["containment"]["violations"] == 0, v["containment"]
    worst, rmin = max_abs_overlap(out / "particles.csv")
    assert worst <= 1e-10 * rmin + 1e-12
    assert metrics["partial"] is False
    return metrics, v


@pytest.mark.parametrize("name", ["af-holes-2d", "af-dragon-2d"])
def test_polygon_scenarios_run_as_written(binary, shared, tmp_path, name):
    scen = shared / "scenarios" / f"{name}.toml"
    run_grainpack(binary, scen, tmp_path)
    metrics, v = check_clean(shared, scen, tmp_path)
    assert abs(v["density"] - metrics["density"]) < 1e-9
    assert metrics["density"] > 0.80
    assert metrics["insertions"]["boundary"] > 0  # BS ran along walls (and holes)
    if name == "af-holes-2d":
        assert metrics["domain"]["holes"] == 2
        assert metrics["hole_polygons"] == 2  # the fronts merged around both holes


def test_berea_slice(binary, shared, tmp_path):
    scen = shared / "scenarios" / "af-berea-slice.toml"
    run_grainpack(binary, scen, tmp_path)
    metrics, v = check_clean(shared, scen, tmp_path)
    # the thesis, Table 6.17: density 0.83, coordination 4.38 (771,970 disks)
    assert v["density"] >= 0.83, v["density"]
    assert v["coordination"] >= 4.38, v["coordination"]
    assert metrics["n"] > 700_000
    assert metrics["domain"]["components"] > 1


@pytest.mark.parametrize("shape", [p.stem for p in SHAPES] or ["(no ../shared)"])
def test_every_shape_packs_dense(binary, shared, tmp_path, shape):
    scen = shape_scenario(shared, tmp_path, shape)
    out = tmp_path / "out"
    run_grainpack(binary, scen, out)
    metrics, v = check_clean(shared, scen, out, "--empty")
    assert v["density"] >= 0.80, v["density"]
    # issue 32: no region left that could hold a particle
    assert v["largest_empty"]["radius"] <= v["radius"]["max"], v["largest_empty"]


def test_too_small_container_is_refused(binary, tmp_path):
    scen = tmp_path / "tiny.toml"
    scen.write_text(
        """name = "tiny"
dimension = 2
[domain]
type = "polygon"
rings = [[[0, 0], [1, 0], [1, 1], [0, 1]], [[0.2, 0.2], [0.8, 0.2], [0.8, 0.8], [0.2, 0.8]]]
[radii]
type = "uniform"
min = 0.2
max = 0.3
[method]
algorithm = "advancing-front"
"""
    )
    p = run_grainpack(binary, scen, tmp_path / "out", check=False)
    assert p.returncode == 2, p.stderr
    assert "tiny.toml" in p.stderr, p.stderr
    assert "3 particles" in p.stderr or "fits" in p.stderr, p.stderr
    assert not (tmp_path / "out" / "particles.csv").exists()


def test_image_without_solid_pixels_is_refused(binary, tmp_path):
    from PIL import Image

    Image.new("L", (32, 24), 0).save(tmp_path / "black.png")
    scen = tmp_path / "img.toml"
    scen.write_text(
        """name = "img"
dimension = 2
[domain]
type = "image"
file = "black.png"
solid = "white"
[radii]
type = "uniform"
min = 0.2
max = 0.3
[method]
algorithm = "advancing-front"
"""
    )
    p = run_grainpack(binary, scen, tmp_path / "out", check=False)
    assert p.returncode == 2, p.stderr
    assert "img.toml" in p.stderr and "solid" in p.stderr, p.stderr
    assert not (tmp_path / "out" / "particles.csv").exists()
