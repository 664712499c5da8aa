# YADE's periodic dense packing of a grainpack scenario's size distribution (issue 31's peer).
#
#   yade -n -x scripts/peers/yade_periodic.py SCENARIO.toml OUTDIR [--seed S] [--phi F]
#
# Reads [domain] (a 3D periodic cell) and [radii] (uniform or histogram, by number), and packs
# the route of YADE's pack.randomPeriPack (SpherePack.makeCloud, then PeriIsoCompressor with
# randomPeriPack's engines and material), except that the cloud takes the scenario's PSD:
# randomPeriPack and randomDensePack only know a mean radius and a uniform fuzz.
# makeCloud(psdSizes, psdCumm, num) draws `num` radii deterministically from the PSD
# (psdSizes are diameters; psdCumm is by number unless distributeMass=True) and places
# them, largest first, in a loose cloud (solid fraction 0.15). The compressor shrinks the
# cell until the stress target; the packing is then scaled isotropically into the
# scenario's cell, which keeps the solid fraction and the relative overlaps but multiplies
# every radius by `radius_scale`. `num` is chosen so that a packing at solid fraction F
# (--phi, default 0.62, about what this route reaches) fills the scenario's cell, so
# radius_scale = (achieved / F)^(1/3); a PSD scaling makeCloud applied is folded in.
#
# Writes OUTDIR/particles.csv (x,y,z,r, centres wrapped into the cell) and OUTDIR/peer.json
# (wall time of makeCloud and the compression, n, solid fraction, radius_scale, ...).
import json
import math
import os
import sys
import time
import tomllib
from pathlib import Path


def fail(msg):
    # yade -x swallows SystemExit and exits 0: leave with the message and status 2
    print(f"yade_periodic: {msg}", file=sys.stderr, flush=True)
    os._exit(2)


def psd(radii):
    """(psdSizes, psdCumm, mean sphere volume) for the [radii] table, by number."""
    kind = radii.get("type")
    if radii.get("basis", "number") != "number":
        fail("[radii] basis must be \"number\" (by-volume distributions are not supported)")
    if kind not in ("uniform", "histogram"):
        fail(f"[radii] type {kind!r} is not supported (uniform or histogram only)")
    try:
        if kind == "uniform":
            edges, weights = [float(radii["min"]), float(radii["max"])], [1.0]
        else:
            edges, weights = [float(e) for e in radii["edges"]], [float(w) for w in radii["weights"]]
    except (KeyError, TypeError, ValueError) as e:
        fail(f"[radii] {kind}: missing or bad key {e}")
    if len(edges) != len(weights) + 1 or edges[0] <= 0 or any(b <= a for a, b in zip(edges, edges[1:])) \
            or any(w < 0 for w in weights) or sum(weights) <= 0:
        fail("[radii]: edges must increase from > 0 and give one more entry than weights (>= 0, not all 0)")
    total = sum(weights)
    cumm = [0.0]
    for w in weights:
        cumm.append(cumm[-1] + w / total)
    cumm[-1] = 1.0  # makeCloud wants exactly 0 and 1 at the ends
    # uniform density within each bin: E[r^3] = (b^4 - a^4) / (4 (b - a))
    r3 = sum(w / total * (b**4 - a**4) / (4 * (b - a)) for w, a, b in zip(weights, edges, edges[1:]))
    return [2 * e for e in edges], cumm, 4.0 / 3.0 * math.pi * r3


