#!/usr/bin/env bash
# Regenerates the tables of BENCHMARKS.md (not part of the test suite; needs ../shared).
#
#   scripts/bench.sh [--full] [--runs N] [--only TEXT] [--doc FILE] [--list]
#
# Every generated row of BENCHMARKS.md starts with its case name (`| bagi2005 AFMesh |`);
# this script reruns the rows it selects and rewrites those lines only, so a partial rerun
# updates its own rows and every other row keeps its figure. The document is rewritten
# after each row: an interrupted run keeps the rows it finished.
#
#   (default)    the quick rows: the 2D thesis cases, throughput and memory, the complex
#                containers, the small XProtoSphere and 3D-front cases (a few minutes on two
#                cores)
#   --full       also the slow rows: the full bunnies, the small armadillo, the every-mesh
#                sweep (hours), the peers in periodic cells (YADE, spheropack), the DEM
#                clients and the Box2D stability table
#   --runs N     runs a case, the median wall time is written (default 1)
#   --only TEXT  only the rows whose case name contains TEXT (implies --full's rows); a
#                whole case name selects that case alone
#   --doc FILE   update FILE instead of BENCHMARKS.md (to try the script without
#                touching the document)
#   --list       print the rows and their commands, run nothing
#
# Wall time, user time and peak memory come from /usr/bin/time -v, the packing's figures
# from its metrics.json (the periodic-cell table: from ../shared/tools/verify.py, for
# grainpack and the peers alike). Time the rows on an otherwise idle machine.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --locked -q -p grainpack-cli
exec python3 - "$@" <<'PY'
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import shutil
import tempfile
import tomllib
from pathlib import Path

ROOT = Path.cwd()
BIN = Path(os.environ.get("GRAINPACK_BIN", ROOT / "target/release/grainpack"))
SHARED = Path(os.environ.get("GRAINPACK_SHARED", ROOT.parent / "shared"))
PY = os.environ.get("PYTHON", str(ROOT / ".venv/bin/python"))

# The sweep's scenario: distribution A scaled by 1.58, about 50,000 spheres in the bunny.
SWEEP = """name = "sweep"
dimension = 3
seed = 1
[domain]
type = "mesh"
file = "{mesh}"
fit = 1.0
[radii]
type = "histogram"
edges   = [0.00474, 0.00948, 0.0158, 0.0237]
weights = [0.90, 0.09, 0.01]
[method]
algorithm = "xprotosphere"
overlap_tolerance = 0.6
"""


def row(table, case, scenario, sets=(), ref="", slow=False, text=None):
    return dict(table=table, case=case, scenario=scenario, sets=list(sets), ref=ref, slow=slow, text=text)


def thesis(case, scen, variant, ref):
    sets = [f"method.variant={variant}"] if variant else []
    return row("af", case, scen, sets, ref)


