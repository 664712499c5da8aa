"""Acceptance of tiled runs (issue 33) over ../shared: the two tiled scenarios of
``next/`` at a size the suite can afford (the container shrunk with ``--set``, the tiles,
the method and the Dask engine as written; their full size is a benchmark,
``scripts/bench.sh``). The independent checker ../shared/tools/verify.py must find no
overlap anywhere (the seams included), everything inside, the size distribution at noise
level, and the metrics merged from the tiles must agree with it.
"""
import json
import os
import sys

import pytest

from conftest import run_grainpack, verify

PSD_NOISE_MAX = 4.0


@pytest.mark.parametrize(
    "name, box",
    [("tiles-2d-hundred-million", "[120.0, 120.0]"), ("tiles-3d-ten-million", "[0.21, 0.21, 0.21]")],
)
def test_tiled_scenario_on_dask_checks_clean(binary, shared, tmp_path, monkeypatch, name, box):
    monkeypatch.setenv("GRAINPACK_PYTHON", sys.executable)
    scen = shared / "scenarios" / "next" / f"{name}.toml"
    out = tmp_path / "out"
    run_grainpack(binary, scen, out, f"domain.max={box}", 'output.formats=["parquet","json","csv"]')
    m = json.loads((out / "metrics.json").read_text())
    # verify.py reads the container from the scenario: write the shrunk one beside the run
    text = scen.read_text().replace("max = [6000.0, 6000.0]", f"max = {box}").replace(
        "max = [1.28, 1.28, 1.28]", f"max = {box}"
    )
    small = tmp_path / f"{name}.toml"
    small.write_text(text)
    v = verify(shared, small, out / "particles.csv")
    assert v["n"] == m["n"] > 1000
    assert v["overlap"]["count"] == 0, v["overlap"]
    assert v["containment"]["violations"] == 0, v["containment"]
    assert v["psd"]["outside_range"] == 0 and v["psd"]["chi2_over_noise"] <= PSD_NOISE_MAX, v["psd"]
    assert abs(m["density"] - v["density"]) < 1e-9
    assert abs(m["coordination"] - v["coordination"]) < 1e-9
    assert m["tiles"]["engine"] == "dask" and m["tiles"]["count"] == (64 if "2d" in name else 27)
    parts = sorted(os.listdir(out / "particles.parquet"))
    assert len(parts) == m["tiles"]["count"]
    floor = 0.80 if "2d" in name else 0.55
    assert v["density"] >= floor, v["density"]
    print(f"{name} at {box}: n={v['n']} density={v['density']:.4f} psd noise={v['psd']['chi2_over_noise']:.2f}")
