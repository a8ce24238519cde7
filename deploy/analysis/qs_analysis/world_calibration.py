"""The worlds against the thesis's policy-free rows (Table 5.1's greedy and random baselines in
single-room, multi-room and varying-doorway): evaluates each setting of the world generator and
sensor with qs-eval on calibration seeds, and ranks the settings by one distance to the thesis
(docs/worlds.md, "Calibration").

  POINT  NAME, or NAME:key=value,key=value with qs-eval --set overrides (e.g.
         boxes1-2:scenario.box_size_min=1.0,scenario.box_size_max=2.0); "defaults" has none.

Each point's evaluations go to OUT/NAME/e<episodes>-s<seed-base>/<method>-<scenario>/; one that is
already there is read, not run again, so an interrupted sweep goes on where it stopped. The table
(markdown, best first) goes to stdout and to OUT/calibration-e<episodes>-s<seed-base>.md.

The distance D is the sum over 15 figures of |ours - thesis| / se, where se is the standard error of
the thesis's figure over its 200 episodes: sqrt(p(1-p)/200) for a success rate (p clipped to
[0.5/200, 1 - 0.5/200] so that a rate of 0 or 1 has a finite unit), sd/sqrt(n) for a mean (n the
episodes it is over: the successes for steps to success). The figures: success at t = 256 and 512,
steps to success and residual entropy of greedy, and residual entropy of random, in each scenario.
Steps to success counts only where both sides have at least 2 successes. The unit does not depend on
our episode count, so D of a 48-episode point carries our own sampling noise as well (about 1 se of
ours per figure, which at 48 episodes is 2 of the thesis's): compare points at equal episodes.

Seeds 1-200 are the evaluation worlds: --seed-base must keep the sweep off them.
"""
import math
import os
import subprocess
import sys

from . import records
from .errors import InputError

NAME = "world-calibration"
SUMMARY = "ranks world-generator settings by their distance to the thesis's baseline rows"
SCENARIOS = ["single-room", "multi-room", "varying-doorway"]
THESIS_EPISODES = 200
EVAL_WORLDS = range(1, 201)


def add_arguments(ap):
    ap.add_argument("--episodes", type=int, default=48)
    ap.add_argument("--seed-base", type=int, default=50001)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--out", default="runs/calibration")
    ap.add_argument("--bin", default="build/release/bin")
    ap.add_argument("--thesis", default=records.THESIS_RESULTS)
    ap.add_argument("points", nargs="+", metavar="POINT")


def parse_point(spec):
    name, _, sets = spec.partition(":")
    if not name or "/" in name:
        raise ValueError(f"{spec}: a point is NAME or NAME:key=value,...")
    overrides = [s for s in sets.split(",") if s] if sets else []
    for o in overrides:
        if "=" not in o:
            raise ValueError(f"{spec}: '{o}' is not key=value")
    return name, overrides


def evaluate(args, name, overrides, method, scenario):
    """summary.json of one evaluation, running qs-eval if it is not there yet."""
    base = os.path.join(args.out, name, f"e{args.episodes}-s{args.seed_base}")
    summary = os.path.join(base, f"{method}-{scenario}", "summary.json")
    if not os.path.exists(summary):
        cmd = [os.path.join(args.bin, "qs-eval"), "--policy", method, "--scenario", scenario, "--episodes",
               str(args.episodes), "--seed-base", str(args.seed_base), "--threads", str(args.threads), "--media", "0",
               "--no-plots", "--out", base]
        for o in overrides:
            cmd += ["--set", o]
        print(f"world-calibration: {name}: {method} {scenario}", file=sys.stderr, flush=True)
        done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if done.returncode != 0:
            raise InputError(f"{' '.join(cmd)} failed: {done.stderr.strip().splitlines()[-1:]}")
    return records.read_summary(summary)


def rate_se(p):
    p = min(max(p, 0.5 / THESIS_EPISODES), 1 - 0.5 / THESIS_EPISODES)
    return math.sqrt(p * (1 - p) / THESIS_EPISODES)


