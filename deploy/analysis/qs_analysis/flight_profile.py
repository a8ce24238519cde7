"""Where a policy flies and what its invalid actions run into, from qs-eval --trace's steps.csv
(docs/evaluation.md, "Step traces"). For each evaluation folder it prints two markdown tables:

  invalid actions per episode by what the move hit (floor, ceiling, outer-wall, wall, blocker,
  box) and by action, with the median height of the drone where it was refused;
  the height profile: the median and quartiles of z over the episodes at steps 1, 32, 64, ...
"""
import collections
import statistics

from . import records

NAME = "flight-profile"
SUMMARY = "invalid actions by what they hit, and the height profile, from qs-eval --trace"
ACTIONS = ["forward", "up", "down", "yaw-left", "yaw-right", "nothing"]  # enum Action, actor/env/observation.h
KINDS = ["floor", "ceiling", "outer-wall", "wall", "blocker", "box", "unknown"]
COLUMNS = ("seed", "t", "action", "invalid", "z", "hit")


def add_arguments(ap):
    ap.add_argument("--every", type=int, default=32, help="step spacing of the height profile (default 32)")
    ap.add_argument("evaluations", nargs="+", metavar="LABEL=EVAL_DIR")


def quartiles(values):
    q = statistics.quantiles(values, n=4, method="inclusive") if len(values) > 1 else [values[0]] * 3
    return q[0], q[1], q[2]


def invalid_table(label, rows, episodes):
    by_kind = collections.Counter()
    by_kind_action = collections.Counter()
    z_at = collections.defaultdict(list)
    for r in rows:
        if r["invalid"] != "1":
            continue
        by_kind[r["hit"]] += 1
        by_kind_action[(r["hit"], int(r["action"]))] += 1
        z_at[r["hit"]].append(float(r["z"]))
    total = sum(by_kind.values())
    lines = [f"### {label}: invalid actions per episode ({episodes} episodes, {total / episodes:.1f} per episode)", "",
             "| hit | per episode | share | median z (m) | " + " | ".join(ACTIONS) + " |",
             "|---|---:|---:|---:|" + "---:|" * len(ACTIONS)]
    for kind in KINDS:
        if not by_kind[kind]:
            continue
        n = by_kind[kind]
        per_action = " | ".join(f"{by_kind_action[(kind, a)] / episodes:.2f}" for a in range(len(ACTIONS)))
        lines.append(f"| {kind} | {n / episodes:.2f} | {n / total:.0%} | {statistics.median(z_at[kind]):.2f} | {per_action} |")
    if not total:
        lines.append("| none | 0 | | | " + " | ".join("0" for _ in ACTIONS) + " |")
    return lines


def height_table(label, rows, every):
    z_by_t = collections.defaultdict(list)
    for r in rows:
        z_by_t[int(r["t"])].append(float(r["z"]))
    last = max(z_by_t)
    steps = [1] + list(range(every, last + 1, every))
    lines = [f"### {label}: height over the episode (m)", "", "| step | " + " | ".join(str(t) for t in steps) + " |",
             "|---|" + "---:|" * len(steps)]
    qs = [quartiles(z_by_t[t]) for t in steps]
    lines.append("| median z | " + " | ".join(f"{q[1]:.2f}" for q in qs) + " |")
    lines.append("| quartiles | " + " | ".join(f"{q[0]:.2f}–{q[2]:.2f}" for q in qs) + " |")
    return lines


def run(args):
    if args.every < 1:
        args.parser.error(f"--every {args.every}: must be >= 1")
    for spec in args.evaluations:
        label, sep, folder = spec.partition("=")
        if not sep or not label or not folder:
            args.parser.error(f"{spec}: expected LABEL=EVAL_DIR")
        rows = records.read_records(folder, "steps.csv", COLUMNS)
        if not rows:
            args.parser.error(f"{folder}/steps.csv: no steps (was the evaluation run with --trace?)")
        episodes = len({r["seed"] for r in rows})
        print("\n".join(invalid_table(label, rows, episodes)))
        print()
        print("\n".join(height_table(label, rows, args.every)))
        print()
