"""The scenarios of open issues (``../shared/scenarios/next/``: periodic cells, volumes,
the 3D advancing front, targets, tiles) are refused cleanly until their capability lands.

``grainpack run`` on each file must either run it (exit 0, ``particles.csv`` written; or
still packing when the short time limit ends) or refuse it as bad input: exit code 2,
nothing written, one line per problem in the ``FILE: KEY: MESSAGE`` form naming the
scenario file and a key, no line twice, and no panic or backtrace.

When a capability lands, its scenarios move up from ``next/`` into ``../shared/scenarios``
and so into the as-written tests (test_advancing_front.py, test_xprotosphere.py,
test_complex_domains.py), which check their figures; this test then no longer sees them.
"""
import subprocess

import pytest

from conftest import SHARED

#: Tiled scenarios (``[parallel]``) have landed: tests/acceptance/test_tiles.py runs them
#: (their full size is a benchmark, scripts/bench.sh), so they are not started here.
NEXT = sorted(s for s in (SHARED / "scenarios" / "next").glob("*.toml") if "[parallel]" not in s.read_text())
#: Seconds a run of a next/ scenario may take before it counts as accepted and is stopped
#: (a refusal comes at once: the scenario is checked before any packing).
START_TIMEOUT_S = 30
#: What a crash, rather than a refusal, prints.
CRASH_MARKS = ("panicked", "RUST_BACKTRACE", "Traceback", "stack backtrace")
#: The prefix of the first line of grainpack's error report.
ERROR_PREFIX = "grainpack: error: "


def problems(stderr: str) -> list[str]:
    lines = [ln for ln in stderr.splitlines() if ln.strip()]
    if lines and lines[0].startswith(ERROR_PREFIX):
        lines[0] = lines[0][len(ERROR_PREFIX):]
    return lines


@pytest.mark.parametrize("scenario", NEXT or [None], ids=[s.stem for s in NEXT] or ["(no next/)"])
def test_next_scenario_runs_or_is_refused_cleanly(binary, shared, tmp_path, scenario):
    if scenario is None:
        pytest.skip("../shared/scenarios/next holds no scenario")
    out = tmp_path / "out"
    cmd = [str(binary), "run", str(scenario), "--out", str(out), "--quiet"]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=START_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        return  # accepted and packing: its capability has landed; move it out of next/
    for mark in CRASH_MARKS:
        assert mark not in p.stderr, f"{scenario.name} crashed instead of refusing:\n{p.stderr}"
    if p.returncode == 0:
        assert (out / "particles.csv").is_file()
        return
    assert p.returncode == 2, f"{scenario.name}: exit {p.returncode}, expected 0 or 2:\n{p.stderr}"
    assert not (out / "particles.csv").exists(), "a refused scenario packs nothing"
    lines = problems(p.stderr)
    assert lines, f"{scenario.name} was refused without a message"
    assert len(lines) == len(set(lines)), f"a problem is reported twice:\n{p.stderr}"
    for line in lines:
        assert line.startswith(f"{scenario}: "), f"the message does not name the file: {line!r}"
        key, sep, message = line[len(f"{scenario}: "):].partition(": ")
        assert sep and key.strip() and message.strip(), f"not FILE: KEY: MESSAGE: {line!r}"
        assert " " not in key or key.startswith(("line ", "override ")), f"not a key: {key!r}"
