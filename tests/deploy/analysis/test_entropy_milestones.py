"""qs-analysis entropy-milestones on made-up H_mu traces: the median first step below each
threshold, the episodes that got there, the endgame, and the errors."""


def episodes_csv(traces):
    steps = max(len(t) for t in traces)
    lines = ["seed,success," + ",".join(f"h_{t}" for t in range(steps))]
    lines += [f"{i},0," + ",".join(str(h) for h in trace) for i, trace in enumerate(traces, start=1)]
    return "\n".join(lines) + "\n"


def test_medians_of_the_first_steps_below(qs_analysis, tmp_path):
    # Three episodes of 6 steps: below 0.5 at steps 1, 2, 3; below 0.1 at steps 3 and 5, and never.
    (tmp_path / "episodes.csv").write_text(episodes_csv([
        [0.9, 0.4, 0.3, 0.05, 0.05, 0.05],
        [0.9, 0.8, 0.3, 0.2, 0.2, 0.08],
        [0.9, 0.8, 0.7, 0.3, 0.3, 0.3],
    ]))
    done = qs_analysis("entropy-milestones", "--thresholds", "0.1,0.5", f"e={tmp_path}")
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines() == [
        "| evaluation | H_μ < 0.5: median step | H_μ < 0.1: median step | 0.5 → 0.1: median steps |",
        "|---|---:|---:|---:|",
        "| e | 2 (3 of 3) | 4 (2 of 3) | 2.5 (2 of 3) |",
    ]


def test_errors(qs_analysis, tmp_path):
    done = qs_analysis("entropy-milestones", "--thresholds", "0.1,1.5", f"g={tmp_path}")
    assert done.returncode == 2 and "--thresholds 0.1,1.5: give two or more distinct values between 0 and 1" in done.stderr
    done = qs_analysis("entropy-milestones", "--thresholds", "a,b", f"g={tmp_path}")
    assert done.returncode == 2 and "--thresholds a,b: not a list of numbers" in done.stderr
    done = qs_analysis("entropy-milestones", f"g={tmp_path}/none")
    assert done.returncode == 1 and done.stderr == f"entropy-milestones: {tmp_path}/none/episodes.csv does not exist\n"
    assert done.stdout == ""
    (tmp_path / "episodes.csv").write_text("seed,success\n1,0\n")
    done = qs_analysis("entropy-milestones", f"g={tmp_path}")
    assert done.returncode == 1 and done.stderr == f"entropy-milestones: {tmp_path}/episodes.csv: no column h_0\n"
