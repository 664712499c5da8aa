"""The `progress` argument of grainpack.pack: a callable, or a tqdm bar with progress=True."""

from __future__ import annotations

import sys
import threading

import pytest

import grainpack
from conftest import box_scenario

BIG = box_scenario(width=60.0, height=60.0, rmin=0.06, rmax=0.42)  # ~10k disks


def test_callback_sees_the_packing_advance_and_end():
    calls = []
    p = grainpack.pack(BIG, progress=lambda done, total, phase: calls.append((done, total, phase)))
    assert calls, "the callback was never called"
    assert calls[-1][:3] == (len(p), len(p), "done")
    for done, total, phase in calls:
        assert isinstance(done, int) and isinstance(total, int) and isinstance(phase, str)
        assert 0 <= done <= total
    during = [c for c in calls if c[2] != "done"]
    assert during and {c[2] for c in during} <= {"generation"}
    dones = [c[0] for c in during]
    assert dones == sorted(dones)


def test_callback_works_when_packing_in_a_thread():
    calls, result = [], {}
    worker = threading.Thread(target=lambda: result.update(p=grainpack.pack(BIG, progress=lambda *a: calls.append(a))))
    worker.start()
    worker.join()
    assert calls and calls[-1] == (len(result["p"]), len(result["p"]), "done")


def test_callback_does_not_change_the_packing():
    a = grainpack.pack(box_scenario(), progress=lambda *args: None)
    b = grainpack.pack(box_scenario())
    assert a.centers.tobytes() == b.centers.tobytes() and a.radii.tobytes() == b.radii.tobytes()


def test_xprotosphere_reports_its_phases():
    sc = {
        "dimension": 3,
        "seed": 2,
        "domain": {"type": "box", "min": [0.0, 0.0, 0.0], "max": [3.0, 3.0, 3.0]},
        "radii": {"type": "uniform", "min": 0.2, "max": 0.35},
        "method": {"algorithm": "xprotosphere", "insertions": 3},
    }
    phases = []
    p = grainpack.pack(sc, progress=lambda done, total, phase: phases.append(phase))
    assert phases[-1] == "done" and len(p) > 0
    assert set(phases) - {"done"} <= {"xprotosphere", "inflation"}


class Stop(Exception):
    pass


def test_raising_from_the_callback_stops_the_packer_with_a_partial_result():
    seen = []

    def stop_after_a_while(done, total, phase):
        seen.append(done)
        if done > 500:
            raise Stop("enough")

    huge = box_scenario(width=400.0, height=400.0, rmin=0.06, rmax=0.42)
    with pytest.raises(grainpack.PackingInterrupted) as info:
        grainpack.pack(huge, progress=stop_after_a_while)
    assert isinstance(info.value.__cause__, Stop)
    p = info.value.packing
    assert p.partial and 500 < len(p) < 500_000


def test_a_progress_that_is_not_callable_is_a_type_error():
    with pytest.raises(TypeError, match="progress must be a callable"):
        grainpack.pack(box_scenario(), progress="yes")


def test_progress_true_draws_a_tqdm_bar(capsys):
    pytest.importorskip("tqdm")
    p = grainpack.pack(BIG, progress=True)
    err = capsys.readouterr().err
    assert "generation" in err or "done" in err
    assert f"{len(p)}/{len(p)}" in err


def test_progress_true_without_tqdm_is_a_clear_import_error(monkeypatch):
    # None in sys.modules makes `import tqdm` raise ImportError, as when it is not installed
    monkeypatch.setitem(sys.modules, "tqdm", None)
    monkeypatch.setitem(sys.modules, "tqdm.auto", None)
    with pytest.raises(ImportError, match="pip install tqdm"):
        grainpack.pack(box_scenario(), progress=True)


def test_progress_false_or_none_reports_nothing(capsys):
    grainpack.pack(box_scenario(), progress=False)
    grainpack.pack(box_scenario(), progress=None)
    assert capsys.readouterr().err == ""