ROWS = [
    # 2D advancing front against the seed thesis (Lozano Ching)
    thesis("lognormal-circle AF16", "lognormal-circle", "AF16", "0.808 / 4.192 (Table 6.3)"),
    thesis("lognormal-circle AFMesh", "lognormal-circle", "AFMesh", "0.824 / 4.189 (Table 6.3)"),
    thesis("lognormal-circle AFMeshOLSIS", "lognormal-circle", "AFMeshOLSIS", "0.853 / 4.633 (Table 6.3)"),
    thesis("uniform-rect AFMesh", "uniform-rect", "AFMesh", "0.800 / 4.135 (Table 6.2)"),
    thesis("bagi2005 AFMesh", "bagi2005", "AFMesh", "0.828 / 4.194, 38,610 disks (Table 6.15)"),
    thesis("bagi2005 AFMeshOLSIS", "bagi2005", None, "0.8645 / 4.792 (Table 6.11, mean of 100)"),
    thesis("bagi2005-ols AFMeshOLS", "bagi2005-ols", None, "0.8512 / 4.516 (Table 6.10)"),
    thesis("benabbou2008 AFMeshOLS", "benabbou2008", None, "0.821 / 4.379 (Table 6.8, mean of 100)"),
    thesis("bidisperse-1.4 AFMeshOLS", "bidisperse-1.4", None, "0.8212 / 4.278 (Table 6.1)"),
    thesis("mono-circle AFMeshOLSISBS", "mono-circle", None, "0.883 / 5.73 (section 6.4)"),
    thesis("bagi2005-densify", "bagi2005-densify", None, "0.892 / 4.912, 62,466 disks (Table 6.15)"),
    thesis("ratio-1-6-strip AFMeshOLSIS", "ratio-1-6-strip", None, "0.853 / 4.660 (section 6.5)"),
    thesis("ratio-1-2-strip AFMeshOLSIS", "ratio-1-2-strip", None, "0.825 / 4.343 (section 6.5)"),
    # throughput and memory
    row("tp", "Bagi box AF16", "bagi2005", ["method.variant=AF16"]),
    row("tp", "Bagi box AFMesh", "bagi2005", ["method.variant=AFMesh"], "target <= 1.0 s; thesis 1.06 s (Table 6.15)"),
    row("tp", "Bagi box AFMeshOLSIS", "bagi2005", [], "target <= 3 s; thesis 12.28 s (Table 6.11)"),
    row("tp", "strip 2500x50 AF16", "ratio-1-2-strip", ["method.variant=AF16"]),
    row("tp", "strip 2500x50 AFMesh", "ratio-1-2-strip", ["method.variant=AFMesh"]),
    row("tp", "strip 2500x50 AFMeshOLSIS", "ratio-1-2-strip", [], "target <= 15 s; thesis 53 s, 6,700 disks/s (section 6.5)"),
] + [
    row("tp", f"square {side} {v}", "ratio-1-2-strip", [f"domain.max=[{side}, {side}]", f"method.variant={v}"])
    for v in ("AFMesh", "AFMeshOLSIS") for side in ("59.4", "188", "594")
] + [
    # complex containers
    row("cx", "af-holes-2d AFMeshOLSISBS", "af-holes-2d"),
    row("cx", "af-dragon-2d AFMeshOLSISBS", "af-dragon-2d"),
    row("cx", "af-berea-slice AFMeshOLSIS", "af-berea-slice", [], "771,970 disks, 0.83 / 4.38, 206 s (Table 6.17); target <= 60 s"),
    # XProtoSphere against the paper's Table 1
    row("xps", "xps-box-3d", "xps-box-3d"),
    row("xps", "xps-bunny-2d", "xps-bunny-2d"),
    row("xps", "xps-armadillo-small", "xps-armadillo-small", slow=True),
    row("xps", "xps-bunny-A", "xps-bunny-A", [], "282k; 0.31; 3.5e-3; 384.5 s", slow=True),
    row("xps", "xps-bunny-A steps 150", "xps-bunny-A", ["method.relax.steps=150"], "282k; 0.31; 3.5e-3; 384.5 s", slow=True),
    row("xps", "xps-bunny-A fast", "xps-bunny-A", ["method.relax.stall_steps=100", "method.relax.local_reach=2"],
        "282k; 0.31; 3.5e-3; 384.5 s", slow=True),
    row("xps", "xps-bunny-B", "xps-bunny-B", [], "387k; 0.352; 6.1e-3; 571.0 s", slow=True),
    row("xps", "xps-bunny-C", "xps-bunny-C", [], "206k; 0.38; 2.79e-2; 278.3 s", slow=True),
    # the 3D advancing front (issue 30's targets in the reference column)
    row("af3d", "af3d-box", "next/af3d-box", [], "pacgen 0.528; xps-box-3d 0.6218 (XProtoSphere table); target >= 0.57"),
    row("af3d", "af3d-box side 1.3", "next/af3d-box", ["domain.max=[1.3, 1.3, 1.3]"]),
    row("af3d", "af3d-box side 2.8", "next/af3d-box", ["domain.max=[2.8, 2.8, 2.8]"]),
    row("af3d", "af3d-bunny-million", "next/af3d-bunny-million", [], "target <= 40 s, <= 600 B/sphere, >= 0.57",
        slow=True),
    # the 3D front in a micro-CT volume (issue 32): a 200^3 crop of Berea, and the whole 400^3
    row("af3d", "af3d-berea-volume", "next/af3d-berea-volume", [], "target <= 60 s", slow=True),
    row("af3d", "af3d-berea-volume 400^3", "next/af3d-berea-volume", ["domain.crop=[[0, 400], [0, 400], [0, 400]]"],
        "the whole volume", slow=True),
    # the 3D front with compaction (issue 30's targets in the reference column)
    row("af3dc", "af3d-box compact", "next/af3d-box", ["method.compact=true"],
        "xps-box-3d 0.6218 (XProtoSphere table); spheropack 0.6174; target >= 0.62 in 3 s"),
    row("af3dc", "af3d-bunny-A", "next/af3d-bunny-A", [],
        "xps-bunny-A 0.3341 in 1,010 s; paper 0.31 in 384.5 s; target <= 0.340, BHD <= 3.5e-3 in 150 s",
        slow=True),
    # tiled runs (issue 33): one specimen in tiles on a Dask LocalCluster of worker processes
    # the ratio from runs on 1 and 2 workers taken in turn (the machine's speed drifts)
    dict(row("speedup", "tiles-2d 10^7 disks, speed-up 1 to 2 workers", "next/tiles-2d-hundred-million",
             ["domain.max=[1900.0, 1900.0]"], "target >= 1.8", slow=True),
         pair=("parallel.workers=1", "parallel.workers=2")),
    row("tiles", "tiles-2d-hundred-million", "next/tiles-2d-hundred-million", [],
        "2D front 123,000 disks/s on one core; target: every process <= 4 GB", slow=True),
    row("tiles", "tiles-3d-ten-million", "next/tiles-3d-ten-million", [], "target: every process <= 4 GB", slow=True),
    # periodic cells and targets (issue 31), beside peers on the same size distribution
    row("peri", "periodic-2d", "next/periodic-2d",
        ref="the thesis packs no periodic cell; the same run in a box of the same size: 0.8226"),
    row("peri", "periodic-3d", "next/periodic-3d"),
    row("peri", "periodic-3d-A", "next/periodic-3d-A"),
    row("peri", "target-2d", "next/target-2d"),
    row("peri", "target-3d", "next/target-3d"),
    # peers on the same size distribution: a command with {scen} and {out} filled in, writing
    # particles.csv and peer.json (scripts/peers/; --phi: the solid fraction YADE reaches)
    dict(row("peri", "periodic-3d YADE", "next/periodic-3d", slow=True),
         peer="yade -n -x scripts/peers/yade_periodic.py {scen} {out} --phi 0.62"),
    dict(row("peri", "periodic-3d-A YADE", "next/periodic-3d-A", slow=True),
         peer="yade -n -x scripts/peers/yade_periodic.py {scen} {out} --phi 0.64"),
    dict(row("peri", "periodic-3d spheropack", "next/periodic-3d", slow=True),
         peer="scripts/peers/spheropack_periodic.sh {scen} {out}"),
    dict(row("peri", "periodic-3d-A spheropack", "next/periodic-3d-A", slow=True),
         peer="scripts/peers/spheropack_periodic.sh {scen} {out} --timeout 1200"),
] + [
    row("mesh", m, None, slow=True, text=SWEEP)
    for m in ("bunny.obj", "armadillo.obj", "bunny_xprotosphere.obj", "penguin.obj", "spot.obj",
              "beast.obj", "cow.obj", "dragon.obj", "horse.ply", "suzanne.obj")
]


