"""Tiled packings: the Dask engine on a real LocalCluster (worker processes), the local
engine, the Parquet dataset, resumption, and the seams."""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import grainpack
from grainpack import tiles

pytest.importorskip("dask.distributed")
pd = pytest.importorskip("pandas")
pytest.importorskip("pyarrow")


def tiled_box(width, tiles_per_axis, *, seed=1, dim=2, variant="AFMesh", rmin=0.2, rmax=0.4):
    sc = {
        "name": "tiled",
        "dimension": dim,
        "seed": seed,
        "domain": {"type": "box", "min": [0.0] * dim, "max": [width] * dim},
        "radii": {"type": "uniform", "min": rmin, "max": rmax},
        "method": {"algorithm": "advancing-front"},
        "parallel": {"tiles": [tiles_per_axis] * dim},
        "output": {"formats": ["parquet", "json"]},
    }
    if dim == 2:
        sc["method"]["variant"] = variant
    return sc


def digests(out):
    ds = os.path.join(out, "particles.parquet")
    return {f: hashlib.sha256(open(os.path.join(ds, f), "rb").read()).hexdigest() for f in sorted(os.listdir(ds))}


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The 2D case packed by the local engine on one thread."""
    out = str(tmp_path_factory.mktemp("local1"))
    run = tiles.pack_tiles(tiled_box(40.0, 4), out, workers=1)
    return run, digests(out)


@pytest.mark.parametrize("workers", [1, 2, 4])
def test_dask_workers_give_the_same_bytes(tmp_path, reference, workers):
    from dask.distributed import Client, LocalCluster

    ref, ref_digests = reference
    seen = []
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            run = grainpack.pack(
                tiled_box(40.0, 4), client=client, out=str(tmp_path), progress=lambda *a: seen.append(a)
            )
    # one report per tile as it finishes, then the end
    assert seen == [(k, 16, "tiles") for k in range(1, 17)] + [(16, 16, "done")]
    assert isinstance(run, tiles.TiledRun)
    assert digests(str(tmp_path)) == ref_digests
    assert len(ref_digests) == 16
    assert run.metrics["n"] == ref.metrics["n"] and run.metrics["density"] == ref.metrics["density"]
    assert run.metrics["tiles"]["engine"] == "dask" and run.metrics["tiles"]["count"] == 16
    assert run.metrics["tiles"]["workers"] == workers


def test_the_dataset_reads_in_pandas_pyarrow_and_dask(reference):
    import dask.dataframe as dd
    import pyarrow.dataset as pads

    run, _ = reference
    df = run.to_pandas()
    assert list(df.columns) == ["x", "y", "r", "tile"] and len(df) == run.metrics["n"]
    assert sorted(df["tile"].unique()) == list(range(16))
    assert pads.dataset(run.dataset).count_rows() == len(df)
    ddf = dd.read_parquet(run.dataset)
    assert int(ddf["r"].count().compute()) == len(df)
    # every centre in its tile's region, nothing outside the box, no overlap anywhere
    x, y, r = df["x"].to_numpy(), df["y"].to_numpy(), df["r"].to_numpy()
    # every centre in its tile's region, or backfilled at most 2 largest radii into an
    # earlier neighbour's
    t = df["tile"].to_numpy()
    ti, tj = t % 4, t // 4
    assert ((x >= ti * 10.0 - 0.8) & (x <= (ti + 1) * 10.0 + 0.8) & (y >= tj * 10.0 - 0.8) & (y <= (tj + 1) * 10.0 + 0.8)).all()
    assert (x - r >= -1e-9).all() and (x + r <= 40 + 1e-9).all() and (y - r >= -1e-9).all() and (y + r <= 40 + 1e-9).all()
    from scipy.spatial import cKDTree

    pairs = cKDTree(np.c_[x, y]).query_pairs(0.8, output_type="ndarray")
    d = np.hypot(x[pairs[:, 0]] - x[pairs[:, 1]], y[pairs[:, 0]] - y[pairs[:, 1]])
    assert (d >= r[pairs[:, 0]] + r[pairs[:, 1]] - 1e-9 * 0.2).all()


def test_merged_metrics_match_the_particles(reference):
    run, _ = reference
    df = run.to_pandas()
    m = run.metrics
    assert m["n"] == len(df)
    assert m["density"] == pytest.approx(np.pi * (df["r"] ** 2).sum() / 1600.0, rel=1e-12)
    assert m["overlap"]["count"] == 0 and m["psd"]["chi2_over_noise"] < 3.0
    assert m["tiles"]["phases"] == 4 and sum(m["tiles"]["particles"]) == m["n"]


def test_a_rerun_resumes_from_the_finished_tiles(tmp_path, reference):
    _, ref_digests = reference
    out = str(tmp_path)
    tiles.pack_tiles(tiled_box(40.0, 4), out, workers=2)
    # lose a tile (as if the run had stopped before it), keep the others: the rerun
    # packs only that one and ends with the same bytes
    os.remove(os.path.join(out, "particles.parquet", "part-000015.parquet"))
    keep = os.path.getmtime(os.path.join(out, "particles.parquet", "part-000000.parquet"))
    tiles.pack_tiles(tiled_box(40.0, 4), out, workers=2)
    assert digests(out) == ref_digests
    assert os.path.getmtime(os.path.join(out, "particles.parquet", "part-000000.parquet")) == keep
    # another seed into the same folder packs everything again
    tiles.pack_tiles(tiled_box(40.0, 4, seed=2), out, workers=2)
    assert digests(out) != ref_digests


def test_the_command_line_runs_the_dask_engine(tmp_path, reference):
    _, ref_digests = reference
    sc = tmp_path / "tiled.toml"
    sc.write_text(
        """name = "tiled"
