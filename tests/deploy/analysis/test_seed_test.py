"""qs-analysis seed-test on made-up evaluations (4 episodes each, budget 8): each seed's figures,
the exact permutation p-values worked by hand, and the errors of groups that cannot be compared."""
import json

import pytest


def evaluation(root, name, success_steps, worlds=(1, 2, 3, 4), budget=8):
    d = root / name
    d.mkdir()
    (d / "summary.json").write_text(json.dumps({"method": name, "scenario": "multi-room", "budget": budget}))
    lines = ["seed,success,success_step"] + [f"{w},{int(s >= 0)},{s}" for w, s in zip(worlds, success_steps)]
    (d / "episodes.csv").write_text("\n".join(lines) + "\n")
    return str(d)


@pytest.fixture
def groups(tmp_path):
    # Reference: success by t=4 in 4/4, 3/4, 2/4 of the episodes; the other: 1/4, 0/4, 0/4.
    ref = [evaluation(tmp_path, "r1", [1, 2, 3, 4]), evaluation(tmp_path, "r2", [2, 3, 4, 6]),
           evaluation(tmp_path, "r3", [3, 4, 7, -1])]
    other = [evaluation(tmp_path, "o1", [4, 6, -1, -1]), evaluation(tmp_path, "o2", [5, 6, 7, 8]),
             evaluation(tmp_path, "o3", [-1, -1, -1, -1])]
    return ref, other


def test_each_seed_and_the_exact_p(qs_analysis, groups):
    ref, other = groups
    done = qs_analysis("seed-test", "--at", "4,8", "ref=" + ",".join(ref), "other=" + ",".join(other))
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    # Mean step with a failure counted as the budget, 8: r3 (3 + 4 + 7 + 8) / 4 = 5.5.
    assert lines[2] == "| ref | 3 | 1.000, 0.750, 0.500 (0.750) | 1.000, 1.000, 0.750 (0.917) | 2.5, 3.8, 5.5 (3.9) |"
    assert lines[3] == "| other | 3 | 0.250, 0.000, 0.000 (0.083) | 0.500, 1.000, 0.000 (0.500) | 6.5, 6.5, 8.0 (7.0) |"
    # By t=4 every reference seed is above every other seed: of the 20 splits of the six values
    # into two threes, only the observed one is as bad for "other", p = 1/20. By t=8 the values
    # are 1, 1, 0.75 | 0.5, 1, 0; a split as bad (a sum of at most 1.5) holds the 0 and two of
    # 0.75, 0.5 and the 1s with a sum of at most 1.5: 0.5 + 0.75 or 0.5 and one of three 1s, p = 4/20.
    assert lines[-1] == "| other | 0.05 | 0.2 | 0.05 |"


def test_a_group_is_its_own_null(qs_analysis, groups):
    ref, _ = groups
    done = qs_analysis("seed-test", "--at", "8", "a=" + ",".join(ref), "b=" + ",".join(ref))
    assert done.returncode == 0, done.stderr
    # The same values: every split whose mean is as bad as the reference's own mean or worse.
    # Values 1, 1, 0.75 twice; the observed "other" sum is 2.75; the splits with a sum at most 2.75
    # take both 0.75s (4 of the 20) or one (12 of them, sum 2.75): 16 of 20.
    assert done.stdout.splitlines()[-1].startswith("| b | ")
    assert done.stdout.splitlines()[-1].split(" | ")[1] == "0.8"


def test_groups_that_cannot_be_compared_are_refused_by_name(qs_analysis, groups, tmp_path):
    ref, other = groups
    done = qs_analysis("seed-test", "ref=" + ",".join(ref))
    assert done.returncode == 2 and "give a reference group and at least one group to test against it" in done.stderr
    done = qs_analysis("seed-test", "ref=" + ref[0], "other=" + ",".join(other))
    assert done.returncode == 2 and "ref: a group needs two or more training seeds' evaluations" in done.stderr
    done = qs_analysis("seed-test", ",".join(ref), "other=" + ",".join(other))
    assert done.returncode == 2 and "each group is LABEL=EVAL_DIR,EVAL_DIR,..." in done.stderr
    done = qs_analysis("seed-test", "--at", "9", "ref=" + ",".join(ref), "other=" + ",".join(other))
    assert done.returncode == 2 and f"--at 9 is past the episode budget of {ref[0]} (8)" in done.stderr
    done = qs_analysis("seed-test", "--at", "x", "ref=" + ",".join(ref), "other=" + ",".join(other))
    assert done.returncode == 2 and "--at x: not a list of whole steps" in done.stderr
    elsewhere = evaluation(tmp_path, "o4", [1, 2, 3, 4], worlds=(1, 2, 3, 5))
    done = qs_analysis("seed-test", "--at", "8", "ref=" + ",".join(ref), "other=" + ",".join(other[:2] + [elsewhere]))
    assert done.returncode == 1
    assert done.stderr == (f"seed-test: {elsewhere} played other worlds than {ref[0]}: the seeds compared must "
                           "share the evaluation worlds\n")
    done = qs_analysis("seed-test", "--at", "8", "ref=" + ",".join(ref), f"other={other[0]},{tmp_path}/none")
    assert done.returncode == 1 and done.stderr == f"seed-test: {tmp_path}/none/summary.json does not exist\n"
    assert done.stdout == ""
