"""qs-analysis ablation-tables on a made-up study (the full policy, the local-map and the depth
rows, sampled only) with a stand-in qs-eval compare: the tables beside the thesis's, the findings
as the made-up tests say, the rows not trained yet, and the errors of an incomplete study."""
import json
import stat
import sys

import pytest

# qs-eval compare REF OTHER --out OUT: p-values made up from the two folders' rows.
STAND_IN = """#!{python}
import os, sys
ref, other, out = sys.argv[2], sys.argv[3], sys.argv[sys.argv.index("--out") + 1]
p = {{("no-local-map", "no-depth"): "0.001,0.5,0.002,0.9", ("no-local-map", "full"): "1,1,1,0.2"}}
os.makedirs(out)
key = tuple(os.path.basename(d).split("-1M-")[0] for d in (ref, other))
open(os.path.join(out, "tests.csv"), "w").write(
    "scenario,reference,method,success_p,steps_to_success_p,residual_entropy_p,invalid_actions_p\\n"
    "multi-room,a,b," + p[key] + "\\n")
"""


def stat_(mean, std, n):
    return {"mean": mean, "std": std, "n": n}


@pytest.fixture
def study(tmp_path):
    s = tmp_path / "study"
    rows = {"full": (0.5, 0.9, stat_(250.0, 40.0, 180), 4.0), "no-local-map": (0.4, 0.8, stat_(260.0, 50.0, 160), 2.0),
            "no-depth": (0.0, 0.01, stat_(300.0, 0.0, 1), 9.0)}
    for row, (mid, end, steps, invalid) in rows.items():
        d = s / row / "eval" / f"{row}-1M-sampled-multi-room"
        d.mkdir(parents=True)
        (d / "summary.json").write_text(json.dumps({
            "method": f"{row}-1M-sampled", "scenario": "multi-room", "success_rate_mid": mid, "success_rate_end": end,
            "steps_to_success": steps, "residual_entropy": stat_(0.05, 0.01, 200),
            "invalid_actions": stat_(invalid, 1.0, 200)}))
    (s / "compare-sampled").mkdir()
    (s / "compare-sampled" / "tests.csv").write_text(
        "scenario,reference,method,success_p,steps_to_success_p,residual_entropy_p,invalid_actions_p,same_seeds\n"
        "multi-room,full-1M-sampled,no-local-map-1M-sampled,0.04,0.01,0.3,1e-5,1\n"
        "multi-room,full-1M-sampled,no-depth-1M-sampled,1e-9,nan,2e-4,0.5,1\n")
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    (bin_dir / "qs-eval").write_text(STAND_IN.format(python=sys.executable))
    (bin_dir / "qs-eval").chmod(stat.S_IRWXU)
    return s


def tables(qs_analysis, study):
    return qs_analysis("ablation-tables", "--study", study, "--bin", study.parent / "bin")


def test_the_tables_and_findings(qs_analysis, study):
    done = tables(qs_analysis, study)
    assert done.returncode == 0, done.stderr
    assert done.stdout == f"wrote {study}/README.md\n"
    text = (study / "README.md").read_text().splitlines()
    assert "Every row was trained for the same budget (1M env steps)" in text[3]
    assert ("| full policy | sampled | 0.50 / 0.90 | 250.0 ± 40.0 | 0.0500 ± 0.0100 | 4.0 ± 1.0 | "
            "0.61 / 0.97 | 246.9 ± 48.8 | 0.0192 ± 0.0635 | 0.9 ± 9.4 |") in text
    assert ("| depth image removed | sampled | 0.00 / 0.01 | 300.0 (1 success) | 0.0500 ± 0.0100 | 9.0 ± 1.0 | "
            "0.04 / 0.16 | 309.1 ± 71.3 | 0.1709 ± 0.1385 | 2.6 ± 2.6 |") in text
    assert ("| both entropy maps removed | sampled | not trained yet | | | | "
            "0.22 / 0.83 | 315.1 ± 78.3 | 0.0361 ± 0.0398 | 0.3 ± 0.7 |") in text
    assert "| local entropy map removed | argmax | not trained yet | | | | | | | |" in text
    # Table 5.3: ours from compare-sampled/tests.csv (bold: not significant), the thesis's beside.
    assert ("| depth image removed | sampled | 1.00e-09 | n/a | 2.00e-04 | **0.5** | "
            "2.98e-32, 1.20e-06, 1.17e-60, 5.48e-39 |") in text
    assert ("| sampled | the depth ablation is the worst on success and on residual entropy | yes | "
            "against no-local-map: success p = 0.001, residual p = 0.002 |") in text
    assert ("| sampled | every ablation needs more steps to success than the full policy | **no** | "
            "no-local-map: p = 0.01 (260.0 steps, 160 successes); no-depth: p = n/a (300.0 steps, 1 success) |") in text
    assert ("| sampled | the entropy-map ablations take fewer invalid actions than the full policy | **no** | "
            "no-local-map: 2.0 against 4.0, p = **0.2** |") in text
    assert text[-1] == "Rows not trained yet: no-entropy-maps, no-action-vector, no-time-penalty, no-collision-penalty."


