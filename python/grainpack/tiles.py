"""Tiled packings: one specimen cut into tiles, packed as tasks on Dask or on threads.

A scenario with a ``[parallel]`` table is packed tile by tile: the tiles of one phase
(no two of them touch) run side by side, each given the particles its earlier
neighbours fixed around it, and each is written as it finishes to a partition of the
Parquet dataset ``OUT/particles.parquet/`` (columns ``x``, ``y`` (, ``z``), ``r``,
``tile``). ``OUT/metrics.json`` is merged from the tiles at the end. The result is the
same bytes whatever the engine, the number of workers or their timing; a rerun into the
same folder keeps the tiles already packed for the same scenario (so an interrupted run
resumes).

On a cluster, every worker must see ``OUT`` (a shared file system) and the scenario's
files at the same paths; the scheduler address is ``client`` (a
``dask.distributed.Client``), ``scheduler=`` or ``[parallel] scheduler``.

Run as ``python -m grainpack.tiles SCENARIO --out DIR [--scheduler ADDRESS]
[--workers N] [--set KEY=VALUE ...]`` (what ``grainpack run`` calls for
``engine = "dask"``).
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable, Iterable, Mapping
from typing import Any, Optional, Union

from . import _grainpack, _progress
from ._toml import override_strings

__all__ = ["TiledRun", "pack_tiles", "main"]

#: Worker processes of the LocalCluster started when neither a client nor a scheduler
#: is given and the scenario names no ``workers``.
DEFAULT_LOCAL_WORKERS = 2


class TiledRun:
    """A finished tiled run: its folder, merged metrics and Parquet dataset.

    Attributes
    ----------
    out : str
        The run folder.
    dataset : str
        ``out/particles.parquet``: one Parquet file per tile.
    metrics : dict
        ``metrics.json`` (with its ``tiles`` section).
    """

    def __init__(self, out: str) -> None:
        import json

        self.out = os.fspath(out)
        self.dataset = os.path.join(self.out, "particles.parquet")
        with open(os.path.join(self.out, "metrics.json"), encoding="utf-8") as f:
            self.metrics = json.load(f)

    def __len__(self) -> int:
        return int(self.metrics["n"])

    def __repr__(self) -> str:
        return f"TiledRun({self.out!r}, n={len(self)}, tiles={self.metrics['tiles']['count']})"

    def to_pandas(self) -> Any:
        """The particles as one ``pandas.DataFrame`` (needs the memory for all of them)."""
        import pandas as pd

        return pd.read_parquet(self.dataset)

    def to_dask(self) -> Any:
        """The particles as a ``dask.dataframe.DataFrame``, one partition per tile file."""
        import dask.dataframe as dd

        return dd.read_parquet(self.dataset)


def _plain(scenario: Any) -> Any:
    """A picklable scenario for the workers: a path string, or nested plain dicts."""
    if scenario is None or isinstance(scenario, str):
        return scenario
    if hasattr(scenario, "__fspath__"):
        return os.fspath(scenario)
    if isinstance(scenario, Mapping):
        return {str(k): _plain(v) for k, v in scenario.items()}
    return scenario


def _task(tile: int, scenario: Any, out: str, overrides: list, base_dir: Optional[str]) -> Optional[int]:
    """One tile, on a worker (its earlier neighbours packed); None when interrupted."""
    from grainpack import _grainpack as native

    return native.pack_tile(scenario, out, tile, overrides, base_dir=base_dir)


def pack_tiles(
    scenario: Any,
    out: Union[str, "os.PathLike[str]"],
    /,
    *,
    client: Any = None,
    scheduler: Optional[str] = None,
    workers: Optional[int] = None,
    overrides: Union[Mapping[str, Any], Iterable[str], None] = None,
    base_dir: Union[str, "os.PathLike[str]", None] = None,
    progress: Any = None,
    **settings: Any,
) -> TiledRun:
    """Pack a tiled scenario (one with ``[parallel]``) into folder `out`.

    Parameters
    ----------
    scenario : str, os.PathLike or dict
        The scenario, as for :func:`grainpack.pack`; it must have a ``[parallel]`` table
        (``tiles`` per axis).
    out : str or os.PathLike
        The run folder (created); on a cluster, a path every worker sees.
    client : dask.distributed.Client, optional
        Pack the tiles as tasks of this client.
    scheduler : str, optional
        Without `client`: the address of a Dask scheduler to connect to. Without either,
        ``[parallel] engine`` decides: ``"local"`` packs on threads of this process,
        ``"dask"`` on a ``LocalCluster`` of `workers` processes (default
        :data:`DEFAULT_LOCAL_WORKERS`) or the scenario's ``scheduler``.
    workers : int, optional
        Threads (local) or LocalCluster worker processes; never changes the result.
    progress : callable, bool or None, optional
        On Dask, ``progress(done, total, "tiles")`` is called each time a tile finishes
        (tiles kept from an earlier run count as they are found), then once as
        ``(total, total, "done")``; ``True`` draws a tqdm bar, as for
        :func:`grainpack.pack`. ``python -m grainpack.tiles`` and ``grainpack run``
        show the count on a terminal. The local engine reports nothing here.
    overrides, base_dir, **settings
        As for :func:`grainpack.pack`.

    Returns
    -------
    TiledRun
        The folder, merged metrics and dataset.

    Raises
    ------
    grainpack.ScenarioError
        The scenario is invalid or has no ``[parallel]`` table; nothing was packed.
    """
    if workers is not None and (not isinstance(workers, int) or workers < 1):
        raise ValueError(f"workers must be a positive integer, got {workers!r}")
    strings = override_strings(overrides, settings)
    src = _plain(scenario)
    base = None if base_dir is None else os.fspath(base_dir)
    out = os.path.abspath(os.fspath(out))
    plan = _grainpack.tile_plan(src, strings, base_dir=base)
    address = scheduler or plan["scheduler"]
    if client is None and address is None and plan["engine"] != "dask":
        _grainpack.run_tiles_local(src, out, strings, base_dir=base, workers=workers)
        return TiledRun(out)
    own = []
    try:
        if client is None:
            from dask.distributed import Client, LocalCluster

            if address is None:
                n = workers or plan["workers"] or DEFAULT_LOCAL_WORKERS
                cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None)
                own.append(cluster)
                client = Client(cluster)
            else:
                client = Client(address)
            own.insert(0, client)
        from dask.distributed import as_completed

        # a tile is submitted as soon as its earlier neighbours are packed: no barrier
        # between phases, and no dependency the scheduler would honour by sending a tile
        # to the worker that packed its neighbours (which leaves the others idle); ready
        # tiles go in phase order
        order = [t for phase in plan["phases"] for t in phase]
        rank = {t: i for i, t in enumerate(order)}
        waiting = {t: set(plan["earlier"][t]) for t in order}
        later: dict = {t: [] for t in order}
        for t in order:
            for u in waiting[t]:
                later[u].append(t)
        tile_of: dict = {}

        def submit(ts: list) -> list:
            futures = []
            for t in sorted(ts, key=rank.__getitem__):
                f = client.submit(_task, t, src, out, strings, base, pure=False, priority=-rank[t])
                tile_of[f.key] = t
                futures.append(f)
            return futures

        total = len(order)
        # the reporter first: progress=True without tqdm fails before anything is packed
        with _progress.reporter(progress, unit="tile") as callback:
            pending = as_completed(submit([t for t in order if not waiting[t]]))
            for done, future in enumerate(pending, start=1):
                if future.result() is None:
                    raise KeyboardInterrupt("a tile was interrupted")
                if callback is not None:
                    callback(done, total, "tiles")
                ready = []
                for t in later[tile_of[future.key]]:
                    waiting[t].discard(tile_of[future.key])
                    if not waiting[t]:
                        ready.append(t)
                for f in submit(ready):
                    pending.add(f)
            n_workers = len(client.scheduler_info().get("workers", {})) or None
            _grainpack.merge_tiles(src, out, strings, base_dir=base, workers=n_workers)
            if callback is not None:
                callback(total, total, "done")
    finally:
        for x in own:
            x.close()
    return TiledRun(out)


def _exit_with_parent() -> None:
    """Started by ``grainpack run`` (``GRAINPACK_PARENT_PID`` set): stop when it is gone,
    so that a killed command line leaves no cluster packing behind."""
    parent = os.environ.get("GRAINPACK_PARENT_PID")
    if not parent:
        return
    import threading
    import time

    def watch() -> None:
        while os.getppid() == int(parent):
            time.sleep(0.5)
        os._exit(130)

    threading.Thread(target=watch, daemon=True).start()


def _terminal_progress() -> Optional[Callable[[int, int, str], None]]:
    """A one-line count of the finished tiles on stderr, when stderr is a terminal."""
    if not sys.stderr.isatty():
        return None

    def show(done: int, total: int, phase: str) -> None:
        if phase == "tiles":
            print(f"\rtiles {done}/{total}", end="\n" if done == total else "", file=sys.stderr, flush=True)

    return show


def main(argv: Optional[list] = None) -> int:
    """``python -m grainpack.tiles``: exit code 0, 2 (bad input) or 130 (interrupted)."""
    ap = argparse.ArgumentParser(prog="python -m grainpack.tiles", description="Pack a tiled scenario on Dask.")
    ap.add_argument("scenario")
    ap.add_argument("--out", "-o", default="out")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--scheduler")
    ap.add_argument("--workers", type=int)
    a = ap.parse_args(argv)
    _exit_with_parent()
    try:
        run = pack_tiles(
            a.scenario, a.out, scheduler=a.scheduler, workers=a.workers, overrides=a.set, progress=_terminal_progress()
        )
    except _grainpack.ScenarioError as e:
        print(f"grainpack: error: {e}", file=sys.stderr)
        return 2
    except ImportError as e:
        print(
            f"grainpack: error: {a.scenario}: parallel.engine: engine = \"dask\" needs dask.distributed "
            f"({e}); pip install \"grainpack[dask]\", or use engine = \"local\"",
            file=sys.stderr,
        )
        return 2
    except KeyboardInterrupt:
        print("grainpack: interrupted: the finished tiles are kept; run again to resume", file=sys.stderr)
        return 130
    m = run.metrics
    print(f"{m.get('name')}: {m['n']} particles in {m['tiles']['count']} tiles, density {m['density']:.4f}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