def command(r):
    if r["table"] == "mesh":
        return f"`scripts/bench.sh --only {r['case']}`"
    if r.get("peer"):
        return f"`{r['peer'].format(scen=r['scenario'] + '.toml', out='OUT')}`"
    sets = "".join(f" --set {s}" if " " not in s else f" --set '{s}'" for s in r["sets"])
    return f"`grainpack run {r['scenario']}.toml{sets}`"


def timed(r, out, runs):
    """Runs row r `runs` times; returns (metrics, wall, user, peak_kib) or (None, stderr...)."""
    scen = SHARED / "scenarios" / f"{r['scenario']}.toml" if r["scenario"] else out / "scenario.toml"
    if r["text"]:
        out.mkdir(parents=True, exist_ok=True)
        scen.write_text(r["text"].format(mesh=SHARED / "data" / "meshes" / r["case"]))
    walls, users, peaks, packs = [], [], [], []
    for _ in range(runs):
        # a fresh folder each time: a tiled run resumes from the tiles it finds
        shutil.rmtree(out / "run", ignore_errors=True)
        cmd = ["/usr/bin/time", "-v", str(BIN), "run", str(scen), "--out", str(out / "run"), "--quiet"]
        if r.get("peer"):
            cmd = ["/usr/bin/time", "-v", *r["peer"].format(scen=scen, out=out / "run").split()]
        for s in r["sets"]:
            cmd += ["--set", s]
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            lines = [ln for ln in p.stderr.splitlines() if not ln.startswith("\t") and "exit status" not in ln]
            # a peer's own message, else grainpack's first problem without the file, key and mesh path
            lines = [ln for ln in lines if "_periodic: " in ln] or lines
            msg = re.sub(r"^grainpack: error: \S+: [\w.]+: (\S+: )?", "", lines[0] if lines else "")
            return None, re.split(r" \(|; ", msg)[0], 0, 0
        if r.get("peer"):
            packs.append(json.loads((out / "run" / "peer.json").read_text())["wall_s"])
        t = p.stderr
        wall = re.search(r"Elapsed \(wall clock\) time.*: (\S+)", t).group(1)
        walls.append(sum(float(x) * 60**i for i, x in enumerate(reversed(wall.split(":")))))
        users.append(float(re.search(r"User time \(seconds\): (\S+)", t).group(1)))
        peaks.append(int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", t).group(1)))
    if r.get("peer"):  # the peer's own figures, in metrics.json's keys
        m = json.loads((out / "run" / "peer.json").read_text())
        m["time_s"] = {"packing": statistics.median(packs)}
    else:
        m = json.loads((out / "run" / "metrics.json").read_text())
    return m, statistics.median(walls), statistics.median(users), statistics.median(peaks)


def verified(r, out):
    """verify.py's figures for the row's particles.csv (the periodic-cell table)."""
    scen = SHARED / "scenarios" / f"{r['scenario']}.toml"
    p = subprocess.run([PY, str(SHARED / "tools" / "verify.py"), str(scen), str(out / "run" / "particles.csv")],
                       capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"bench.sh: verify.py failed on {r['case']}: {p.stderr.strip()[-300:]}")
    return json.loads(p.stdout)


def reference(r):
    """The scenario's jammed solid fraction ([reference]) or its [target], else the row's own."""
    sc = tomllib.loads((SHARED / "scenarios" / f"{r['scenario']}.toml").read_text())
    jam, tgt = sc.get("reference", {}).get("jammed_solid_fraction"), sc.get("target", {})
    if jam:
        return f"jammed {jam}"
    t = "".join(f"target {k.replace('_', ' ')} {v}" for k, v in tgt.items() if k in ("porosity", "solid_fraction"))
    return t or r["ref"]


def paired(r, out, runs):
    """A speed-up: the row run with each of its two `pair` settings in turn, `runs` times;
    the cells: both median walls and the median of the pairs' ratios."""
    walls = ([], [])
    for _ in range(runs):
        for i, s in enumerate(r["pair"]):
            m, wall, _, _ = timed(dict(r, sets=r["sets"] + [s]), out, 1)
            if m is None:
                sys.exit(f"bench.sh: {r['case']} failed: {wall}")
            walls[i].append(wall)
    ratios = [a / b for a, b in zip(*walls)]
    return [f"{statistics.median(walls[0]):.1f} / {statistics.median(walls[1]):.1f}",
            f"{statistics.median(ratios):.2f} (pairs: {', '.join(f'{x:.2f}' for x in ratios)})", r["ref"]]


def get(m, *paths, default=float("nan")):
    """The first of the dotted `paths` that metrics.json has (its keys may move)."""
    for path in paths:
        v = m
        for k in path.split("."):
            v = v.get(k) if isinstance(v, dict) else None
        if v is not None:
            return v
    return default


def sci(x):
    """`3.8e-5`, not `3.8e-05`; 0 as `0`."""
    if x == 0:
        return "0"
    mant, exp = f"{x:.1e}".split("e")
    return f"{mant}e{int(exp)}"


def cells(r, m, wall, user, peak):
    n = int(get(m, "n"))
    dens = get(m, "density")
    z = get(m, "coordination")
    pack = get(m, "time_s.packing", "time_s.total")
    t = r["table"]
    if t == "af":
        return [f"{n:,}", f"{dens:.4f}", f"{z:.3f}", r["ref"]]
    if t == "cx":
        return [f"{n:,}", f"{dens:.4f}", f"{z:.3f}", f"{wall:.2f}", r["ref"]]
    if t == "peri":
        v = m["verify"]
        return [f"{v['n']:,}", f"{v['density']:.4f}", sci(v["overlap"]["max_rel"]), f"{v['psd']['chi2_over_noise']:.2f}",
                f"{get(m, 'radius_scale', default=1.0):.4f}", f"{wall:,.1f} ({user:,.1f})",
                reference(r) + ("" if m.get("status", "jammed") == "jammed" else
                                f"; stopped by {m['status']} at median reduced pressure {m['median_pressure']:.0e}")]
    if t == "tp":
        return [f"{n:,}", f"{wall:.2f}", f"{pack:.2f}", f"{peak / 1024:.0f}", f"{peak * 1024 / n:.0f}", r["ref"]]
    por = get(m, "porosity", default=1.0 - dens)
    ov = get(m, "overlap.max_rel")
    bhd = get(m, "psd.bhattacharyya")
    if t == "af3d":
        chi = get(m, "psd.chi2_over_noise")
        return [f"{n:,}", f"{dens:.4f}", sci(ov), f"{chi:.2f}", f"{wall:,.2f} ({user:,.2f})", f"{peak / 1024:.0f}",
                f"{peak * 1024 / n:.0f}", r["ref"]]
    if t == "af3dc":
        mean = get(m, "overlap.mean_rel")
        start = get(m, "compaction.solid_fraction_start")
        return [f"{n:,}", f"{dens:.4f} ({start:.4f})", f"{por:.4f}", sci(mean), sci(bhd), f"{wall:,.2f} ({user:,.2f})",
                f"{peak / 1024:.0f}", r["ref"]]
    if t == "tiles":
        peak_proc = get(m, "tiles.peak_process_bytes", default=peak * 1024)
        return [f"{n:,}", f"{dens:.4f}", sci(ov), f"{wall:,.0f} ({user:,.0f})", f"{n / wall:,.0f}",
                f"{peak_proc / 2**20:,.0f}", r["ref"]]
    if t == "xps":
        return [f"{n:,}", f"{por:.4f}", sci(ov), sci(bhd), f"{wall:,.0f} ({user:,.0f})", f"{peak / 1024:.0f}",
                r["ref"]]
    return ["packs", f"{n:,}", f"{por:.4f}", sci(bhd), f"{wall:,.0f} ({user:,.0f})"]


def replace_row(doc, case, new_cells, cmd):
    text = doc.read_text()
    prefix = f"| {case} |"
    lines = text.split("\n")
    hits = [i for i, ln in enumerate(lines) if ln.startswith(prefix)]
    if len(hits) != 1:
        sys.exit(f"bench.sh: {doc} has {len(hits)} rows for `{case}` (expected one)")
    lines[hits[0]] = "| " + " | ".join([case, cmd, *new_cells]) + " |"
    doc.write_text("\n".join(lines))


def clients(doc):
    """The DEM clients' displacement table, from the summary tests/clients prints."""
    env = dict(os.environ, GRAINPACK_REQUIRE_CLIENTS="1", GRAINPACK_BIN=str(BIN))
    p = subprocess.run([PY, "-m", "pytest", "-q", "tests/clients", "-k", "liggghts or yade or box2d"],
                       capture_output=True, text=True, env=env)
    for ln in p.stdout.splitlines():
        f = ln.split(None, 4)
        if len(f) >= 4 and f[0] in ("LIGGGHTS", "YADE", "Box2D"):
            replace_row(doc, f[0], [f[1], f"{float(f[2]):.3f}", f"{float(f[3]):.3f}", f[4] if len(f) > 4 else ""],
                        "`pytest tests/clients`")
            print(f"{f[0]}: updated")


def stability(doc):
    """The Box2D stability rows, from scripts/stability.py (one row per variant and seed)."""
    p = subprocess.run([PY, "scripts/stability.py", str(SHARED), "--seeds", "3"], capture_output=True, text=True)
    for ln in p.stdout.splitlines():
        c = [x.strip() for x in ln.strip("|").split("|")]
        if len(c) >= 2 and re.fullmatch(r"\S+, seed \d+", c[0]):
            replace_row(doc, c[0], c[2:], f"`{c[1]}`")
            print(f"{c[0]}: updated")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--full", action="store_true")
    ap.add_argument("--runs", type=int, default=1)
    ap.add_argument("--only")
    ap.add_argument("--doc", default="BENCHMARKS.md")
    ap.add_argument("--list", action="store_true")
    a = ap.parse_args()
    doc = Path(a.doc)
    rows = [r for r in ROWS if (a.only and a.only in r["case"]) or (not a.only and (a.full or not r["slow"]))]
    # a case's whole name selects that case alone (`af3d-berea-volume`, not its 400^3 row)
    rows = [r for r in rows if r["case"] == a.only] or rows
    if a.list:
        for r in rows:
            print(f"{r['table']:5} {'slow' if r['slow'] else 'quick':5} {r['case']:32} {command(r)}")
        return
    if not (SHARED / "scenarios").is_dir():
        sys.exit(f"bench.sh: {SHARED}/scenarios not found (set GRAINPACK_SHARED)")
    print(f"load average before: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores", flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        for k, r in enumerate(rows):
            if r.get("pair"):
                new = paired(r, Path(tmp) / str(k), max(a.runs, 3))
                replace_row(doc, r["case"], new, command(r) + " with " + " / ".join(f"`{s}`" for s in r["pair"]))
                print(f"{r['case']}: {' | '.join(new)}", flush=True)
                continue
            m, wall, user, peak = timed(r, Path(tmp) / str(k), a.runs)
            if m is None and r["table"] == "peri":  # a capability still being written: say so
                new = [f"fails: {wall}", "", "", "", "", "", reference(r)]
            elif m is None:
                if r["table"] != "mesh":
                    sys.exit(f"bench.sh: {r['case']} failed: {wall}")
                new = [f"refused: {wall}", "", "", "", ""]
            else:
                if r["table"] == "peri":
                    m = dict(m, verify=verified(r, Path(tmp) / str(k)))
                new = cells(r, m, wall, user, peak)
            replace_row(doc, r["case"], new, command(r))
            print(f"{r['case']}: {' | '.join(new)}", flush=True)
    if a.full and not a.only:
        clients(doc)
        stability(doc)


main()
PY