def test_an_incomplete_study_is_refused_by_name(qs_analysis, study):
    tests = study / "compare-sampled" / "tests.csv"
    tests.write_text("".join(line for line in tests.read_text().splitlines(True) if "no-depth" not in line))
    done = tables(qs_analysis, study)
    assert done.returncode == 1
    assert done.stderr == (f"ablation-tables: {study}/compare-sampled/tests.csv has no row for no-depth; "
                           "run the campaign again to redo the comparison\n")
    for d in (study / "full" / "eval").iterdir():
        (d / "summary.json").unlink()
        d.rmdir()
    done = tables(qs_analysis, study)
    assert done.returncode == 1
    assert done.stderr == f"ablation-tables: {study}/full/eval has no sampled multi-room evaluation\n"


def test_no_qs_eval(qs_analysis, study, tmp_path):
    done = qs_analysis("ablation-tables", "--study", study, "--bin", tmp_path / "nowhere")
    assert done.returncode == 1
    assert done.stderr == f"ablation-tables: {tmp_path}/nowhere/qs-eval does not exist (--bin: where qs-eval is)\n"


def test_a_study_with_training_seeds_shows_each_seed_and_the_spread(qs_analysis, study):
    # Two seeds of the full and the depth rows (campaign.sh --seeds): their runs in <row>/seed-S/,
    # the pooled evaluation in <row>/eval/ as before.
    seeds = {"full": [(0.45, 0.88, 240.0, 3.0), (0.55, 0.92, 262.0, 5.0)],
             "no-depth": [(0.0, 0.0, None, 8.0), (0.0, 0.02, 300.0, 10.0)]}
    for row, runs in seeds.items():
        for seed, (mid, end, steps, invalid) in enumerate(runs, 1):
            d = study / row / f"seed-{seed}" / "eval" / f"{row}-s{seed}-1M-sampled-multi-room"
            d.mkdir(parents=True)
            (d / "summary.json").write_text(json.dumps({
                "method": f"{row}-s{seed}-1M-sampled", "scenario": "multi-room", "success_rate_mid": mid,
                "success_rate_end": end,
                "steps_to_success": stat_(steps, 10.0, 90) if steps else {"mean": None, "std": None, "n": 0},
                "residual_entropy": stat_(0.05, 0.01, 200), "invalid_actions": stat_(invalid, 1.0, 200)}))
    done = tables(qs_analysis, study)
    assert done.returncode == 0, done.stderr
    text = (study / "README.md").read_text().splitlines()
    assert "## Each training seed's row" in text
    assert "| full policy | sampled | 1 | 0.45 / 0.88 | 240.0 ± 10.0 | 0.0500 ± 0.0100 | 3.0 ± 1.0 |" in text
    assert "| full policy | sampled | 2 | 0.55 / 0.92 | 262.0 ± 10.0 | 0.0500 ± 0.0100 | 5.0 ± 1.0 |" in text
    assert "| depth image removed | sampled | 1 | 0.00 / 0.00 | — | 0.0500 ± 0.0100 | 8.0 ± 1.0 |" in text
    # The pooled tables stay as they were; the findings' evidence gains the seeds' ranges.
    assert ("| full policy | sampled | 0.50 / 0.90 | 250.0 ± 40.0 | 0.0500 ± 0.0100 | 4.0 ± 1.0 | "
            "0.61 / 0.97 | 246.9 ± 48.8 | 0.0192 ± 0.0635 | 0.9 ± 9.4 |") in text
    assert ("| sampled | every ablation needs more steps to success than the full policy | **no** | "
            "no-local-map: p = 0.01 (260.0 steps, 160 successes); "
            "no-depth: p = n/a (300.0 steps, 1 success, seeds 300.0–300.0); "
            "full policy: 250.0 steps, seeds 240.0–262.0 |") in text
    assert ("| sampled | the depth ablation is the worst on success and on residual entropy | yes | "
            "against no-local-map: success p = 0.001, residual p = 0.002; "
            "success at t=512, seeds 0.00–0.02 for no-depth, no-local-map |") in text
    assert ("| sampled | the entropy-map ablations take fewer invalid actions than the full policy | **no** | "
            "no-local-map: 2.0 against 4.0, seeds 3.0–5.0, p = **0.2** |") in text


