"""qs-analysis world-calibration with a stand-in qs-eval that writes the thesis's own figures:
D = 0 over the 15 figures, one figure moved by 2 of the thesis's standard errors gives D = 2 and
is named, evaluations that exist are read and not run again, and the errors."""
import json
import math
import os
import stat
import sys

import pytest

from qs_analysis import records

# A qs-eval that writes a summary.json of the thesis's Table 5.1 row for --policy and --scenario,
# with multi-room greedy's residual entropy moved by SHIFT (in the environment) standard errors.
STAND_IN = """#!{python}
import json, os, sys
sys.path.insert(0, {analysis!r})
from qs_analysis import records
a = sys.argv
method, scenario, out = a[a.index("--policy") + 1], a[a.index("--scenario") + 1], a[a.index("--out") + 1]
t = records.thesis_figures(records.THESIS_RESULTS)[(scenario, method)]
shift = float(os.environ.get("SHIFT", "0")) if (method, scenario) == ("greedy", "multi-room") else 0
successes = round(t["success_t512"] * 200)
s = {{"success_rate_mid": t["success_t256"], "success_rate_end": t["success_t512"], "successes": successes,
     "steps_to_success": {{"mean": t["steps_to_success_mean"], "std": t["steps_to_success_std"], "n": successes}},
     "residual_entropy": {{"mean": t["residual_entropy_mean"] + shift * t["residual_entropy_std"] / 200 ** 0.5,
                          "std": t["residual_entropy_std"], "n": 200}}}}
os.makedirs(os.path.join(out, method + "-" + scenario))
json.dump(s, open(os.path.join(out, method + "-" + scenario, "summary.json"), "w"))
"""


@pytest.fixture
def bin_dir(tmp_path):
    d = tmp_path / "bin"
    d.mkdir()
    analysis = os.path.dirname(os.path.dirname(os.path.abspath(records.__file__)))
    (d / "qs-eval").write_text(STAND_IN.format(python=sys.executable, analysis=analysis))
    (d / "qs-eval").chmod(stat.S_IRWXU)
    return d


def calibrate(qs_analysis, bin_dir, out, *points):
    return qs_analysis("world-calibration", "--episodes", "200", "--bin", bin_dir, "--out", out, *points)


def test_the_thesis_figures_are_at_distance_zero(qs_analysis, bin_dir, tmp_path):
    done = calibrate(qs_analysis, bin_dir, tmp_path / "out", "thesis")
    assert done.returncode == 0, done.stderr
    assert done.stderr.count("world-calibration: thesis: ") == 6  # greedy and random in 3 scenarios
    lines = done.stdout.splitlines()
    assert lines[0].startswith("Calibration: 200 episodes per evaluation, seeds 50001-50200; D = ")
    assert lines[4].startswith("| thesis | 0.0 | 15 | ")
    assert (tmp_path / "out" / "calibration-e200-s50001.md").read_text().startswith(lines[0])
    # Read back, not run again.
    again = calibrate(qs_analysis, bin_dir, tmp_path / "out", "thesis")
    assert again.returncode == 0 and again.stderr == "" and again.stdout == done.stdout


def test_a_figure_moved_by_two_standard_errors(qs_analysis, bin_dir, tmp_path, monkeypatch):
    monkeypatch.setenv("SHIFT", "2")
    done = calibrate(qs_analysis, bin_dir, tmp_path / "out", "moved:scenario.door_width=1.0")
    assert done.returncode == 0, done.stderr
    row = done.stdout.splitlines()[4]
    assert row.startswith("| moved (`scenario.door_width=1.0`) | 2.0 | 15 | multi-room greedy residual 2.0 | ")
    terms = (tmp_path / "out" / "calibration-e200-s50001.md").read_text().splitlines()[-1]
    z = float(terms.split("multi-room greedy residual ")[1].split("(")[1].split(")")[0])
    assert math.isclose(z, 2.0)


def test_errors(qs_analysis, bin_dir, tmp_path):
    done = qs_analysis("world-calibration", "--episodes", "10", "--seed-base", "195", "--bin", bin_dir, "defaults")
    assert done.returncode == 2 and "seeds 1-200 are the evaluation worlds" in done.stderr
    done = qs_analysis("world-calibration", "--bin", bin_dir, "bad:scenario.door_width")
    assert done.returncode == 2 and "'scenario.door_width' is not key=value" in done.stderr
    done = qs_analysis("world-calibration", "--bin", tmp_path / "nowhere", "defaults")
    assert done.returncode == 2 and "no qs-eval there" in done.stderr
    (bin_dir / "qs-eval").write_text("#!/bin/sh\necho 'qs-eval: no such preset' >&2\nexit 1\n")
    done = calibrate(qs_analysis, bin_dir, tmp_path / "out", "defaults")
    assert done.returncode == 1 and "failed: ['qs-eval: no such preset']" in done.stderr
