#!/usr/bin/env bash
# spheropack (event-driven Lubachevsky-Stillinger growth to jamming; MIT, header-only C++20
# core) on a grainpack scenario's size distribution in its 3D periodic cell (issue 31's peer).
#
#   scripts/peers/spheropack_periodic.sh SCENARIO.toml OUTDIR [--phi F] [--pressure P] [--timeout S]
#
# Needs a copy of spheropack's source (SPHEROPACK_SRC, default /tmp/spheropack-src: the
# folder holding include/spheropack/ls_packing.hpp; it is not part of this repository) and
# g++ >= 12. The small driver below is compiled once into SPHEROPACK_BUILD (default
# /tmp/spheropack-build).
#
# The radii are the scenario's (uniform or histogram, by number), n deterministic quantiles,
# with n such that they fill the cell at solid fraction F (--phi; default the scenario's
# [reference] jammed_solid_fraction, else 0.64). LS keeps their ratios and grows them all by
# one factor until jamming (spheropack's density="max" defaults: growth rate 0.02, the
# elastic-growing collision rule, jammed at median reduced pressure P = 1e9), so the final
# radii are the scenario's times `radius_scale` (near 1 when F is the jammed fraction).
# Writes OUTDIR/particles.csv (x,y,z,r) and OUTDIR/peer.json (wall time of the run, n,
# status: "jammed", or "timeout" after S seconds (default 3600) with the packing reached).
set -euo pipefail
fail() { echo "spheropack_periodic: $*" >&2; exit 2; }

here=$(cd "$(dirname "$0")/../.." && pwd)
src=${SPHEROPACK_SRC:-/tmp/spheropack-src}
build=${SPHEROPACK_BUILD:-/tmp/spheropack-build}
py=${GRAINPACK_PYTHON:-$here/.venv/bin/python}
[ -x "$py" ] || py=python3
phi="" pressure=1e9 timeout=3600 args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --phi) [ $# -ge 2 ] || fail "--phi needs a value"; phi=$2; shift 2 ;;
    --pressure) [ $# -ge 2 ] || fail "--pressure needs a value"; pressure=$2; shift 2 ;;
    --timeout) [ $# -ge 2 ] || fail "--timeout needs a value"; timeout=$2; shift 2 ;;
    --*) fail "unknown option $1" ;;
    *) args+=("$1"); shift ;;
  esac
