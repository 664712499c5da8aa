"""Acceptance of ``domain.type = "volume"`` (issue 32), checked by ../shared/tools/verify.py.

A 48^3 crop (32^3 for XProtoSphere) of the Berea micro-CT volume (the zip in ``../shared/data/images``) packed by
the 3D advancing front and by XProtoSphere: nothing outside (verify.py looks each centre up
in its voxel and allows a voxel's half-diagonal for the surface), no overlap, every
component the front can fill counted, the size distribution at noise level for the front.
``next/af3d-berea-volume.toml`` as written (a 200^3 crop, about 720,000 spheres) takes
minutes here; ``scripts/bench.sh --only berea`` times it and the whole 400^3 volume.
"""
import json

import pytest

from conftest import run_grainpack, verify

OVERLAP_MAX_REL_RMIN = 1e-9
CHI2_OVER_NOISE_MAX = 3.0
CROP = 48
CROP_XPS = 32

SCENARIO = """name = "berea-{method}"
dimension = 3
seed = 1
[domain]
type = "volume"
file = "{file}"
solid = 255
voxel_size = 1.0
crop = [[{x0}, {x1}], [0, {n}], [0, {n}]]
[radii]
type = "uniform"
min = {rmin}
max = {rmax}
[method]
algorithm = "{method}"
"""


@pytest.mark.parametrize("method", ["advancing-front", "xprotosphere"])
def test_berea_crop_by_both_methods(binary, shared, tmp_path, method):
    zipped = shared / "data" / "images" / "berea_400x400x400_uint8_tif.zip"
    # XProtoSphere is slower per sphere: larger spheres in the same crop
    rmin, rmax, n = (0.5, 1.5, CROP) if method == "advancing-front" else (1.0, 2.0, CROP_XPS)
    scen = tmp_path / "berea.toml"
    scen.write_text(SCENARIO.format(method=method, file=zipped, x0=100, x1=100 + n, n=n, rmin=rmin, rmax=rmax))
    out = tmp_path / "out"
    run_grainpack(binary, scen, out)
    metrics = json.loads((out / "metrics.json").read_text())
    v = verify(shared, scen, out / "particles.csv")
    assert v["n"] == metrics["n"] > 500
    d = metrics["domain"]
    assert d["type"] == "volume" and d["voxels"] == n ** 3
    assert abs(d["volume"] - d["solid_voxels"]) < 1e-9 and 0.7 < d["solid_voxel_fraction"] < 0.9
    assert v["containment"]["violations"] == 0, v["containment"]
    if method == "advancing-front":
        assert v["overlap"]["max_rel"] * 2 * rmin <= OVERLAP_MAX_REL_RMIN * rmin, v["overlap"]
        assert v["psd"]["chi2_over_noise"] <= CHI2_OVER_NOISE_MAX, v["psd"]
        assert d["components_packed"] >= 1 and d["components"] >= d["components_packed"]
        assert metrics["containment_worst_rel"] <= 1e-9
        assert v["density"] > 0.5
    else:
        # XProtoSphere's relaxation leaves overlaps within its overlap tolerance
        assert v["overlap"]["max_rel"] < 0.05, v["overlap"]
        assert v["density"] > 0.3
    print(f"{method}: n={v['n']} solid fraction={v['density']:.4f} chi2/noise={v['psd']['chi2_over_noise']:.2f} "
          f"time={metrics['time_s']['total']:.2f}s")
