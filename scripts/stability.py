#!/usr/bin/env python3
"""Stability figure of the seed thesis (section 6.8): the log-normal circle case packed by
AF16, AFMeshOLSIS and AFMeshOLSISBS (Br_min = 0.07), each settled under gravity in
Box2D inside its circular container; prints the maximum and mean displacement of the
particles, in the scenario's length unit u and in mean radii.

Usage: .venv/bin/python scripts/stability.py [SHARED_FOLDER] [--seconds S] [--seeds K]
(needs the grainpack package and the box2d module, as scripts/test.sh installs them).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "clients"))

import grainpack  # noqa: E402
from box2d_settle import settle  # noqa: E402

#: (variant, overrides) as in the thesis: the third pack adds BS with Br_min = 0.07.
VARIANTS = [
    ("AF16", {"method.variant": "AF16"}),
    ("AFMeshOLSIS", {"method.variant": "AFMeshOLSIS"}),
    ("AFMeshOLSISBS", {"method.variant": "AFMeshOLSISBS", "method.boundary_min_radius": 0.07}),
]
#: The thesis's figures (Figure 6.20): max and mean displacement, unit u.
THESIS = {"AF16": (1.276, 0.673), "AFMeshOLSIS": (0.981, 0.383), "AFMeshOLSISBS": (0.779, 0.365)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("shared", nargs="?", default=str(ROOT.parent / "shared"))
    ap.add_argument("--seconds", type=float, default=20.0, help="simulated time at most (default 20)")
    ap.add_argument("--seeds", type=int, default=1, help="packings per variant (seeds 1..K; default 1)")
    args = ap.parse_args()
    scenario = Path(args.shared) / "scenarios" / "lognormal-circle.toml"
    if not scenario.is_file():
        print(f"{scenario} not found", file=sys.stderr)
        return 2
    # the columns of BENCHMARKS.md's stability table (scripts/bench.sh --full copies the rows)
    print("| case | command | particles | coordination | max disp. (u) | mean disp. (u) | max / mean (mean radii) | thesis max / mean (u) |")
    print("|---|---|---|---|---|---|---|---|")
    for name, overrides in VARIANTS:
        for seed in range(1, args.seeds + 1):
            p = grainpack.pack(scenario, overrides={**overrides, "seed": seed})
            t = time.perf_counter()
            s = settle(p.centers, p.radii, ("circle", (0.0, 0.0), 10.0), seconds=args.seconds)
            wall = time.perf_counter() - t
            d = s.displacement
            rm = float(p.radii.mean())
            tmax, tmean = THESIS[name]
            print(
                f"| {name}, seed {seed} | scripts/stability.py --seeds {args.seeds} | {len(p):,} | "
                f"{p.metrics['coordination']:.3f} | {d.max():.3f} | {d.mean():.3f} | "
                f"{d.max() / rm:.2f} / {d.mean() / rm:.2f} | {tmax} / {tmean} |",
                flush=True,
            )
            print(f"  ({wall:.1f} s of Box2D, {s.steps} steps{', asleep' if s.asleep else ''})", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