def test_the_cost_of_each_training_and_the_total(qs_analysis, study, metrics):
    # The full policy trained in two pieces (a session's stop, then --warm-start: the learner's
    # clock restarts), the depth row in one; the local-map row has no curve and no cost line.
    full = "".join(metrics(u, 8192 * u, 0) for u in (1, 2, 3)) + "".join(
        metrics(u, 8192 * (3 + u), 0) for u in (1, 2))  # wall_time_s: 1.5 s per update from each start
    (study / "full" / "metrics.jsonl").write_text(full)
    (study / "no-depth" / "metrics.jsonl").write_text("".join(metrics(u, 4096 * u, 0) for u in range(1, 9)))
    done = tables(qs_analysis, study)
    assert done.returncode == 0, done.stderr
    text = (study / "README.md").read_text().splitlines()
    at = text.index("## Cost")
    assert text[at + 4:at + 10] == [
        "| row | seed | env steps | training wall-clock (min) | env steps/s |", "|---|---:|---:|---:|---:|",
        "| full policy | — | 40,960 | 0.1 | 5461 |",  # 4.5 s + 3.0 s
        "| depth image removed | — | 32,768 | 0.2 | 2731 |",  # 12 s
        "| **all** | | 73,728 | **0.3** (0.0 h) | |",
        "",
    ]
    # With --seeds the trainings are the seed folders', one line each, in seed order.
    for seed in (2, 1):
        (study / "full" / f"seed-{seed}").mkdir()
        (study / "full" / f"seed-{seed}" / "metrics.jsonl").write_text(metrics(20 * seed, 8192 * 20 * seed, 0))
    done = tables(qs_analysis, study)
    assert done.returncode == 0, done.stderr
    text = (study / "README.md").read_text().splitlines()
    at = text.index("## Cost")
    assert text[at + 6:at + 10] == [
        "| full policy | 1 | 163,840 | 0.5 | 5461 |",
        "| full policy | 2 | 327,680 | 1.0 | 5461 |",
        "| depth image removed | — | 32,768 | 0.2 | 2731 |",
        "| **all** | | 524,288 | **1.7** (0.0 h) | |",
    ]
    (study / "no-depth" / "metrics.jsonl").write_text(metrics(1, 4096, 0).replace('"wall_time_s":1.5,', ""))
    done = tables(qs_analysis, study)
    assert done.returncode == 1
    assert done.stderr == f'ablation-tables: {study}/no-depth/metrics.jsonl:1: no "wall_time_s"\n'


def test_a_study_in_progress_states_no_finding_without_an_ablation(qs_analysis, study):
    # Only the full row is pooled; the depth row has seed 1 of its seeds in (campaign.sh --seeds,
    # stopped between seeds). "Every ablation is slower" over no ablation would hold vacuously:
    # it is left out, and the depth row is named as trained in part.
    for row in ("no-local-map", "no-depth"):
        for d in (study / row / "eval").iterdir():
            (d / "summary.json").unlink()
            d.rmdir()
    d = study / "no-depth" / "seed-1" / "eval" / "no-depth-s1-1M-sampled-multi-room"
    d.mkdir(parents=True)
    (d / "summary.json").write_text(json.dumps({
        "method": "no-depth-s1-1M-sampled", "scenario": "multi-room", "success_rate_mid": 0.1,
        "success_rate_end": 0.3, "steps_to_success": stat_(290.0, 30.0, 60),
        "residual_entropy": stat_(0.05, 0.01, 200), "invalid_actions": stat_(8.0, 1.0, 200)}))
    done = tables(qs_analysis, study)
    assert done.returncode == 0, done.stderr
    text = (study / "README.md").read_text().splitlines()
    assert "| depth image removed | sampled | 1 | 0.10 / 0.30 | 290.0 ± 30.0 | 0.0500 ± 0.0100 | 8.0 ± 1.0 |" in text
    at = text.index("## The thesis's findings at this budget")
    assert text[at + 2:at + 4] == [
        "None decided yet: each compares ablations with the full policy, and no ablation row is evaluated.", ""]
    assert text[-3:] == [
        "Rows not trained yet: no-local-map, no-entropy-maps, no-depth, no-action-vector, no-time-penalty, "
        "no-collision-penalty.", "", "Of these, trained for some seeds and not pooled yet: no-depth (seed 1)."]