def main(argv):
    args, opts = [], {}
    while argv:
        a = argv.pop(0)
        if a in ("--seed", "--phi") and argv:
            opts[a] = argv.pop(0)
        elif a.startswith("--"):
            fail(f"unknown option {a}")
        else:
            args.append(a)
    if len(args) != 2:
        fail("usage: yade -n -x yade_periodic.py SCENARIO.toml OUTDIR [--seed S] [--phi F]")
    try:
        scen = tomllib.loads(Path(args[0]).read_text())
        seed = int(opts.get("--seed", scen.get("seed", 1)))
        phi = float(opts.get("--phi", 0.62))
    except (OSError, ValueError, tomllib.TOMLDecodeError) as e:
        fail(f"{args[0]}: {e}")
    dom = scen.get("domain", {})
    if dom.get("type") != "periodic" or len(dom.get("min", [])) != 3 or len(dom.get("max", [])) != 3:
        fail(f"{args[0]}: [domain] must be a 3D periodic cell (type = \"periodic\", min and max of 3 numbers)")
    try:
        lo, hi = [float(x) for x in dom["min"]], [float(x) for x in dom["max"]]
    except (TypeError, ValueError):
        fail(f"{args[0]}: [domain] min and max must be numbers")
    size = [b - a for a, b in zip(lo, hi)]
    if min(size) <= 0 or not 0 < phi < 1:
        fail("the cell must have positive sides and --phi lie in (0, 1)")
    sizes, cumm, v_mean = psd(scen.get("radii", {}))
    volume = size[0] * size[1] * size[2]
    num = round(phi * volume / v_mean)
    cloud = [s * (phi / 0.15) ** (1 / 3) for s in size]  # the cloud's cell, at solid fraction 0.15

    from yade import pack  # noqa: E402  (yade's own modules: only inside yade)
    t0 = time.perf_counter()
    O.periodic = True
    O.cell.setBox(cloud)
    sp = pack.SpherePack()
    # makeCloud scales the PSD down when its estimate of the spheres' volume (about 6 times
    # the true one in 2023.02a) exceeds (1 - porosity) of the cell: a small porosity avoids it
    made = sp.makeCloud(Vector3.Zero, O.cell.refSize, num=num, periodic=True, porosity=1e-3, psdSizes=sizes,
                        psdCumm=cumm, distributeMass=False, seed=seed)
    t_cloud = time.perf_counter() - t0
    if made != num:
        fail(f"makeCloud placed {made} of {num} spheres")
    # randomPeriPack's engines and material (frictional, stiff spheres; two stress stages)
    r_mean = sum(r for _, r in sp) / len(sp)
    O.materials.append(FrictMat(young=30e9, frictionAngle=0.1, poisson=0.3, density=1e3))
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist=0.05 * r_mean),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                        [Law2_ScGeom_FrictPhys_CundallStrack()]),
        PeriIsoCompressor(charLen=2 * r_mean, stresses=[-100e9, -1e8], maxUnbalanced=1e-2, doneHook="O.pause()",
                          globalUpdateInt=20, keepProportions=True),
        NewtonIntegrator(damping=0.8),
    ]
    for c, r in sp:
        O.bodies.append(utils.sphere(c, r))
    O.dt = utils.PWaveTimeStep()
    O.run()
    O.wait()
    wall = time.perf_counter() - t0

    cell = list(O.cell.size)
    scale = size[0] / cell[0]  # keepProportions: one factor for all three axes
    psd_scale = sp.appliedPsdScaling if sp.appliedPsdScaling < 1 else 1.0
    out = Path(args[1])
    out.mkdir(parents=True, exist_ok=True)
    rows, solid = [], 0.0
    for b in O.bodies:
        p = O.cell.wrap(b.state.pos)  # into [0, cell size); scaled, wrapped again against round-off
        x = [lo[k] + (p[k] * scale) % size[k] for k in range(3)]
        x = [lo[k] if x[k] >= hi[k] else x[k] for k in range(3)]
        r = b.shape.radius * scale
        solid += 4.0 / 3.0 * math.pi * r**3
        rows.append(",".join(repr(float(v)) for v in (*x, r)))
    (out / "particles.csv").write_text("x,y,z,r\n" + "\n".join(rows) + "\n")
    peer = dict(peer="yade", version=version, route="makeCloud(psd, num) + PeriIsoCompressor (randomPeriPack's engines)",
                n=len(rows), num_requested=num, made=made, psd_scaling=psd_scale, wall_s=wall, cloud_s=t_cloud,
                iterations=O.iter, threads=O.numThreads, solid_fraction=solid / volume, radius_scale=scale * psd_scale,
                compressed_cell=cell, seed=seed, phi_guess=phi)
    (out / "peer.json").write_text(json.dumps(peer, indent=1) + "\n")
    print(json.dumps(peer))


main(sys.argv[1:])
