"""qs-analysis models-table on a made-up models folder: the rows in order (scenario, then the
policies before the baselines, then the method), the thesis's RL row above each scenario's rows,
the README around the table kept, and the errors."""
import json

import pytest


def summary(method, scenario, mid, end, steps, residual, invalid):
    stat = lambda mean, std, n: {"mean": mean, "std": std, "n": n}  # noqa: E731
    return {"method": method, "scenario": scenario, "episodes": 200, "success_rate_mid": mid, "success_rate_end": end,
            "steps_to_success": stat(*steps), "residual_entropy": stat(*residual), "invalid_actions": stat(*invalid)}


@pytest.fixture
def models(tmp_path):
    m = tmp_path / "models"
    evaluations = {
        ("pol", "rl-sampled-multi-room"): summary("rl-sampled", "multi-room", 0.75, 1.0, (234.6, 47.6, 200),
                                                  (0.0102, 0.007, 200), (2.4, 10.3, 200)),
        ("pol", "rl-argmax-multi-room"): summary("rl-argmax", "multi-room", 0.005, 0.005, (216.0, 0.0, 1),
                                                 (0.61, 0.21, 200), (400.7, 119.5, 200)),
        ("baselines", "greedy-multi-room"): summary("greedy", "multi-room", 0.095, 0.56, (355.1, 92.6, 112),
                                                    (0.1027, 0.1305, 200), (0, 0, 200)),
        ("baselines", "random-single-room"): summary("random", "single-room", 0.0, 0.0, (None, None, 0),
                                                     (0.6661, 0.1776, 200), (57.6, 21.8, 200)),
        ("pol", "rl-sampled-gridworld"): summary("rl-sampled", "gridworld", 0.5, 0.5, (10.0, 1.0, 100),
                                                 (0.1, 0.1, 200), (0, 0, 200)),
    }
    for (policy, name), s in evaluations.items():
        d = m / policy / "eval" / name
        d.mkdir(parents=True)
        (d / "summary.json").write_text(json.dumps(s))
    (m / "README.md").write_text("# Trained policies\n\nintro\n<!-- table -->\nold table\n<!-- /table -->\n\nafter\n")
    return m


EXPECTED = """# Trained policies

intro
<!-- table -->
| scenario | policy | method | episodes | success t=256 | success t=512 | steps to success | residual entropy | invalid actions |
|---|---|---|---:|---:|---:|---:|---:|---:|
| single-room | *thesis* | *RL, 10 M steps* | 200 | 0.98 | 1.00 | 180.4 ± 26.1 | 0.0008 ± 0.0024 | — |
| single-room | baselines | random | 200 | 0.00 | 0.00 | — | 0.6661 ± 0.1776 | 57.6 ± 21.8 |
| multi-room | *thesis* | *RL, 10 M steps* | 200 | 0.61 | 0.97 | 246.9 ± 48.8 | 0.0192 ± 0.0635 | — |
| multi-room | pol | rl-argmax | 200 | 0.01 | 0.01 | 216.0 (1 success) | 0.6100 ± 0.2100 | 400.7 ± 119.5 |
| multi-room | pol | rl-sampled | 200 | 0.75 | 1.00 | 234.6 ± 47.6 | 0.0102 ± 0.0070 | 2.4 ± 10.3 |
| multi-room | baselines | greedy | 200 | 0.10 | 0.56 | 355.1 ± 92.6 | 0.1027 ± 0.1305 | 0.0 ± 0.0 |
| gridworld | pol | rl-sampled | 200 | 0.50 | 0.50 | 10.0 ± 1.0 | 0.1000 ± 0.1000 | 0.0 ± 0.0 |
<!-- /table -->

after
"""


def test_the_table_replaces_the_old_one_and_keeps_the_rest(qs_analysis, models):
    done = qs_analysis("models-table", "--models", models)
    assert done.returncode == 0, done.stderr
    assert done.stdout == f"wrote {models}/README.md: 5 rows\n"
    assert (models / "README.md").read_text() == EXPECTED
    # Run again: the same file (the table between the markers is replaced, not added to).
    qs_analysis("models-table", "--models", models)
    assert (models / "README.md").read_text() == EXPECTED


def test_a_new_out_file_is_the_table_alone(qs_analysis, models, tmp_path):
    out = tmp_path / "table.md"
    assert qs_analysis("models-table", "--models", models, "--out", out).returncode == 0
    text = out.read_text()
    assert text.startswith("<!-- table -->\n| scenario | policy |") and text.endswith("<!-- /table -->\n")


def test_errors(qs_analysis, models, tmp_path):
    done = qs_analysis("models-table", "--models", tmp_path / "nowhere")
    assert done.returncode == 1 and done.stderr == f"models-table: {tmp_path}/nowhere: no */eval/*/summary.json\n"
    bad = models / "pol" / "eval" / "rl-argmax-multi-room" / "summary.json"
    bad.write_text(json.dumps({"method": "rl-argmax"}))
    done = qs_analysis("models-table", "--models", models)
    assert done.returncode == 1 and done.stderr == f'models-table: {bad}: no "scenario"\n'
    bad.write_text('{"method": "rl-argmax",\n')
    done = qs_analysis("models-table", "--models", models)
    assert done.returncode == 1 and done.stderr.startswith(f"models-table: {bad}:2: not JSON")
    assert "old table" in (models / "README.md").read_text()  # nothing written
