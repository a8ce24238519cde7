"""qs-analysis time-to-result with stand-in qs-export and qs-eval: the first kept checkpoint that
meets the scenario's goals on the validation worlds is confirmed on seeds 1-200 and timed by the
learner's clock at its update; one that misses a single goal is passed over; evaluations that exist
are read, not run again; a run without checkpoints, or none that meets the goals, says so; the
seconds a paused run spent stopped before its checkpoint are taken off, and a bad pause log is
named."""
import json
import os
import stat
import sys

import pytest

# qs-export copies; qs-eval writes a summary whose success by t = 256 is (version / 100), steps
# 240 and success at 512 0.99, for every seed base except 1, where success by 256 is 0.05 lower.
EXPORT = """#!{python}
import shutil, sys
shutil.copy(sys.argv[2], sys.argv[3])
"""
EVAL = """#!{python}
import json, os, sys
a = sys.argv
get = lambda f: a[a.index(f) + 1]
version = int(get("--name")[1:])
s256 = version / 100 - (0.05 if get("--seed-base") == "1" else 0)
d = os.path.join(get("--out"), get("--name") + "-" + get("--scenario"))
os.makedirs(d)
json.dump({{"success_rate_mid": s256, "success_rate_end": 0.99, "successes": 198,
           "steps_to_success": {{"mean": 240.0, "std": 40.0, "n": 198}}}}, open(os.path.join(d, "summary.json"), "w"))
with open(os.path.join(os.path.dirname(get("--out")), "calls.txt"), "a") as f:
    f.write(get("--name") + " " + get("--seed-base") + "\\n")
"""


@pytest.fixture
def bin_dir(tmp_path):
    d = tmp_path / "bin"
    d.mkdir()
    for name, text in (("qs-export", EXPORT), ("qs-eval", EVAL)):
        (d / name).write_text(text.format(python=sys.executable))
        (d / name).chmod(stat.S_IRWXU)
    return d


@pytest.fixture
def run_dir(tmp_path, metrics):
    r = tmp_path / "run"
    (r / "checkpoints").mkdir(parents=True)
    (r / "config.pbtxt").write_text('scenario { preset: "multi-room" }\n')
    with open(r / "metrics.jsonl", "w") as f:
        for u in range(1, 81):
            f.write(metrics(u, 8192 * u, 16))  # wall_time_s is 1.5 s per update
    for v in (20, 40, 60, 70, 80):
        (r / "checkpoints" / f"ckpt-{v:012d}.pb").write_bytes(b"ckpt")
    return r


def test_the_first_checkpoint_over_the_goals_is_confirmed_and_timed(qs_analysis, bin_dir, run_dir):
    done = qs_analysis("time-to-result", run_dir, "--scenario", "multi-room", "--bin", bin_dir)
    assert done.returncode == 0, done.stderr
    r = json.loads(done.stdout)
    # Multi-room's goals: > 0.61 at 256, >= 0.97 at 512, <= 246.9 steps. v60 gives 0.60: missed.
    assert r["goals"] == {"success_256_above": 0.61, "success_512_at_least": 0.97, "steps_at_most": 246.9}
    assert r["checkpoint_version"] == 70 and r["checkpoints_evaluated"] == 4
    assert r["env_steps"] == 70 * 8192 and r["wall_s"] == 105.0
    assert r["validation"]["success_256"] == 0.70 and r["evaluation"]["success_256"] == pytest.approx(0.65)
    assert r["confirmed"] is True
    calls = (run_dir / "time-to-result" / "calls.txt").read_text().split("\n")
    assert calls[:5] == ["v20 60001", "v40 60001", "v60 60001", "v70 60001", "v70 1"]
    # Read back, not run again.
    again = qs_analysis("time-to-result", run_dir, "--scenario", "multi-room", "--bin", bin_dir)
    assert again.returncode == 0 and json.loads(again.stdout) == r
    assert len((run_dir / "time-to-result" / "calls.txt").read_text().split()) == 10


def test_every_kth_checkpoint_and_none_meeting_the_goals(qs_analysis, bin_dir, run_dir):
    done = qs_analysis("time-to-result", run_dir, "--scenario", "multi-room", "--bin", bin_dir, "--every", "2")
    r = json.loads(done.stdout)
    assert r["checkpoint_version"] == 70 and r["checkpoints_evaluated"] == 2  # v40, v70
    hard = qs_analysis("time-to-result", run_dir, "--scenario", "single-room", "--bin", bin_dir)  # > 0.98: never
    assert hard.returncode == 0 and json.loads(hard.stdout)["checkpoint_version"] is None


def test_bad_input_is_named(qs_analysis, bin_dir, tmp_path):
    empty = tmp_path / "empty"
    (empty / "checkpoints").mkdir(parents=True)
    done = qs_analysis("time-to-result", empty, "--scenario", "multi-room", "--bin", bin_dir)
    assert done.returncode == 1 and "no checkpoints" in done.stderr
    nobin = qs_analysis("time-to-result", empty, "--scenario", "multi-room", "--bin", tmp_path / "nothing")
    assert nobin.returncode == 2 and "no qs-eval there" in nobin.stderr


def test_pauses_before_the_checkpoint_are_taken_off_its_clock(qs_analysis, bin_dir, run_dir, tmp_path):
    ckpt = run_dir / "checkpoints" / f"ckpt-{70:012d}.pb"
    os.utime(ckpt, (1000.0, 1000.0))  # written at t = 1000
    log = tmp_path / "pauses.txt"
    # 30 s before it, 8 s of a pause it fell inside (990-1010), one after it.
    log.write_text("stop 100.5\ncont 130.5\nstop 992\ncont 1010\nstop 2000\ncont 2500\n")
    done = qs_analysis("time-to-result", run_dir, "--scenario", "multi-room", "--bin", bin_dir, "--pauses", log)
    assert done.returncode == 0, done.stderr
    r = json.loads(done.stdout)
    assert r["checkpoint_version"] == 70 and r["paused_s"] == 38.0 and r["wall_s"] == 105.0 - 38.0
    for text, problem in (("stop 1\nstop 2\n", "must alternate"), ("cont 1\n", "must alternate"),
                          ("stop 5\ncont 4\n", "must alternate"), ("pause 1\n", "expected 'stop T'"),
                          ("stop x\n", "expected 'stop T'"), ("stop 1\n", "still paused")):
        log.write_text(text)
        bad = qs_analysis("time-to-result", run_dir, "--scenario", "multi-room", "--bin", bin_dir, "--pauses", log)
        assert bad.returncode == 1 and problem in bad.stderr, (text, bad.stderr)
        assert str(log) in bad.stderr
