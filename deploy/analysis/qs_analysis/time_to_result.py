"""Time to result: the wall-clock a training run took to a policy that meets the thesis's goals for
its scenario (Table 5.1's RL row: success at t = 256 above the thesis's, success at t = 512 at least
the thesis's, steps to success at most the thesis's; sampled, the headline mode).

Evaluates the run's kept checkpoints (qs-train --keep-checkpoints N keeps them) in order on the
validation worlds (200 episodes from seeds.validation_base, 60001), each through
`qs-export weights` and `qs-eval`, and stops at the first that meets all three goals; that one is
then evaluated on the evaluation worlds, seeds 1-200, to confirm. The checkpoint is chosen on the
validation worlds only, so that the confirming figure carries no selection. Its time is the
learner's wall-clock at that update (metrics.jsonl's wall_time_s), so evaluating after the run
does not slow the clock being measured. A run that was paused (its process group stopped with
SIGSTOP and continued with SIGCONT, say around a build on the same cores) gives the log of its pauses
with --pauses: the seconds paused before a checkpoint was written (the file's modification time) are
taken off its wall-clock. Prints one JSON line; evaluations go to RUN/time-to-result/ and one already
there is read, not run again.
"""
import glob
import json
import os
import re
import subprocess
import sys

from . import records
from .errors import InputError

NAME = "time-to-result"
SUMMARY = "the wall-clock of a run's first checkpoint that meets the thesis's goals (validation, then seeds 1-200)"
VALIDATION_BASE = 60001
EPISODES = 200


def add_arguments(ap):
    ap.add_argument("run_dir", metavar="RUN", help="a run folder (config.pbtxt, metrics.jsonl, checkpoints/)")
    ap.add_argument("--scenario", required=True, choices=["single-room", "multi-room", "varying-doorway"])
    ap.add_argument("--every", type=int, default=1, help="evaluate every K-th kept checkpoint (default 1)")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--bin", default="build/release/bin")
    ap.add_argument("--thesis", default=records.THESIS_RESULTS)
    ap.add_argument("--pauses", metavar="FILE",
                    help="the run's pauses: lines 'stop T' and 'cont T', T in seconds since the epoch, in pairs")


def read_pauses(path):
    """[(stop, cont)] from a pause log; InputError naming the line for anything else."""
    pauses, stop = [], None
    with open(path) as f:
        for n, line in enumerate(f, 1):
            parts = line.split()
            if not parts:
                continue
            try:
                kind, t = parts[0], float(parts[1])
                if len(parts) != 2 or kind not in ("stop", "cont"):
                    raise ValueError
            except (ValueError, IndexError):
                raise InputError(f"{path}:{n}: {line.strip()!r}: expected 'stop T' or 'cont T'") from None
            if (kind == "stop") != (stop is None) or (kind == "cont" and t < stop):
                raise InputError(f"{path}:{n}: {line.strip()!r}: stops and conts must alternate, in time order")
            if kind == "stop":
                stop = t
            else:
                pauses.append((stop, t))
                stop = None
    if stop is not None:
        raise InputError(f"{path}: ends with a stop: the run is still paused")
    return pauses


def paused_before(pauses, t):
    """Seconds paused before time t (a pause t falls inside counts up to t)."""
    return sum(max(0.0, min(cont, t) - stop) for stop, cont in pauses if stop < t)


def goals(thesis, scenario):
    row = thesis[(scenario, "rl")]
    return row["success_t256"], row["success_t512"], row["steps_to_success_mean"]


def meets(summary, goal):
    s256, s512, steps = goal
    return (summary["success_rate_mid"] > s256 and summary["success_rate_end"] >= s512
            and summary["successes"] > 0 and summary["steps_to_success"]["mean"] <= steps)


def run_tool(cmd):
    done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        raise InputError(f"{' '.join(cmd)} failed: {done.stderr.strip().splitlines()[-1:]}")


def evaluate(args, ckpt, version, seed_base):
    out = os.path.join(args.run_dir, "time-to-result", f"s{seed_base}")
    name = f"v{version}"
    summary = os.path.join(out, f"{name}-{args.scenario}", "summary.json")
    if not os.path.exists(summary):
        weights = os.path.join(args.run_dir, "time-to-result", f"{name}.pb")
        os.makedirs(os.path.dirname(weights), exist_ok=True)
        if not os.path.exists(weights):
            run_tool([os.path.join(args.bin, "qs-export"), "weights", ckpt, weights])
        print(f"time-to-result: v{version} on seeds {seed_base}..", file=sys.stderr, flush=True)
        run_tool([os.path.join(args.bin, "qs-eval"), "--policy", weights, "--config",
                  os.path.join(args.run_dir, "config.pbtxt"), "--scenario", args.scenario, "--episodes", str(EPISODES),
                  "--seed-base", str(seed_base), "--threads", str(args.threads), "--media", "0", "--no-plots",
                  "--name", name, "--out", out])
    return records.read_summary(summary)


def figures(s):
    return {"success_256": s["success_rate_mid"], "success_512": s["success_rate_end"],
            "steps_to_success": s["steps_to_success"]["mean"] if s["successes"] else None}


def run(args):
    ap = args.parser
    if args.every < 1:
        ap.error(f"--every {args.every}: must be >= 1")
    for tool in ("qs-eval", "qs-export"):
        if not os.access(os.path.join(args.bin, tool), os.X_OK):
            ap.error(f"--bin {args.bin}: no {tool} there (build it: cmake --build --preset release)")
    ckpts = sorted(glob.glob(os.path.join(args.run_dir, "checkpoints", "ckpt-*.pb")))
    if not ckpts:
        raise InputError(f"{args.run_dir}/checkpoints: no checkpoints (train with --keep-checkpoints to keep them)")
    clock = {m["policy_version"]: (m["wall_time_s"], m["env_steps"])
             for m in records.read_metrics(os.path.join(args.run_dir, "metrics.jsonl"))}
    goal = goals(records.thesis_figures(args.thesis), args.scenario)
    pauses = read_pauses(args.pauses) if args.pauses else []
    tried = 0
    for ckpt in ckpts[args.every - 1::args.every]:
        version = int(re.search(r"ckpt-(\d+)\.pb$", ckpt).group(1))
        if version not in clock:
            raise InputError(f"{ckpt}: version {version} has no line in {args.run_dir}/metrics.jsonl")
        tried += 1
        validation = evaluate(args, ckpt, version, VALIDATION_BASE)
        if not meets(validation, goal):
            continue
        confirm = evaluate(args, ckpt, version, 1)
        wall, steps = clock[version]
        paused = paused_before(pauses, os.path.getmtime(ckpt))
        print(json.dumps({"run": os.path.basename(os.path.normpath(args.run_dir)), "scenario": args.scenario,
                          "goals": dict(zip(("success_256_above", "success_512_at_least", "steps_at_most"), goal)),
                          "checkpoint_version": version, "env_steps": steps, "wall_s": round(wall - paused, 1),
                          "paused_s": round(paused, 1),
                          "validation": figures(validation), "evaluation": figures(confirm),
                          "confirmed": meets(confirm, goal), "checkpoints_evaluated": tried}))
        return
    print(json.dumps({"run": os.path.basename(os.path.normpath(args.run_dir)), "scenario": args.scenario,
                      "goals": dict(zip(("success_256_above", "success_512_at_least", "steps_at_most"), goal)),
                      "checkpoint_version": None, "checkpoints_evaluated": tried}))
