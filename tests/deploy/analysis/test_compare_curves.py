"""qs-analysis compare-curves on made-up curves whose answers are known: the windowed means of a
metrics.jsonl, the training episode length (--lengths), a resumed run's repeated updates, a CSV
curve without episode counts, the plot (with a baseline's levels), and the errors."""
import json
import shutil

import pytest

# Updates of 8192 env steps: 16 episodes (return 1, success 0.5, H 0.1), none, 8 episodes
# (return 4, success 1, H 0.4).
THREE = [(1, 8192, 16, 1.0, 0.5, 0.1), (2, 16384, 0), (3, 24576, 8, 4.0, 1.0, 0.4)]


@pytest.fixture
def run_dir(tmp_path, metrics):
    d = tmp_path / "run"
    d.mkdir()
    (d / "metrics.jsonl").write_text("".join(metrics(*line) for line in THREE))
    return d


def table(done):
    assert done.returncode == 0, done.stderr
    return done.stdout.splitlines()


def test_three_lines_give_the_window_means_and_the_episode_length(qs_analysis, run_dir):
    out = table(qs_analysis("compare-curves", "--lengths", "--window", "20000", "--at", "16384,8192,100K",
                            f"run={run_dir}"))
    assert out[0] == "| env steps | run: return / success / H_mu / episode length |"
    assert out[1] == "|---:|---|"
    # Updates 1 and 3 are within 10,000 steps of 16,384; update 2 ended no episode. The length:
    # the 16,384 steps from update 1's line to update 3's over update 3's 8 episodes (update 1's
    # own steps are unknown: the curve's first line).
    assert out[2] == "| 0.016384 M | 2.5 / 0.75 / 0.250 / 2048.0 |"
    assert out[3] == "| 0.008192 M | 1.0 / 0.50 / 0.100 / - |"
    assert out[4] == "| 0.1 M | - |"
    assert len(out) == 5


def test_without_lengths_the_cells_are_return_success_entropy(qs_analysis, run_dir):
    out = table(qs_analysis("compare-curves", "--window", "20000", "--at", "16384", f"run={run_dir}/metrics.jsonl"))
    assert out[0] == "| env steps | run: return / success / H_mu |"
    assert out[2] == "| 0.016384 M | 2.5 / 0.75 / 0.250 |"


def test_a_resumed_run_keeps_the_last_line_of_each_update(qs_analysis, run_dir, metrics):
    with open(run_dir / "metrics.jsonl", "a") as f:
        f.write(metrics(3, 24576, 8, 10.0, 0.0, 0.2))  # update 3 again, after a resume from update 2
    out = table(qs_analysis("compare-curves", "--window", "2", "--at", "24576", f"run={run_dir}"))
    assert out[2] == "| 0.024576 M | 10.0 / 0.00 / 0.200 |"


def test_a_csv_curve_without_episode_counts(qs_analysis, tmp_path, run_dir):
    csv = tmp_path / "flat.csv"
    csv.write_text("# a curve without counts\nupdate,env_steps,mean_return,success_rate,mean_final_entropy\n"
                   + "".join(f"{u},{8192 * u},2.0,0.25,0.2\n" for u in range(1, 4)))
    out = table(qs_analysis("compare-curves", "--lengths", "--window", "20000", "--at", "16384",
                            f"run={run_dir}", f"flat={csv}"))
    assert out[0] == "| env steps | run: return / success / H_mu / episode length | flat: return / success / H_mu / episode length |"
    assert out[2] == "| 0.016384 M | 2.5 / 0.75 / 0.250 / 2048.0 | 2.0 / 0.25 / 0.200 / - |"


@pytest.mark.skipif(shutil.which("gnuplot") is None, reason="gnuplot is not installed (deploy/setup.sh installs it)")
def test_the_plot_is_drawn(qs_analysis, tmp_path, run_dir):
    png = tmp_path / "curves.png"
    table(qs_analysis("compare-curves", "--lengths", "--window", "20000", "--at", "16384", "--plot", png, f"run={run_dir}"))
    assert png.read_bytes()[1:4] == b"PNG"


@pytest.mark.skipif(shutil.which("gnuplot") is None, reason="gnuplot is not installed (deploy/setup.sh installs it)")
def test_the_plot_with_baseline_levels(qs_analysis, tmp_path, run_dir):
    greedy = tmp_path / "greedy-multi-room"
    greedy.mkdir()
    (greedy / "summary.json").write_text(json.dumps({"budget": 512, "success_rate_end": 0.56,
                                                     "residual_entropy": {"mean": 0.1, "std": 0.13, "n": 200}}))
    png = tmp_path / "curves.png"
    table(qs_analysis("compare-curves", "--window", "20000", "--at", "16384", "--plot", png, "--baseline", greedy,
                      f"run={run_dir}"))
    assert png.read_bytes()[1:4] == b"PNG"


def test_a_baseline_without_a_plot_is_a_usage_error(qs_analysis, run_dir, tmp_path):
    done = qs_analysis("compare-curves", "--baseline", tmp_path, f"run={run_dir}")
    assert done.returncode == 2 and "give --plot OUT.png too" in done.stderr


def test_errors_name_what_is_wrong(qs_analysis, tmp_path, run_dir):
    done = qs_analysis("compare-curves", str(run_dir))
    assert done.returncode == 1 and done.stderr == f"compare-curves: '{run_dir}' is not NAME=CURVE\n"
    done = qs_analysis("compare-curves", f"x={tmp_path}")  # a folder without a metrics.jsonl
    assert done.returncode == 1 and done.stderr == f"compare-curves: {tmp_path}/metrics.jsonl does not exist\n"
    done = qs_analysis("compare-curves", f"x={tmp_path}/none")
    assert done.returncode == 1 and done.stderr == f"compare-curves: {tmp_path}/none does not exist\n"
    old = tmp_path / "old.jsonl"  # the flat format of the writer before protobuf's printer
    old.write_text('{"update": 1, "env_steps": 8192, "episodes": 16, "mean_return": -13.0}\n')
    done = qs_analysis("compare-curves", f"old={old}")
    assert done.returncode == 1
    assert done.stderr.startswith(f'compare-curves: {old}:1: "episodes" is 16, not the EpisodeStats object')
    assert done.stdout == ""  # no half table
    bad = tmp_path / "bad.jsonl"
    bad.write_text((run_dir / "metrics.jsonl").read_text() + '{"update": "4",\n')
    done = qs_analysis("compare-curves", f"bad={bad}")
    assert done.returncode == 1 and done.stderr.startswith(f"compare-curves: {bad}:4: not JSON")
    done = qs_analysis("compare-curves", "--at", "1X", f"run={run_dir}")
    assert done.returncode == 1 and "--at: '1X' is not an env-step count" in done.stderr
    csv = tmp_path / "c.csv"
    csv.write_text("env_steps,mean_return\n1,2\n")
    done = qs_analysis("compare-curves", f"c={csv}")
    assert done.returncode == 1 and done.stderr == f"compare-curves: {csv}: no column success_rate, mean_final_entropy\n"
