"""What the analysis tests share: the package on the path (as deploy/analysis/qs-analysis puts it
there), the entry point run as a user runs it, and a writer of metrics.jsonl lines as protobuf's
JSON printer writes them (learner/service/metrics_log.h)."""
import json
import os
import subprocess
import sys

import pytest

REPO = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", ".."))
ANALYSIS = os.path.join(REPO, "deploy", "analysis")
sys.path.insert(0, ANALYSIS)
QS_ANALYSIS = os.path.join(ANALYSIS, "qs-analysis")


@pytest.fixture
def entry_point():
    """The path of deploy/analysis/qs-analysis."""
    return QS_ANALYSIS


@pytest.fixture
def qs_analysis():
    """Runs deploy/analysis/qs-analysis ARGS with this interpreter; the CompletedProcess."""
    def run(*args, cwd=None):
        return subprocess.run([sys.executable, QS_ANALYSIS, *map(str, args)], capture_output=True, text=True, cwd=cwd)
    return run


def metrics_line(update, env_steps, episodes, mean_return=0.0, success_rate=0.0, mean_final_entropy=0.0, mean_steps=0.0):
    """One qs.TrainingMetrics line: proto field names, 64-bit integers as strings, the episode
    stats nested, the other nested messages present."""
    return json.dumps({
        "run_id": "r", "update": str(update), "policy_version": str(update), "env_steps": str(env_steps),
        "wall_time_s": 1.5 * update, "loss": 0.5, "dropped": {"unparsable": "0", "lost": "2"},
        "episodes": {"episodes": episodes, "mean_return": mean_return, "success_rate": success_rate,
                     "mean_final_entropy": mean_final_entropy, "mean_invalid_actions": 3.0, "mean_steps": mean_steps},
        "actors_alive": 2, "rejected": {"episode_unparsable": "0"},
        "recording": {"enabled": False, "active": False, "chunks": "7", "error": ""}}, separators=(",", ":")) + "\n"


@pytest.fixture
def metrics():
    return metrics_line
