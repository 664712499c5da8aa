#!/usr/bin/env python3
"""Every mesh of ../shared/data/meshes packed with no flag at about N spheres (issue 32), by
XProtoSphere and the 3D advancing front, and checked by ../shared/tools/verify.py: the
generalized winding number over every sphere's surface (--winding's test, on the mesh as
grainpack packs it: a file wound inward is flipped), overlap, PSD; user-CPU seconds and peak
memory from /usr/bin/time. Needs libigl and trimesh in the Python that runs it.

    scripts/bench_meshes.py [N] [ALGORITHMS] [MESHES]      e.g. 5000 xprotosphere cow,horse
"""
import json
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SHARED = Path(os.environ.get("GRAINPACK_SHARED", ROOT.parent / "shared"))
sys.path.insert(0, str(SHARED / "tools"))
import trimesh  # noqa: E402
import verify as V  # noqa: E402

N = int(sys.argv[1]) if len(sys.argv) > 1 else 5000
ALGS = sys.argv[2].split(",") if len(sys.argv) > 2 else ["xprotosphere", "advancing-front"]
ONLY = sys.argv[3].split(",") if len(sys.argv) > 3 else None
BIN = ROOT / "target" / "release" / "grainpack"


def main():
    tmp = Path(tempfile.mkdtemp())
    for mesh in sorted((SHARED / "data" / "meshes").glob("*")):
        if mesh.suffix not in (".obj", ".ply", ".stl") or (ONLY and mesh.stem not in ONLY):
            continue
        m = trimesh.load(mesh, force="mesh")
        m.apply_scale(1.0 / float((m.bounds[1] - m.bounds[0]).max()))
        rbar = (0.55 * abs(m.volume) / (N * 4 / 3 * math.pi)) ** (1 / 3)
        if m.volume < 0:
            m.invert()
        for alg in ALGS:
            name = f"{mesh.stem}-{alg}"
            scen = tmp / f"{name}.toml"
            scen.write_text(f'name = "{name}"\ndimension = 3\nseed = 1\n[domain]\ntype = "mesh"\nfile = "{mesh}"\n'
                            f'fit = 1.0\n[radii]\ntype = "uniform"\nmin = {0.8 * rbar:.6g}\nmax = {1.2 * rbar:.6g}\n'
                            f'[method]\nalgorithm = "{alg}"\n')
            out = tmp / name
            p = subprocess.run(["/usr/bin/time", "-f", "%U %M", str(BIN), "run", str(scen), "--out", str(out),
                                "--quiet"], capture_output=True, text=True)
            if p.returncode != 0:
                print(f"{name}: FAILED {p.stderr.strip()[-300:]}", flush=True)
                continue
            user, mem = p.stderr.strip().splitlines()[-1].split()
            met = json.loads((out / "metrics.json").read_text())
            pos, r = V.load_particles(out / "particles.csv")
            w = V.winding_containment(m, pos, r, limit=len(r))
            v = json.loads(subprocess.run([sys.executable, str(SHARED / "tools" / "verify.py"), str(scen),
                                           str(out / "particles.csv"), "--json"],
                                          capture_output=True, text=True).stdout)
            print(f"{name}: n={met['n']} density={met['density']:.4f} inside={met['mesh']['inside_test']} "
                  f"winding_violations={w['violations']}/{w['checked']} min_winding={w['min_winding']:.3f} "
                  f"overlap_max_rel={v['overlap']['max_rel']:.2e} "
                  f"bhattacharyya={v['psd']['bhattacharyya']:.2e} user={user}s peak={int(mem) // 1024}MB", flush=True)


if __name__ == "__main__":
    main()
