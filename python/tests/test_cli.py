"""The command line from Python (grainpack.cli, the `grainpack` console script) and the
Rust `grainpack` binary (GRAINPACK_BIN) agree with grainpack.pack, bit for bit."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import grainpack
from grainpack import cli


def read_particles(path):
    """particles.csv as (centers, radii); Python's float() reads every digit exactly."""
    lines = Path(path).read_text().splitlines()
    assert lines[0] == "x,y,r"
    rows = np.array([[float(v) for v in line.split(",")] for line in lines[1:]], dtype=np.float64)
    return rows[:, :2].copy(), rows[:, 2].copy()


def same_bits(a, b):
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


def without_timings(metrics):
    m = dict(metrics)
    m.pop("time_s", None)
    return m


def test_default_scenario_command(capfd):
    assert cli.run(["default-scenario"]) == 0
    assert capfd.readouterr().out == grainpack.DEFAULT_SCENARIO


def test_run_command_matches_packing_write(box_file, tmp_path, capfd):
    by_cli, by_api = tmp_path / "cli", tmp_path / "api"
    assert cli.run(["run", str(box_file), "--out", str(by_cli), "--quiet"]) == 0
    p = grainpack.pack(box_file)
    p.write(by_api)
    assert (by_cli / "particles.csv").read_bytes() == (by_api / "particles.csv").read_bytes()
    m_cli = json.loads((by_cli / "metrics.json").read_text())
    m_api = json.loads((by_api / "metrics.json").read_text())
    assert without_timings(m_cli) == without_timings(m_api)
    centers, radii = read_particles(by_cli / "particles.csv")
    assert same_bits(centers, p.centers) and same_bits(radii, p.radii)


def test_set_matches_keyword_overrides(box_file, tmp_path):
    out = tmp_path / "out"
    code = cli.run(["run", str(box_file), "--out", str(out), "-q", "--set", "method.variant=AF16", "--set", "seed=4"])
    assert code == 0
    p = grainpack.pack(box_file, method__variant="AF16", seed=4)
    assert p.metrics["variant"] == "AF16"
    centers, radii = read_particles(out / "particles.csv")
    assert same_bits(centers, p.centers) and same_bits(radii, p.radii)


def test_bad_input_exits_with_2_and_names_the_key(tmp_path, capfd):
    bad = tmp_path / "bad.toml"
    bad.write_text('[domain]\ntype = "box"\nmin = [0.0, 0.0]\nmax = [5.0, 5.0]\n[radii]\ntype = "uniform"\nmin = 0.4\nmax = 0.1\n')
    assert cli.run(["run", str(bad), "--out", str(tmp_path / "out"), "-q"]) == 2
    err = capfd.readouterr().err
    assert "bad.toml" in err and "radii." in err
    assert not (tmp_path / "out" / "particles.csv").exists()
    assert cli.run(["no-such-command"]) == 2


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
def test_python_signal_handlers_are_restored_after_the_cli(box_file, tmp_path):
    before = signal.getsignal(signal.SIGINT)
    assert cli.run(["run", str(box_file), "--out", str(tmp_path / "out"), "-q"]) == 0
    assert signal.getsignal(signal.SIGINT) is before
    # and Ctrl-C reaches Python again (not the command line's own handler)
    with pytest.raises(KeyboardInterrupt):
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(2)


def test_python_dash_m(tmp_path):
    res = subprocess.run(
        [sys.executable, "-m", "grainpack", "default-scenario"], capture_output=True, text=True, timeout=60
    )
    assert res.returncode == 0, res.stderr
    assert res.stdout == grainpack.DEFAULT_SCENARIO


def console_script():
    """The `grainpack` script installed next to this interpreter, if any."""
    bindir = Path(sys.executable).parent
    for name in ("grainpack", "grainpack.exe"):
        if (bindir / name).exists():
            return bindir / name
    return None


