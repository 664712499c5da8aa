"""Acceptance of the 3D advancing front (issue 30), checked by ../shared/tools/verify.py.

``next/af3d-box.toml`` as written: solid fraction at least 0.57, no overlap beyond
1e-9 r_min, nothing outside, the size distribution at noise level (chi2 over noise at most
3). ``next/af3d-bunny-million.toml`` as written (about a million spheres in the bunny mesh;
``scripts/bench.sh`` times it and measures its memory), the same checks, and a small
version of it with radii five times larger. ``next/af3d-bunny-A.toml`` runs in
``scripts/bench.sh`` (two to three minutes); here its distribution packs a smaller bunny.
"""
import json

from conftest import run_grainpack, verify

SOLID_FRACTION_MIN = 0.57
OVERLAP_MAX_REL_RMIN = 1e-9
CHI2_OVER_NOISE_MAX = 3.0


def check(shared, scen, out, r_min):
    metrics = json.loads((out / "metrics.json").read_text())
    v = verify(shared, scen, out / "particles.csv")
    assert v["n"] == metrics["n"] > 0
    assert metrics["dimension"] == 3 and metrics["algorithm"] == "advancing-front"
    assert "front3d" in metrics
    # max_rel is relative to r_i + r_j; the bound is 1e-9 r_min in length
    assert v["overlap"]["max_rel"] * 2 * r_min <= OVERLAP_MAX_REL_RMIN * r_min, v["overlap"]
    assert v["containment"]["violations"] == 0, v["containment"]
    assert v["psd"]["chi2_over_noise"] <= CHI2_OVER_NOISE_MAX, v["psd"]
    assert abs(metrics["density"] - v["density"]) < 1e-6
    print(f"{scen.name}: n={v['n']} solid fraction={v['density']:.4f} "
          f"chi2/noise={v['psd']['chi2_over_noise']:.2f} time={metrics['time_s']['total']:.2f}s")
    return v


def test_af3d_box_as_written(binary, shared, tmp_path):
    scen = shared / "scenarios" / "next" / "af3d-box.toml"
    run_grainpack(binary, scen, tmp_path)
    v = check(shared, scen, tmp_path, r_min=0.02)
    assert v["density"] >= SOLID_FRACTION_MIN


def test_af3d_bunny_million_as_written(binary, shared, tmp_path):
    scen = shared / "scenarios" / "next" / "af3d-bunny-million.toml"
    run_grainpack(binary, scen, tmp_path)
    v = check(shared, scen, tmp_path, r_min=0.002)
    assert v["n"] >= 900_000
    assert v["density"] >= SOLID_FRACTION_MIN


def test_af3d_bunny_mesh_small(binary, shared, tmp_path):
    src = shared / "scenarios" / "next" / "af3d-bunny-million.toml"
    # the same scenario with larger radii, written beside the original so its mesh path holds
    scen = tmp_path / "af3d-bunny-small.toml"
    mesh = (src.parent / "../../data/meshes/bunny_xprotosphere.obj").resolve()
    text = src.read_text().replace("../../data/meshes/bunny_xprotosphere.obj", str(mesh))
    text = text.replace("min = 0.002", "min = 0.01").replace("max = 0.004", "max = 0.02")
    scen.write_text(text)
    out = tmp_path / "out"
    run_grainpack(binary, scen, out)
    v = check(shared, scen, out, r_min=0.01)
    assert v["density"] >= 0.55


# compaction (method.compact = true): the front packs shrunken radii, growth and relaxation
# go towards jamming; overlaps are bounded by the relaxation, not by the front's 1e-9
COMPACT_MEAN_OVERLAP_MAX = 1e-5
COMPACT_BHD_MAX = 3.5e-3


def check_compact(shared, scen, out):
    metrics = json.loads((out / "metrics.json").read_text())
    v = verify(shared, scen, out / "particles.csv")
    assert v["n"] == metrics["n"] > 0
    c = metrics["compaction"]
    assert c["scale_reached"] == 1.0 and not metrics.get("partial", False)
    assert v["overlap"]["mean_rel_over_all_particles"] <= COMPACT_MEAN_OVERLAP_MAX, v["overlap"]
    assert v["overlap"]["max_rel"] <= 1e-4, v["overlap"]
    assert v["containment"]["violations"] == 0, v["containment"]
    assert v["psd"]["bhattacharyya"] <= COMPACT_BHD_MAX, v["psd"]
    assert v["psd"]["chi2_over_noise"] <= CHI2_OVER_NOISE_MAX, v["psd"]
    print(f"{scen.name} compact: n={v['n']} solid fraction={v['density']:.4f} (front {c['solid_fraction_start']:.4f} "
          f"at scale {c['scale_start']:.4f}) removed={c['removed']} steps={c['steps']} "
          f"time={metrics['time_s']['total']:.2f}s")
    return v


def test_af3d_box_compact(binary, shared, tmp_path):
    scen = shared / "scenarios" / "next" / "af3d-box.toml"
    run_grainpack(binary, scen, tmp_path, "method.compact=true")
    v = check_compact(shared, scen, tmp_path)
    # the front alone reaches 0.58 here; issue 30 asks 0.62 (XProtoSphere: 0.622)
    assert v["density"] >= 0.62


def test_af3d_bunny_compact_small(binary, shared, tmp_path):
    """af3d-bunny-A's distribution (radii 1:5) with radii three times larger: ~7,000 spheres."""
    src = shared / "scenarios" / "next" / "af3d-bunny-A.toml"
    scen = tmp_path / "af3d-bunny-A-small.toml"
    mesh = (src.parent / "../../data/meshes/bunny_xprotosphere.obj").resolve()
    text = src.read_text().replace("../../data/meshes/bunny_xprotosphere.obj", str(mesh))
    text = text.replace("edges   = [0.003, 0.006, 0.010, 0.015]", "edges   = [0.009, 0.018, 0.030, 0.045]")
    assert "0.009" in text
    scen.write_text(text)
    out = tmp_path / "out"
    run_grainpack(binary, scen, out)
    v = check_compact(shared, scen, out)
    assert v["density"] >= 0.62