done
[ ${#args[@]} -eq 2 ] || fail "usage: spheropack_periodic.sh SCENARIO.toml OUTDIR [--phi F] [--pressure P] [--timeout S]"
scen=${args[0]} out=${args[1]}
[ -f "$src/include/spheropack/ls_packing.hpp" ] ||
  fail "spheropack's source not found: set SPHEROPACK_SRC to the folder holding include/spheropack/ls_packing.hpp"

# The driver: reads "Lx Ly Lz x0 y0 z0 seed timeout pressure", then one radius a line.
mkdir -p "$build" "$out"
if [ ! -x "$build/lsdriver" ] || [ "$0" -nt "$build/lsdriver" ]; then
  cat > "$build/lsdriver.cpp" <<'CPP'
#include <cstdio>
#include <iostream>
#include <spheropack/ls_packing.hpp>
int main() {
  using namespace spheropack;
  Box<3> box;
  double lo[3], timeout, pressure;
  unsigned long long seed;
  std::cin >> box.L[0] >> box.L[1] >> box.L[2] >> lo[0] >> lo[1] >> lo[2] >> seed >> timeout >> pressure;
  box.periodic = {true, true, true};
  std::vector<double> radii;
  for (double r; std::cin >> r;) radii.push_back(r);
  PackingOptions opt;
  opt.target_scale = never;  // density="max": grow until jammed
  opt.jammed_pressure = pressure;
  opt.rule = CollisionRule::elastic_growing;
  opt.timeout = timeout;
  opt.seed = seed;
  try {
    LSPacking<3> p(box, radii, opt);
    const PackingStats& s = p.run();
    const auto x = p.positions();
    const auto r = p.radii();
    std::printf("x,y,z,r\n");
    for (std::size_t i = 0; i < x.size(); ++i) {
      double c[3];
      for (int k = 0; k < 3; ++k) c[k] = lo[k] + x[i][k] < lo[k] + box.L[k] ? lo[k] + x[i][k] : lo[k];
      std::printf("%.17g,%.17g,%.17g,%.17g\n", c[0], c[1], c[2], r[i]);
    }
    std::fprintf(stderr,
                 "{\"status\": \"%s\", \"wall_s\": %.3f, \"n\": %zu, \"solid_fraction\": %.6f, \"radius_scale\": %.6f, "
                 "\"reduced_pressure\": %.4g, \"median_pressure\": %.4g, \"collisions\": %llu, \"shrink_factor\": %.17g}\n",
                 to_string(s.status), s.wall_time, x.size(), s.density, s.scale, s.reduced_pressure, s.median_pressure,
                 static_cast<unsigned long long>(s.n_collisions), s.shrink_factor);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "spheropack: %s\n", e.what());
    return 1;
  }
}
CPP
  g++ -O2 -std=c++20 -ffp-contract=off -I "$src/include" -o "$build/lsdriver" "$build/lsdriver.cpp" ||
    fail "could not compile the driver against $src"
fi

# The scenario's cell and radii (one clear message for anything it cannot use).
"$py" - "$scen" "$phi" "$timeout" "$pressure" > "$out/input.txt" <<'PY' || { rm -f "$out/input.txt"; exit 2; }
import math, sys, tomllib
def fail(msg):
    sys.exit(f"spheropack_periodic: {msg}")
path, phi, timeout, pressure = sys.argv[1:5]
try:
    scen = tomllib.load(open(path, "rb"))
    dom, rad = scen["domain"], scen["radii"]
    lo, hi = [float(v) for v in dom["min"]], [float(v) for v in dom["max"]]
    if dom["type"] != "periodic" or len(lo) != 3 or len(hi) != 3 or min(b - a for a, b in zip(lo, hi)) <= 0:
        fail(f"{path}: [domain] must be a 3D periodic cell")
    if rad.get("basis", "number") != "number":
        fail(f"{path}: [radii] basis must be \"number\"")
    if rad["type"] == "uniform":
        edges, weights = [float(rad["min"]), float(rad["max"])], [1.0]
    elif rad["type"] == "histogram":
        edges, weights = [float(e) for e in rad["edges"]], [float(w) for w in rad["weights"]]
    else:
        fail(f"{path}: [radii] type {rad['type']!r} is not supported (uniform or histogram only)")
    phi = float(phi) if phi else float(scen.get("reference", {}).get("jammed_solid_fraction", 0.64))
    timeout, pressure = float(timeout), float(pressure)
except (OSError, KeyError, TypeError, ValueError, tomllib.TOMLDecodeError) as e:
    fail(f"{path}: missing key {e}" if isinstance(e, KeyError) else f"{path}: {e}")
if len(edges) != len(weights) + 1 or edges[0] <= 0 or any(b <= a for a, b in zip(edges, edges[1:])) \
        or min(weights) < 0 or sum(weights) <= 0 or not 0 < phi < 1 or not (timeout > 0 and pressure > 1):
    fail(f"{path}: bad [radii] edges/weights, or --phi outside (0, 1), --timeout <= 0, --pressure <= 1")
w = [x / sum(weights) for x in weights]
cum = [sum(w[:i]) for i in range(len(w) + 1)]
r3 = sum(p * (b**4 - a**4) / (4 * (b - a)) for p, a, b in zip(w, edges, edges[1:]))  # E[r^3], uniform in each bin
volume = math.prod(b - a for a, b in zip(lo, hi))
n = round(phi * volume / (4 / 3 * math.pi * r3))
def quantile(q):  # inverse of the piecewise-linear number CDF
    i = max(k for k in range(len(w)) if cum[k] <= q and w[k] > 0)
    return edges[i] + (q - cum[i]) / w[i] * (edges[i + 1] - edges[i])
print(*[b - a for a, b in zip(lo, hi)], *lo, scen.get("seed", 1), timeout, pressure)
print("\n".join(repr(quantile((i + 0.5) / n)) for i in range(n)))
PY

"$build/lsdriver" < "$out/input.txt" > "$out/particles.csv" 2> "$out/peer.log" ||
  fail "the run failed: $(tail -1 "$out/peer.log")"
"$py" - "$out" "$pressure" <<'PY'
import json, sys
out, pressure = sys.argv[1], float(sys.argv[2])
peer = dict(peer="spheropack", route=f"LSPacking<3>, growth rate 0.02, jammed at median reduced pressure {pressure:g}",
            **json.loads(open(f"{out}/peer.log").read().splitlines()[-1]))
json.dump(peer, open(f"{out}/peer.json", "w"), indent=1)
print(json.dumps(peer))
if peer["status"] != "jammed":  # the packing reached is kept: say that it is not jammed yet
    print(f"spheropack_periodic: warning: stopped by {peer['status']} at median reduced pressure "
          f"{peer['median_pressure']:.1e}", file=sys.stderr)
PY
rm -f "$out/input.txt" "$out/peer.log"