dimension = 2
seed = 1
[domain]
type = "box"
min = [0.0, 0.0]
max = [40.0, 40.0]
[radii]
type = "uniform"
min = 0.2
max = 0.4
[method]
algorithm = "advancing-front"
variant = "AFMesh"
[parallel]
tiles = [4, 4]
engine = "dask"
workers = 2
[output]
formats = ["parquet", "json"]
"""
    )
    out = tmp_path / "out"
    binary = os.environ.get("GRAINPACK_BIN")
    cmd = [binary, "run", str(sc), "--out", str(out), "-q"] if binary else [sys.executable, "-m", "grainpack.tiles", str(sc), "--out", str(out)]
    env = dict(os.environ, GRAINPACK_PYTHON=sys.executable)
    subprocess.run(cmd, check=True, env=env, timeout=300)
    assert digests(str(out)) == ref_digests
    assert json.load(open(out / "metrics.json"))["tiles"]["engine"] == "dask"


def test_bad_parallel_tables_are_refused_before_packing(tmp_path):
    sc = tiled_box(20.0, 2)
    sc["parallel"]["tiles"] = [2, 0]
    with pytest.raises(grainpack.ScenarioError, match="parallel.tiles"):
        tiles.pack_tiles(sc, str(tmp_path))
    sc = tiled_box(20.0, 4)  # tiles 5 wide: under 16 largest radii
    with pytest.raises(grainpack.ScenarioError, match="too narrow"):
        tiles.pack_tiles(sc, str(tmp_path))
    sc = tiled_box(20.0, 2)
    sc["method"] = {"algorithm": "xprotosphere"}
    with pytest.raises(grainpack.ScenarioError, match="parallel"):
        tiles.pack_tiles(sc, str(tmp_path))
    assert not os.path.exists(os.path.join(str(tmp_path), "particles.parquet"))


def seam_and_interior_density(df, width, n_tiles, band, samples=400_000, seed=0):
    """Solid fraction (the share of random points that a disk covers) within `band` of a
    seam and farther than `band` from every seam, both away from the walls by `band`."""
    from scipy.spatial import cKDTree

    x, y, r = df["x"].to_numpy(), df["y"].to_numpy(), df["r"].to_numpy()
    tree = cKDTree(np.c_[x, y])
    p = band + (width - 2 * band) * np.random.default_rng(seed).random((samples, 2))
    d, i = tree.query(p, k=4)
    covered = (d < r[i]).any(axis=1)
    seams = np.arange(1, n_tiles) * width / n_tiles
    near = (np.abs(p[:, :1] - seams).min(axis=1) < band) | (np.abs(p[:, 1:] - seams).min(axis=1) < band)
    return covered[near].mean(), covered[~near].mean()


def test_seams_are_as_dense_as_the_tiles_interiors(tmp_path):
    """At least 10^5 disks in 4 x 4 tiles: the band of four largest diameters around each
    seam (two on each side) is within 0.005 of the tiles' interiors."""
    run = tiles.pack_tiles(tiled_box(190.0, 4), str(tmp_path), workers=2)
    assert run.metrics["n"] >= 100_000
    df = run.to_pandas()
    seam, interior = seam_and_interior_density(df, 190.0, 4, band=2 * 0.8)
    print(f"seam band {seam:.4f}, interiors {interior:.4f}")
    assert abs(seam - interior) <= 0.005, (seam, interior)


def test_a_3d_tiled_packing(tmp_path):
    run = tiles.pack_tiles(tiled_box(0.6, 2, dim=3, rmin=0.012, rmax=0.018), str(tmp_path), workers=2)
    df = run.to_pandas()
    assert list(df.columns) == ["x", "y", "z", "r", "tile"] and run.metrics["n"] == len(df) > 500
    from scipy.spatial import cKDTree

    c, r = df[["x", "y", "z"]].to_numpy(), df["r"].to_numpy()
    pairs = cKDTree(c).query_pairs(0.036, output_type="ndarray")
    d = np.linalg.norm(c[pairs[:, 0]] - c[pairs[:, 1]], axis=1)
    assert (d >= r[pairs[:, 0]] + r[pairs[:, 1]] - 1e-9 * 0.012).all()
    assert ((c - r[:, None] >= -1e-9) & (c + r[:, None] <= 0.6 + 1e-9)).all()
    assert run.metrics["density"] > 0.5
