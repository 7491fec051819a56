"""The single comparison path and the main job's command line."""

import subprocess
import sys

import numpy as np
import pytest

from compare.errors import compare_peaks
from models.response import ContactEvents, Response


def response(height, deflection, moment):
    t = np.array([0.0, 1.0])
    return Response("m", height, t, np.array([0.0, deflection]), np.array([0.0, moment]), t, t,
                    ContactEvents(0.0, 1.0), deflection, moment)


def test_errors_have_stated_bases():
    deflection, moment = compare_peaks(response(0.2, 0.9, 90.0), response(0.2, 1.0, 120.0))
    assert deflection.method_error == pytest.approx(-0.1)        # (0.9 - 1.0) / 1.0
    assert deflection.engine_excess == pytest.approx(1 / 9)      # (1.0 - 0.9) / 0.9
    assert moment.method_error == pytest.approx(-0.25)
    with pytest.raises(ValueError, match="heights differ"):
        compare_peaks(response(0.2, 1, 1), response(0.25, 1, 1))


def test_main_job_runs_method_and_exudyn():
    done = subprocess.run([sys.executable, "-m", "compare.run", "--set", "test.bump_heights_m=0.2",
                           "--readings", "paper"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    row = [line for line in done.stdout.splitlines() if line.startswith("paper")][0].split()
    method_mm, exudyn_mm = float(row[2]), float(row[3])
    assert method_mm > 0 and exudyn_mm > 0
    assert "exudyn h = 0.2 m" in done.stderr
