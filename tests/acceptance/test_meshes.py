"""Acceptance of issue 32, meshes: every mesh of ../shared/data/meshes packs with no flag,
by XProtoSphere and by the 3D advancing front, with nothing outside by the generalized
winding number (verify.py's --winding test: 42 points of every sphere's surface at winding
number at least 1/2, the inside of the union of the parts and of a mesh with small holes)
and no overlap (verify.py); a mesh with defects names them in metrics.json and on stderr.

Kept short: a few hundred spheres a mesh and four XProtoSphere rounds here (the horse's
97k triangles make it the slowest, tens of seconds); the figures at about 5,000 spheres come
from scripts/bench_meshes.py. The winding test needs libigl
(`pip install libigl`): without it these tests skip (fail in strict mode).
"""
import importlib.util
import json
import math
import sys

import pytest

from conftest import SHARED, STRICT, run_grainpack, verify

#: spheres a mesh (about): small, for the time
SPHERES = 300
#: largest overlap, relative to the smaller radius (XProtoSphere relaxes to within about 1e-6)
OVERLAP_MAX_REL = 1e-4
MEAN_OVERLAP_MAX = 1e-5
#: as tests/acceptance/test_xprotosphere.py: no sphere more than 1% outside (plain test)
OUTSIDE_MAX = 0.01
WINDING_MIN = 0.5

MESHES = sorted(p for p in (SHARED / "data" / "meshes").glob("*") if p.suffix in (".obj", ".stl", ".ply"))
ALGORITHMS = {
    "xprotosphere": 'algorithm = "xprotosphere"\ninsertions = 4\nrelax = { steps = 200 }',
    "advancing-front": 'algorithm = "advancing-front"',
}


def verify_module():
    if importlib.util.find_spec("igl") is None or importlib.util.find_spec("trimesh") is None:
        if STRICT:
            pytest.fail("verify.py --winding needs libigl and trimesh in the test environment")
        pytest.skip("verify.py --winding needs libigl (pip install libigl): skipped")
    sys.path.insert(0, str(SHARED / "tools"))
    import verify as v
    return v


def scenario(path, mesh, volume, method):
    """A scenario at `path` packing about SPHERES spheres into `mesh` (fit 1)."""
    r = (0.55 * volume / (SPHERES * 4.0 / 3.0 * math.pi)) ** (1.0 / 3.0)
    path.write_text(f"""
name = "{mesh.stem}"
dimension = 3
seed = 1
[domain]
type = "mesh"
file = "{mesh}"
fit = 1.0
[radii]
type = "uniform"
min = {0.8 * r:.6g}
max = {1.2 * r:.6g}
[method]
{method}
""")
    return path


@pytest.mark.parametrize("algorithm", list(ALGORITHMS))
@pytest.mark.parametrize("mesh", MESHES or ["(no ../shared)"], ids=lambda p: getattr(p, "name", str(p)))
def test_every_mesh_packs_with_no_flag(binary, shared, tmp_path, mesh, algorithm):
    v = verify_module()
    import trimesh

    m = trimesh.load(mesh, force="mesh")
    m.apply_scale(1.0 / float((m.bounds[1] - m.bounds[0]).max()))
    scen = scenario(tmp_path / "mesh.toml", mesh, abs(float(m.volume)), ALGORITHMS[algorithm])
    p = run_grainpack(binary, scen, tmp_path / "out")
    metrics = json.loads((tmp_path / "out" / "metrics.json").read_text())
    report = metrics["mesh"]
    defective = not report["closed"] or report["self_intersecting_pairs"] > 0
    assert bool(report["defects"]) == defective, report
    assert ("warning" in p.stderr) == defective, p.stderr
    assert metrics["n"] > SPHERES / 3, metrics["n"]
    # the winding number of the mesh as grainpack packs it: a file wound inward (horse.ply)
    # is flipped (docs/scenarios.md), which verify.py's winding number does not do
    if m.volume < 0:
        m.invert()
    pos, r = v.load_particles(tmp_path / "out" / "particles.csv")
    w = v.winding_containment(m, pos, r, limit=len(r))
    assert w["violations"] == 0 and w["min_winding"] >= WINDING_MIN, w
    check = verify(shared, scen, tmp_path / "out" / "particles.csv")
    assert check["n"] == metrics["n"]
    assert check["overlap"]["max_rel"] <= OVERLAP_MAX_REL, check["overlap"]
    assert check["overlap"]["mean_rel_over_all_particles"] <= MEAN_OVERLAP_MAX, check["overlap"]
    if not defective:
        # a clean mesh: the plain distance to the nearest triangle agrees
        assert check["containment"]["worst_rel"] <= OUTSIDE_MAX, check["containment"]
    print(f"{mesh.name} {algorithm}: n={metrics['n']} density={metrics['density']:.4f} "
          f"inside={report['inside_test']} min_winding={w['min_winding']:.3f} "
          f"overlap={check['overlap']['max_rel']:.1e} time={metrics['time_s']['total']:.1f}s")
