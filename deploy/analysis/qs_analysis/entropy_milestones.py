"""Where an evaluation's steps go: for each evaluation folder, the median step at which H_mu first
fell below each threshold, and how many of its episodes got there; the last column is the median
length of the endgame, from the second-lowest threshold to the lowest, over the episodes that
reached both. Read from qs-eval's episodes.csv (or .csv.gz), whose h_t is H_mu after step t
(docs/evaluation.md); the lowest threshold is normally the success level beta, so that its cell is
the median of qs-eval's success_step. Prints a markdown table.
"""
import statistics

from . import records

NAME = "entropy-milestones"
SUMMARY = "the median step at which H_mu first fell below each threshold, per evaluation"


def add_arguments(ap):
    ap.add_argument("--thresholds", default="0.4,0.2,0.1,0.05", help="H_mu levels (default %(default)s)")
    ap.add_argument("evaluations", nargs="+", metavar="LABEL=EVAL_DIR")


def first_below(episode, threshold):
    """The first step t with h_t < threshold, or None."""
    t = 0
    while f"h_{t}" in episode:
        if float(episode[f"h_{t}"]) < threshold:
            return t
        t += 1
    return None


def median_cell(steps, n):
    return f"{statistics.median(steps):g} ({len(steps)} of {n})" if steps else f"— (0 of {n})"


def run(args):
    try:
        thresholds = sorted((float(x) for x in args.thresholds.split(",")), reverse=True)
    except ValueError:
        args.parser.error(f"--thresholds {args.thresholds}: not a list of numbers")
    if len(thresholds) < 2 or any(not 0 < x < 1 for x in thresholds) or len(set(thresholds)) < len(thresholds):
        args.parser.error(f"--thresholds {args.thresholds}: give two or more distinct values between 0 and 1")
    if any("=" not in a for a in args.evaluations):
        args.parser.error("each evaluation is LABEL=EVAL_DIR")
    low, second = thresholds[-1], thresholds[-2]
    evaluations = [(label, records.read_records(path, "episodes.csv", ("h_0",)))
                   for label, path in (a.split("=", 1) for a in args.evaluations)]
    print("| evaluation | " + " | ".join(f"H_μ < {x:g}: median step" for x in thresholds)
          + f" | {second:g} → {low:g}: median steps |")
    print("|---|" + "---:|" * (len(thresholds) + 1))
    for label, episodes in evaluations:
        reached = [[first_below(e, x) for x in thresholds] for e in episodes]
        cells = [median_cell([r[i] for r in reached if r[i] is not None], len(episodes)) for i in range(len(thresholds))]
        endgame = [r[-1] - r[-2] for r in reached if r[-1] is not None and r[-2] is not None]
        cells.append(median_cell(endgame, len(episodes)))
        print(f"| {label} | " + " | ".join(cells) + " |")