def terms(thesis, ours):
    """[(figure, ours, thesis, z)] for the 15 figures (fewer where steps to success is undefined)."""
    out = []
    for s in SCENARIOS:
        g, tg = ours[("greedy", s)], thesis[(s, "greedy")]
        out.append((f"{s} greedy s256", g["success_rate_mid"], tg["success_t256"],
                    abs(g["success_rate_mid"] - tg["success_t256"]) / rate_se(tg["success_t256"])))
        out.append((f"{s} greedy s512", g["success_rate_end"], tg["success_t512"],
                    abs(g["success_rate_end"] - tg["success_t512"]) / rate_se(tg["success_t512"])))
        n_thesis = round(tg["success_t512"] * THESIS_EPISODES)
        if g["successes"] >= 2 and n_thesis >= 2 and tg["steps_to_success_mean"] is not None:
            se = tg["steps_to_success_std"] / math.sqrt(n_thesis)
            m = g["steps_to_success"]["mean"]
            out.append((f"{s} greedy steps", m, tg["steps_to_success_mean"], abs(m - tg["steps_to_success_mean"]) / se))
        se = tg["residual_entropy_std"] / math.sqrt(THESIS_EPISODES)
        m = g["residual_entropy"]["mean"]
        out.append((f"{s} greedy residual", m, tg["residual_entropy_mean"], abs(m - tg["residual_entropy_mean"]) / se))
        r, tr = ours[("random", s)], thesis[(s, "random")]
        se = tr["residual_entropy_std"] / math.sqrt(THESIS_EPISODES)
        m = r["residual_entropy"]["mean"]
        out.append((f"{s} random residual", m, tr["residual_entropy_mean"], abs(m - tr["residual_entropy_mean"]) / se))
    return out


def table(results, episodes, seed_base):
    lines = [f"Calibration: {episodes} episodes per evaluation, seeds {seed_base}-{seed_base + episodes - 1}; "
             "D = sum of |ours - thesis| / thesis s.e. over the figures "
             "(deploy/analysis/qs-analysis world-calibration).", "",
             "| point | D | figures | largest term | " + " | ".join(
                 f"{s} greedy s256 / s512 / steps / residual | {s} random residual" for s in SCENARIOS) + " |",
             "|---|---:|---:|---|" + "---|---:|" * len(SCENARIOS)]
    for name, overrides, ts, ours in sorted(results, key=lambda r: sum(t[3] for t in r[2])):
        worst = max(ts, key=lambda t: t[3])
        cells = []
        for s in SCENARIOS:
            g, r = ours[("greedy", s)], ours[("random", s)]
            steps = g["steps_to_success"]["mean"]
            steps_text = f"{steps:.1f}" if g["successes"] else "—"
            cells.append(f"{g['success_rate_mid']:.2f} / {g['success_rate_end']:.2f} / {steps_text} / "
                         f"{g['residual_entropy']['mean']:.4f}")
            cells.append(f"{r['residual_entropy']['mean']:.4f}")
        label = name + (f" (`{' '.join(overrides)}`)" if overrides else "")
        lines.append(f"| {label} | {sum(t[3] for t in ts):.1f} | {len(ts)} | {worst[0]} {worst[3]:.1f} | "
                     + " | ".join(cells) + " |")
    return lines


def run(args):
    ap = args.parser
    if args.episodes < 1:
        ap.error(f"--episodes {args.episodes}: must be >= 1")
    if any(seed in EVAL_WORLDS for seed in range(args.seed_base, args.seed_base + args.episodes)):
        ap.error(f"--seed-base {args.seed_base}: seeds 1-200 are the evaluation worlds; calibrate on others")
    try:
        points = [parse_point(p) for p in args.points]
    except ValueError as e:
        ap.error(str(e))
    if not os.access(os.path.join(args.bin, "qs-eval"), os.X_OK):
        ap.error(f"--bin {args.bin}: no qs-eval there (build it: cmake --build --preset release --target qs-eval)")
    thesis = records.thesis_figures(args.thesis)
    results = []
    for name, overrides in points:
        ours = {(m, s): evaluate(args, name, overrides, m, s) for s in SCENARIOS for m in ("greedy", "random")}
        results.append((name, overrides, terms(thesis, ours), ours))
    text = "\n".join(table(results, args.episodes, args.seed_base))
    print(text)
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, f"calibration-e{args.episodes}-s{args.seed_base}.md"), "w") as f:
        f.write(text + "\n\n")
        for name, overrides, ts, _ in results:
            f.write(f"{name}: " + "; ".join(f"{t[0]} {t[1]:.4g} vs {t[2]:.4g} ({t[3]:.1f})" for t in ts) + "\n")
