"""qs-analysis failure-table on made-up records: failed episodes counted by category (an episode
may be in several), gzipped records read, and the errors."""
import gzip

EPISODES = "seed,success,success_step\n1,1,200\n2,0,-1\n3,0,-1\n4,0,-1\n"
BEHAVIOUR = ("seed,steps,stuck,oscillating,rooms_unexplored\n1,200,0,0,0\n2,512,1,0,2\n3,512,0,1,1\n"
             "4,512,0,0,0\n")


def test_failures_by_category(qs_analysis, tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    a.mkdir(), b.mkdir()
    (a / "episodes.csv").write_text(EPISODES)
    (a / "behaviour.csv").write_text(BEHAVIOUR)
    with gzip.open(b / "episodes.csv.gz", "wt") as f:
        f.write("seed,success\n1,1\n")
    (b / "behaviour.csv").write_text("seed,stuck,oscillating,rooms_unexplored\n1,0,0,0\n")
    done = qs_analysis("failure-table", f"multi-room | greedy={a}", f"x | all succeeded={b}")
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines() == [
        "| scenario | policy, mode | failed of N | stuck | oscillating | room unexplored | none of these |",
        "|---|---|---:|---:|---:|---:|---:|",
        "| multi-room | greedy | 3 of 4 | 1 | 1 | 2 | 1 |",
        "| x | all succeeded | 0 of 1 | — | — | — | — |",
    ]


def test_errors(qs_analysis, tmp_path):
    done = qs_analysis("failure-table")
    assert done.returncode == 2 and done.stderr.startswith("usage: qs-analysis failure-table")
    done = qs_analysis("failure-table", str(tmp_path))
    assert done.returncode == 2 and "each evaluation is LABEL=EVAL_DIR" in done.stderr
    done = qs_analysis("failure-table", f"x={tmp_path}")
    assert done.returncode == 1 and done.stderr == f"failure-table: {tmp_path}/episodes.csv does not exist\n"
    (tmp_path / "episodes.csv").write_text(EPISODES)
    (tmp_path / "behaviour.csv").write_text(BEHAVIOUR.replace("4,512,0,0,0\n", ""))
    done = qs_analysis("failure-table", f"x={tmp_path}")
    assert done.returncode == 1
    assert done.stderr == f"failure-table: {tmp_path}/behaviour.csv has no row for seed 4 of episodes.csv\n"
    assert done.stdout == ""
