"""The ``progress`` argument of :func:`grainpack.pack`: a callable, or a tqdm bar."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from typing import Any, Callable, Optional

ProgressCallback = Callable[[int, int, str], Any]

#: The bar's layout: the phase, the fraction done, counts and times (no unit: the
#: counts are particles while packing, thousandths of the final size while inflating).
_BAR_FORMAT = "{desc}: {percentage:3.0f}%|{bar}| {n}/{total} [{elapsed}<{remaining}]"

_NO_TQDM = (
    "progress=True draws a progress bar with tqdm, which is not installed: "
    "`pip install tqdm` (or `pip install grainpack[progress]`), "
    "or pass a callable progress(done, total, phase)"
)


class _Bar:
    """A progress callback drawing a tqdm bar (``tqdm.auto``: a widget in notebooks)."""

    def __init__(self, tqdm: Any, **options: Any) -> None:
        self._bar = tqdm(total=1, bar_format=_BAR_FORMAT, **options)
        self._phase: Optional[str] = None

    def __call__(self, done: int, total: int, phase: str) -> None:
        bar = self._bar
        if phase != self._phase:
            self._phase = phase
            bar.set_description_str(phase, refresh=False)
        bar.total = max(total, done, 1)
        bar.n = done
        bar.refresh()

    def close(self) -> None:
        self._bar.close()


def tqdm_class() -> Optional[Any]:
    """``tqdm.auto.tqdm``, or None when tqdm is not installed."""
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None
    return tqdm


@contextlib.contextmanager
def reporter(progress: Any, **bar_options: Any) -> Iterator[Optional[ProgressCallback]]:
    """The callback for the `progress` argument (None, False, True or a callable),
    closing the bar that ``True`` opens when the packing ends.

    ``True`` raises ImportError when tqdm is not installed (before anything is packed).
    """
    if progress is None or progress is False:
        yield None
        return
    if progress is True:
        tqdm = tqdm_class()
        if tqdm is None:
            raise ImportError(_NO_TQDM)
        bar = _Bar(tqdm, **bar_options)
        try:
            yield bar
        finally:
            bar.close()
        return
    if callable(progress):
        yield progress
        return
    raise TypeError(
        f"progress must be a callable progress(done, total, phase), True or None, not {type(progress).__name__}"
    )
