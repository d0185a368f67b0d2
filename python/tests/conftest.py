"""Shared helpers of the ftmr Python tests (run by ctest as python_pytest, docs/python.md).

Environment (set by python/CMakeLists.txt): PYTHONPATH=<build>/python (the module),
FTMR_APPS_DIR=<build>/apps (the CLIs the results are compared with), FTMR_SOURCE_DIR (the
repository), FTMR_SANITIZED=1 in the ASan tree (LD_PRELOAD of the ASan runtime for this
interpreter, which the CLIs - linked with their own runtime - must not inherit).
"""
import os
import subprocess
import sys

import pytest

SOURCE_DIR = os.environ.get("FTMR_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
APPS_DIR = os.environ.get("FTMR_APPS_DIR", os.path.join(SOURCE_DIR, "build", "apps"))
DATA = os.path.join(SOURCE_DIR, "data")
SANITIZED = os.environ.get("FTMR_SANITIZED") == "1"


def preset(name):
    return os.path.join(DATA, "airframes", name + ".toml")


def cli_env():
    env = dict(os.environ)
    env.pop("LD_PRELOAD", None)  # the CLIs carry their own sanitizer runtime
    return env


def run_cli(prog, *args, expect=0):
    """stdout of a CLI of the build tree; fails the test unless it exits with `expect`."""
    exe = os.path.join(APPS_DIR, prog)
    if not os.path.exists(exe):
        pytest.fail(f"{exe}: not built (build the target ftmr_apps with the module)")
    p = subprocess.run([exe, *args], capture_output=True, text=True, env=cli_env(), cwd=SOURCE_DIR, timeout=900)
    assert p.returncode == expect, f"{prog} {' '.join(args)}: exit {p.returncode}\n{p.stderr[-3000:]}"
    return p.stdout


def run_python(*args, timeout=900, **kw):
    """A child /usr/bin/python3 (this interpreter) with this environment (LD_PRELOAD kept)."""
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, cwd=SOURCE_DIR,
                          timeout=timeout, **kw)


_WALL_CLOCK = __import__("re").compile(r'"time_ms": [-0-9.e+]+')


def same_output(python_json, cli_json):
    """The module's JSON equals the CLI's byte for byte, except the solvers' wall-clock
    "time_ms" figures (hover_after_failure_io.hpp, failed_quad_study_io.hpp): measured per run."""
    assert _WALL_CLOCK.sub('"time_ms": T', python_json) == _WALL_CLOCK.sub('"time_ms": T', cli_json)
    return True
