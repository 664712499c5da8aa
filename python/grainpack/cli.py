"""The ``grainpack`` command, installed with the Python package.

The same commands, options and exit codes as the Rust ``grainpack`` binary, run through
the library (:func:`grainpack.pack`, :meth:`Packing.write`, :func:`grainpack.report`)::

    grainpack run SCENARIO.toml --out DIR [--set KEY=VALUE ...] [--quiet] [--max-particles N]
    grainpack run --out DIR                 # the built-in default scenario
    grainpack report DIR [--out PICS]       # pictures of a finished run
    grainpack default-scenario              # print the built-in default

Exit codes: 0 success, 1 failure while running, 2 bad input (nothing was packed), 130
interrupted (partial results written, ``metrics.json`` has ``"partial": true``).
SIGINT, SIGTERM and SIGHUP stop the packer at a consistent state; a second signal more
than two seconds after the first ends the process at once. The scenario format is
described in ``docs/scenarios.md``.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
import threading
import time
from pathlib import Path
from typing import Any, List, NoReturn, Optional, Sequence

from . import _progress
from ._grainpack import DEFAULT_SCENARIO, GrainpackError, PackingInterrupted, ScenarioError, __version__

__all__ = ["main", "run"]

#: Exit codes.
_OK, _FAILED, _BAD_INPUT, _INTERRUPTED = 0, 1, 2, 130

#: A second signal this soon (seconds) after the first is taken for the same request: one
#: Ctrl-C or ``timeout`` often reaches the process twice (directly and through its group).
_SECOND_SIGNAL_GRACE = 2.0

_SIGNALS = [getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, name)]


def _count(text: str) -> int:
    """An argparse type: a whole number >= 0."""
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, found {text!r}") from None
    if n < 0:
        raise argparse.ArgumentTypeError(f"expected a number >= 0, found {n}")
    return n


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="grainpack",
        description="Dense random disk and sphere packings for DEM, from a scenario file.",
        epilog="The scenario format: docs/scenarios.md. Exit codes: 0 success, 1 failure while running, "
        "2 bad input, 130 interrupted (partial results written).",
    )
    parser.add_argument("-V", "--version", action="version", version=f"grainpack {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    run = commands.add_parser(
        "run", help="pack a scenario and write particles.csv, metrics.json and the requested formats"
    )
    run.add_argument("scenario", nargs="?", help="scenario file (TOML); without it, the built-in default runs")
    run.add_argument("-o", "--out", default="out", help="output folder (default: out)")
    run.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a scenario key: --set method.variant=AF16, --set seed=7, "
        "--set 'output.formats=[\"csv\",\"vtk\"]' (value read as TOML, else as a string)",
    )
    run.add_argument("-q", "--quiet", action="store_true", help="no progress bar or summary")
    run.add_argument(
        "--max-particles",
        type=_count,
        metavar="N",
        help="refuse (exit code 2) a scenario expected to pack more than N particles",
    )
    report = commands.add_parser(
        "report",
        help="pictures of a finished run: packing.png (2D) or slice.png (3D), psd.png and rose.png",
    )
    report.add_argument("dir", help="the run's output folder (with particles.csv and metrics.json)")
    report.add_argument("-o", "--out", help="where to write the pictures (default: DIR)")
    report.add_argument("-q", "--quiet", action="store_true", help="do not list the files written")
    commands.add_parser("default-scenario", help="print the built-in default scenario")
    return parser


class _StopOnSignal:
    """While packing, SIGINT / SIGTERM / SIGHUP stop the packer (the handler raises
    KeyboardInterrupt, which :func:`grainpack.pack` turns into
    :class:`PackingInterrupted`); outside, a first signal is noted and the run goes on.
    A second signal later than the grace ends the process with code 130. Python's
    handlers are put back on exit. Only the main thread can install handlers: elsewhere
    this does nothing."""

    def __init__(self) -> None:
        self.armed = False
        self._first: Optional[float] = None
        self._saved: List[Any] = []

    def _handle(self, signum: int, frame: Any) -> None:
        now = time.monotonic()
        if self._first is None:
            self._first = now
            if self.armed:
                self.armed = False
                raise KeyboardInterrupt
            return
        if now - self._first >= _SECOND_SIGNAL_GRACE:
            os._exit(_INTERRUPTED)

    def __enter__(self) -> "_StopOnSignal":
        if threading.current_thread() is threading.main_thread():
            self._saved = [(s, signal.getsignal(s)) for s in _SIGNALS]
            for s in _SIGNALS:
                signal.signal(s, self._handle)
        return self

    def __exit__(self, *exc: Any) -> None:
        for s, handler in self._saved:
            signal.signal(s, handler if handler is not None else signal.SIG_DFL)


def _say(text: str) -> None:
    print(text, file=sys.stderr, flush=True)


def _summary(packing: Any, written: Sequence[Path]) -> None:
    m = packing.metrics
    total = m.get("time_s", {}).get("total", float("nan"))
    partial = " (interrupted: partial)" if packing.partial else ""
    _say(
        f"{packing.name}: {m['n']} particles, density {m['density']:.4f}, "
        f"coordination {m['coordination']:.3f}, {total:.2f} s{partial}"
    )
    for path in written:
        _say(f"  wrote {path}")


def _run_command(args: argparse.Namespace) -> int:
    from . import pack

    show_bar = not args.quiet and sys.stderr.isatty() and _progress.tqdm_class() is not None
    with _StopOnSignal() as stop:
        try:
            with _progress.reporter(show_bar, leave=False) as bar:
                stop.armed = True
                try:
                    packing = pack(args.scenario, overrides=args.set, max_particles=args.max_particles, progress=bar)
                finally:
                    stop.armed = False
        except PackingInterrupted as err:
            if err.packing is None:
                raise
            packing = err.packing
        written = packing.write(args.out)
    if not args.quiet:
        _summary(packing, written)
    return _INTERRUPTED if packing.partial else _OK


def _report_command(args: argparse.Namespace) -> int:
    from . import report

    written = report(args.dir, args.out)
    if not args.quiet:
        for path in written:
            _say(f"  wrote {path}")
    return _OK


def _exit_code(code: Any) -> int:
    """The status a ``SystemExit(code)`` of argparse stands for."""
    if code is None:
        return _OK
    return code if isinstance(code, int) else _BAD_INPUT


def run(argv: Optional[Sequence[str]] = None) -> int:
    """Run the command line with `argv` (default ``sys.argv[1:]``) and return its exit code.

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments after the program name, as ``["run", "box.toml", "--out", "out"]``.

    Returns
    -------
    int
        0 success, 1 failure while running, 2 bad input (nothing was packed; also a
        command line that does not parse), 130 interrupted (partial results written).
        Messages go to ``sys.stderr``, ``default-scenario`` to ``sys.stdout``.

    Examples
    --------
    >>> from grainpack import cli
    >>> cli.run(["--version"])  # doctest: +ELLIPSIS
    grainpack ...
    0
    """
    try:
        args = _parser().parse_args(list(sys.argv[1:] if argv is None else argv))
    except SystemExit as done:  # --help, --version, or a usage error (already printed)
        return _exit_code(done.code)
    try:
        if args.command == "default-scenario":
            sys.stdout.write(DEFAULT_SCENARIO)
            sys.stdout.flush()
            return _OK
        if args.command == "report":
            return _report_command(args)
        return _run_command(args)
    except PackingInterrupted as err:  # stopped before there was anything to write
        _say(f"grainpack: {err}")
        return _INTERRUPTED
    except GrainpackError as err:
        _say(f"grainpack: error: {err}")
        return _BAD_INPUT if isinstance(err, ScenarioError) else _FAILED
    except KeyboardInterrupt:
        _say("grainpack: interrupted")
        return _INTERRUPTED


def main() -> NoReturn:
    """Entry point of the ``grainpack`` console script: run and exit with its code."""
    sys.exit(run())


if __name__ == "__main__":
    main()
