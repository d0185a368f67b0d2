"""examples/ run as a researcher would run them, on small grids; their printed figures checked
against the same study called here."""
import os
import re

import numpy as np
import pytest

import ftmr
from conftest import SOURCE_DIR, preset, run_python

EXAMPLES = os.path.join(SOURCE_DIR, "examples")


def run_example(name, *args):
    p = run_python(os.path.join(EXAMPLES, name), *args, env=dict(os.environ, MPLBACKEND="Agg"))
    assert p.returncode == 0, p.stdout + p.stderr[-3000:]
    return p.stdout


def test_which_pairs():
    out = run_example("which_pairs.py", preset("hexacopter_paper"), "--max-failures", "1")
    rows = re.findall(r"^(\d[\d,]*)\s+(controllable|still|spinning|none)\s", out, re.M)
    r = ftmr.hover_after_failure(ftmr.preset("hexacopter_paper"))
    assert [(k, v) for k, v in rows] == [(",".join(map(str, f)), v) for f, v in r.verdicts.items()]


def test_envelope_heatmap(tmp_path):
    png = tmp_path / "env.png"
    out = run_example("envelope_heatmap.py", "--step", "20", "--controller", "PD", "--out", str(png))
    with open(png, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    share = float(re.search(r"PD: recovered ([0-9.]+) of 25 cells", out).group(1))
    r = ftmr.verify_envelope(ftmr.preset("quadrotor_paper"), 4, step_deg=20, controller="PD")
    assert share == pytest.approx(float(np.mean(r.grid("simulated_recovered", "PD"))), abs=5e-5)  # printed with 4 decimals


def test_imported_vehicle():
    out = run_example("imported_vehicle.py", "--failed", "1")
    verdicts = re.findall(r"^(x500_px4|x500_gz): rotor 1 lost: (\w+),", out, re.M)
    assert [v[0] for v in verdicts] == ["x500_px4", "x500_gz"]
    gz = ftmr.hover_after_failure(ftmr.preset("x500_gz"), failed=[1])
    assert verdicts[1][1] == gz.cases[0].verdict  # x500_gz.toml is the same import (test_import)
