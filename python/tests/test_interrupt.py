"""Ctrl-C during a long study: SIGINT raises KeyboardInterrupt out of the call (the study runs
without the GIL; its progress hook checks for signals between cases). A child interpreter sends
itself SIGINT after a delay and reports how long the study took to stop."""
import re

import pytest

from conftest import SANITIZED, preset, run_python

CHILD = r"""
import os, signal, sys, threading, time
import ftmr
a = ftmr.Airframe.load(sys.argv[1])
sent = []
def interrupt():
    sent.append(time.monotonic())
    os.kill(os.getpid(), signal.SIGINT)
threading.Timer(float(sys.argv[2]), interrupt).start()
t0 = time.monotonic()
try:
    if sys.argv[3] == "envelope":
        ftmr.verify_envelope(a, 4, phi0_range_deg=(-40, 40), theta0_range_deg=(-40, 40), step_deg=1,
                             controller="all", threads=2)
    else:
        ftmr.hover_after_failure(a, max_failures=2)
except KeyboardInterrupt:
    print(f"KeyboardInterrupt {time.monotonic() - sent[0]:.3f} s after SIGINT, {time.monotonic() - t0:.3f} s in")
    sys.exit(0)
print("the study finished before the interrupt")
sys.exit(1)
"""


@pytest.mark.parametrize("study,airframe", [("envelope", "quadrotor_paper"), ("hover", "hexacopter_paper")])
def test_sigint_stops_a_long_study(study, airframe):
    delay = 4.0 if SANITIZED else 1.5  # seconds: well inside the study (81 x 81 x 3 runs; 21 failure sets)
    p = run_python("-c", CHILD, preset(airframe), str(delay), study, timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr[-3000:]
    m = re.search(r"KeyboardInterrupt ([0-9.]+) s after SIGINT", p.stdout)
    assert m, p.stdout
    # One case (an envelope cell of 3 closed-loop runs, or a failure set) is well under 20 s
    # even under the sanitizers; the interrupt must not wait for the whole study.
    assert float(m.group(1)) < 20.0, p.stdout
