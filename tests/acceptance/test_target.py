"""Acceptance of `[target]` (issue 31): ../shared/scenarios/next/target-2d (a box, the 2D
advancing front) and target-3d (a periodic cell, the 3D advancing front) run as written and
reach their porosity within 0.002, by verify.py, with no overlap, every particle inside and
the size distribution at noise level; a sweep over each method's reachable range reaches
every target; a target denser than the method reaches is refused before packing with the
range in the message.

Homogeneity: verify.py --strata 4 is reported (the spread is the natural packing's: the
radii shrink about fixed centres); see the note in docs/scenarios.md.
"""
import json
import subprocess
import sys

import pytest

from conftest import run_grainpack

TOLERANCE = 0.002
PSD_NOISE_MAX = 4.0


def verify_strata(shared, scen, particles):
    p = subprocess.run(
        [sys.executable, str(shared / "tools" / "verify.py"), str(scen), str(particles), "--json", "--strata", "4"],
        capture_output=True, text=True, timeout=900,
    )
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


def run_target(binary, shared, scen, out, porosity=None):
    sets = [f"target.porosity={porosity}"] if porosity is not None else []
    run_grainpack(binary, scen, out, *sets)
    if porosity is None:
        import tomllib
        porosity = tomllib.loads(scen.read_text())["target"]["porosity"]
    v = verify_strata(shared, scen, out / "particles.csv")
    metrics = json.loads((out / "metrics.json").read_text())
    assert abs((1 - v["density"]) - porosity) <= TOLERANCE, (porosity, 1 - v["density"])
    assert v["overlap"]["count"] == 0, v["overlap"]
    assert v["containment"]["violations"] == 0, v["containment"]
    assert v["psd"]["outside_range"] == 0 and v["psd"]["chi2_over_noise"] <= PSD_NOISE_MAX, v["psd"]
    assert abs(metrics["density"] - v["density"]) < 1e-9
    print(f"{scen.name} porosity {porosity}: reached {1 - v['density']:.4f}, n={v['n']}, "
          f"strata std {v['strata']['std']:.4f}, psd noise {v['psd']['chi2_over_noise']:.2f}")
    return v


@pytest.mark.parametrize("name", ["target-2d", "target-3d"])
def test_targets_as_written(binary, shared, tmp_path, name):
    run_target(binary, shared, shared / "scenarios" / "next" / f"{name}.toml", tmp_path)


@pytest.mark.parametrize("name, porosities", [
    ("target-2d", [0.21, 0.3, 0.45, 0.7]),
    ("target-3d", [0.45, 0.55, 0.7]),
])
def test_a_sweep_over_the_reachable_range(binary, shared, tmp_path, name, porosities):
    scen = shared / "scenarios" / "next" / f"{name}.toml"
    for k, porosity in enumerate(porosities):
        run_target(binary, shared, scen, tmp_path / str(k), porosity)


@pytest.mark.parametrize("name, porosity", [("target-2d", 0.1), ("target-3d", 0.3)])
def test_a_target_too_dense_is_refused_before_packing(binary, shared, tmp_path, name, porosity):
    scen = shared / "scenarios" / "next" / f"{name}.toml"
    p = run_grainpack(binary, scen, tmp_path, f"target.porosity={porosity}", check=False)
    assert p.returncode == 2, p.stderr
    assert "target.porosity" in p.stderr and "reaches solid fraction" in p.stderr, p.stderr
    assert not (tmp_path / "particles.csv").exists()
