"""Methods compared by their training seeds, not their episodes: each method is a group of
evaluation folders (qs-eval's, one per training seed, all of the same evaluation worlds), and each
seed is one value of a figure: success by step t of the episode, and the mean step of success
with a failure counted as the episode budget (one figure for both how often and how soon). Each
other group is tested against the first with an exact one-sided permutation test of the seeds'
mean (H1: the other method is worse; every split of the pooled seeds into the two groups' sizes
is counted). Episode-level tests (qs-eval compare, also of pooled seeds) treat a method's episodes
as independent, but episodes of one training seed share its policy; where seeds differ more than
methods do, only a test over seeds says whether a difference is the method's. With three seeds a
side the smallest p possible is 1/20 = 0.05. Prints a markdown table.
"""
import itertools
import math
import os

from . import records
from .errors import InputError

NAME = "seed-test"
SUMMARY = "methods compared by their training seeds' figures, with exact one-sided permutation tests"
# Above this many splits the exact test is refused rather than left to run for minutes.
MAX_SPLITS = 2_000_000


def add_arguments(ap):
    ap.add_argument("--at", default="256,512", help="steps t of the episode for success by t (default %(default)s)")
    ap.add_argument("groups", nargs="+", metavar="LABEL=EVAL_DIR,EVAL_DIR,...",
                    help="a method's evaluations, one folder per training seed; the first group is the reference")


def seed_figures(path, at):
    """One seed's figures from its evaluation folder: {('success', t): rate, 'mean_step': ...}
    and the episodes' world seeds, which must be the same for every folder compared."""
    s = records.read_summary(os.path.join(path, "summary.json"))
    budget = records.integer(s["budget"], path, "budget")
    rows = records.read_records(path, "episodes.csv", ("seed", "success_step"))
    if not rows:
        raise InputError(f"{path}/episodes.csv: no episodes")
    steps = [records.integer(r["success_step"], f"{path}/episodes.csv", "success_step") for r in rows]
    out = {("success", t): sum(0 <= x <= t for x in steps) / len(steps) for t in at}
    out["mean_step"] = sum(x if x >= 0 else budget for x in steps) / len(steps)
    return out, [r["seed"] for r in rows], budget


def permutation_p(ref, other, worse_is_higher):
    """P(a split of the pooled values gives the other group a mean at least as bad as observed),
    over every split into the groups' sizes; exact."""
    values = ref + other
    n = len(values)
    splits = math.comb(n, len(other))
    if splits > MAX_SPLITS:
        raise InputError(f"{splits} splits of {n} seeds: more than this exact test enumerates ({MAX_SPLITS})")
    sign = 1.0 if worse_is_higher else -1.0
    observed = sign * sum(other) / len(other)
    tol = 1e-12 * max(1.0, abs(observed))
    hits = sum(sign * sum(values[i] for i in idx) / len(other) >= observed - tol
               for idx in itertools.combinations(range(n), len(other)))
    return hits / splits


def run(args):
    try:
        at = sorted({int(x) for x in args.at.split(",")})
    except ValueError:
        args.parser.error(f"--at {args.at}: not a list of whole steps")
    if not at or at[0] < 0:
        args.parser.error(f"--at {args.at}: steps are 0 or more")
    if len(args.groups) < 2:
        args.parser.error("give a reference group and at least one group to test against it")
    groups, worlds = [], None
    for g in args.groups:
        label, eq, dirs = g.partition("=")
        folders = [d for d in dirs.split(",") if d]
        if not eq or not label:
            args.parser.error(f"{g}: each group is LABEL=EVAL_DIR,EVAL_DIR,...")
        if len(folders) < 2:
            args.parser.error(f"{label}: a group needs two or more training seeds' evaluations")
        seeds = []
        for d in folders:
            figures, episode_worlds, budget = seed_figures(d, at)
            if at[-1] > budget:
                args.parser.error(f"--at {at[-1]} is past the episode budget of {d} ({budget})")
            if worlds is None:
                worlds, first = episode_worlds, d
            elif episode_worlds != worlds:
                raise InputError(f"{d} played other worlds than {first}: the seeds compared must share the "
                                 "evaluation worlds")
            seeds.append(figures)
        groups.append((label, seeds))

    keys = [("success", t) for t in at] + ["mean_step"]
    names = [f"success t={t}" for t in at] + ["mean step of success (a failure: the budget)"]
    print("| method | seeds | " + " | ".join(f"{n}: seeds (mean)" for n in names) + " |")
    print("|---|---:|" + "---|" * len(keys))
    for label, seeds in groups:
        cells = []
        for k in keys:
            vals = [s[k] for s in seeds]
            digits = 1 if k == "mean_step" else 3
            cells.append(", ".join(f"{v:.{digits}f}" for v in vals) + f" ({sum(vals) / len(vals):.{digits}f})")
        print(f"| {label} | {len(seeds)} | " + " | ".join(cells) + " |")
    ref_label, ref = groups[0]
    print()
    print(f"One-sided exact permutation tests over seeds, H1: the method is worse than {ref_label}:")
    print()
    print("| method | " + " | ".join(f"{n} p" for n in names) + " |")
    print("|---|" + "---:|" * len(keys))
    for label, seeds in groups[1:]:
        ps = [permutation_p([s[k] for s in ref], [s[k] for s in seeds], worse_is_higher=(k == "mean_step"))
              for k in keys]
        print(f"| {label} | " + " | ".join(f"{p:.3g}" for p in ps) + " |")
