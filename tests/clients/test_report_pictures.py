"""`grainpack report` on the runs of shared scenarios: the pictures exist, have a
sensible size and are not blank."""

from __future__ import annotations

import os
import subprocess

import numpy as np
import pytest

from conftest import SHARED

VIRIDIS_LOW, VIRIDIS_HIGH = (68, 1, 84), (253, 231, 37)


def grainpack_exe():
    return os.environ.get("GRAINPACK_BIN", "grainpack")


def run_scenario(name, out, *extra):
    scenario = SHARED / "scenarios" / f"{name}.toml"
    if not scenario.is_file():
        pytest.skip(f"{scenario} not found (the shared folder is absent)")
    return subprocess.run([grainpack_exe(), "run", str(scenario), "--out", str(out), "--quiet", *extra],
                          capture_output=True, text=True, timeout=3000)


def check_picture(path, min_w, min_h, colours=()):
    from PIL import Image

    assert path.is_file(), f"{path} was not written"
    with Image.open(path) as im:
        img = np.asarray(im.convert("RGB"))
    h, w, _ = img.shape
    assert w >= min_w and h >= min_h, f"{path.name}: {w} x {h}"
    grey = img.mean(axis=-1)
    assert grey.std() > 10.0, f"{path.name} looks blank"
    for rgb in colours:
        assert (img == np.array(rgb, dtype=img.dtype)).all(axis=-1).any(), f"{path.name} lacks colour {rgb}"


def report(out):
    r = subprocess.run([grainpack_exe(), "report", str(out)], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr


def test_bagi2005_pictures(tmp_path):
    r = run_scenario("bagi2005", tmp_path, "--set", 'output.formats=["csv","json","vtk","png"]')
    assert r.returncode == 0, r.stderr
    report(tmp_path)
    check_picture(tmp_path / "bagi2005.png", 1600, 1600, [VIRIDIS_LOW, VIRIDIS_HIGH])
    check_picture(tmp_path / "packing.png", 1600, 1600, [VIRIDIS_LOW, VIRIDIS_HIGH, (0xBF, 0xE3, 0xB4)])
    check_picture(tmp_path / "psd.png", 1500, 600, [(70, 110, 180), (215, 50, 40)])
    check_picture(tmp_path / "rose.png", 1000, 900, [(70, 110, 180)])


def test_xps_bunny_a_pictures(tmp_path):
    # xps-bunny-A as written is a benchmark (282,000 spheres; scripts/bench_xps.sh): here
    # its radii are scaled by 10 (about 150 spheres, half a minute) to check the pictures
    r = run_scenario("xps-bunny-A", tmp_path, "--set", "radii.edges=[0.03,0.06,0.10,0.15]",
                     "--set", "method.relax={steps=200}")
    if r.returncode == 2 and "xprotosphere" in r.stderr and "not available" in r.stderr:
        pytest.skip(f"xprotosphere is not available in this build: {r.stderr.strip().splitlines()[-1]}")
    assert r.returncode == 0, r.stderr
    report(tmp_path)
    check_picture(tmp_path / "slice.png", 1500, 500, [VIRIDIS_HIGH])
    check_picture(tmp_path / "psd.png", 1500, 600, [(70, 110, 180), (215, 50, 40)])
    check_picture(tmp_path / "rose.png", 1000, 900)