@pytest.mark.skipif(console_script() is None, reason="no grainpack console script next to sys.executable")
def test_console_script(box_file, tmp_path):
    exe = str(console_script())
    res = subprocess.run([exe, "default-scenario"], capture_output=True, text=True, timeout=60)
    assert res.returncode == 0 and res.stdout == grainpack.DEFAULT_SCENARIO
    out = tmp_path / "out"
    res = subprocess.run([exe, "run", str(box_file), "--out", str(out), "-q"], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    p = grainpack.pack(box_file)
    centers, radii = read_particles(out / "particles.csv")
    assert same_bits(centers, p.centers) and same_bits(radii, p.radii)
    res = subprocess.run([exe, "run", str(tmp_path / "missing.toml"), "-q"], capture_output=True, text=True, timeout=60)
    assert res.returncode == 2 and "missing.toml" in res.stderr


@pytest.mark.skipif(not os.environ.get("GRAINPACK_BIN"), reason="set GRAINPACK_BIN to the Rust grainpack binary")
@pytest.mark.parametrize("variant", ["AFMesh", "AF16"])
def test_rust_binary_matches_python_bit_for_bit(box_file, tmp_path, variant):
    exe = os.environ["GRAINPACK_BIN"]
    out = tmp_path / "rust"
    res = subprocess.run(
        [exe, "run", str(box_file), "--out", str(out), "--quiet", "--set", f"method.variant={variant}"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert res.returncode == 0, res.stderr
    p = grainpack.pack(box_file, method__variant=variant)
    centers, radii = read_particles(out / "particles.csv")
    assert len(radii) == len(p) > 0
    assert same_bits(centers, p.centers)
    assert same_bits(radii, p.radii)
    p.write(tmp_path / "py")
    assert (out / "particles.csv").read_bytes() == (tmp_path / "py" / "particles.csv").read_bytes()
    m = json.loads((out / "metrics.json").read_text())
    assert m["variant"] == variant and m["n"] == len(p)


def test_version_and_help(capsys):
    assert cli.run(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"grainpack {grainpack.__version__}"
    assert cli.run(["--help"]) == 0
    out = capsys.readouterr().out
    assert "run" in out and "report" in out and "default-scenario" in out
    assert cli.run(["run", "--help"]) == 0
    assert "--max-particles" in capsys.readouterr().out


def test_max_particles_refuses_a_large_scenario(box_file, tmp_path, capfd):
    assert cli.run(["run", str(box_file), "--out", str(tmp_path / "out"), "-q", "--max-particles", "10"]) == 2
    assert "10" in capfd.readouterr().err
    assert not (tmp_path / "out").exists()
    assert cli.run(["run", str(box_file), "--out", str(tmp_path / "out"), "-q", "--max-particles", "-1"]) == 2


def test_summary_and_report_commands(box_file, tmp_path, capfd):
    out = tmp_path / "out"
    assert cli.run(["run", str(box_file), "--out", str(out)]) == 0
    err = capfd.readouterr().err
    assert err.startswith("pybox: ") and "particles, density 0." in err
    assert f"wrote {out / 'particles.csv'}" in err and f"wrote {out / 'metrics.json'}" in err
    assert cli.run(["report", str(out), "--out", str(tmp_path / "pics")]) == 0
    assert "packing.png" in capfd.readouterr().err
    assert (tmp_path / "pics" / "psd.png").exists()
    assert cli.run(["report", str(tmp_path / "nothing-here"), "-q"]) == 2


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
@pytest.mark.parametrize("sig", ["SIGINT", "SIGTERM"])
def test_a_signal_writes_the_partial_result_and_exits_130(tmp_path, sig):
    huge = tmp_path / "huge.toml"
    huge.write_text(
        '[domain]\ntype = "box"\nmin = [0.0, 0.0]\nmax = [400.0, 400.0]\n'
        '[radii]\ntype = "uniform"\nmin = 0.06\nmax = 0.42\n'
    )
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-m", "grainpack", "run", str(huge), "--out", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    time.sleep(2.5)  # past the start of the interpreter, well before the ~600k disks are packed
    proc.send_signal(getattr(signal, sig))
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "(interrupted: partial)" in err
    m = json.loads((out / "metrics.json").read_text())
    assert m["partial"] is True and m["n"] > 0
