"""deploy/analysis/qs-analysis: the commands it lists, their help, and how bad input ends."""
import os
import subprocess

import pytest

COMMANDS = ["compare-curves", "ablation-tables", "models-table", "failure-table", "entropy-milestones",
            "flight-profile", "world-calibration", "time-to-result", "seed-test"]


def test_help_lists_every_command(qs_analysis):
    done = qs_analysis("--help")
    assert done.returncode == 0
    for c in COMMANDS:
        assert f"    {c}" in done.stdout, c


@pytest.mark.parametrize("command", COMMANDS)
def test_each_command_has_help(qs_analysis, command):
    done = qs_analysis(command, "--help")
    assert done.returncode == 0
    assert done.stdout.startswith(f"usage: qs-analysis {command} ")


def test_no_command_or_an_unknown_one_is_a_usage_error(qs_analysis):
    assert qs_analysis().returncode == 2
    done = qs_analysis("plot-curves")
    assert done.returncode == 2 and "invalid choice: 'plot-curves'" in done.stderr


def test_runs_from_any_folder_by_its_shebang(tmp_path, entry_point):
    # The entry point finds its package from its own location, not from the current folder.
    assert os.access(entry_point, os.X_OK)
    done = subprocess.run([entry_point, "failure-table", f"x={tmp_path}"], capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 1
    assert done.stderr == f"failure-table: {tmp_path}/episodes.csv does not exist\n"
    assert done.stdout == ""
