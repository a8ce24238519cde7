"""The failure analysis table (thesis §5.2) from evaluation folders: of each evaluation's failed
episodes, how many got stuck, oscillated, left a room unexplored, or none of these (an episode may
be in several categories). Read from qs-eval's episodes.csv (or .csv.gz) and behaviour.csv, whose
criteria docs/evaluation.md defines; prints a markdown table.

LABEL is the row's first cells, e.g. "multi-room | multi-room, sampled".
"""
from . import records
from .errors import InputError

NAME = "failure-table"
SUMMARY = "the failure analysis table (stuck, oscillating, room unexplored) of evaluations"


def add_arguments(ap):
    ap.add_argument("evaluations", nargs="+", metavar="LABEL=EVAL_DIR")


def run(a):
    if any("=" not in e for e in a.evaluations):
        a.parser.error("each evaluation is LABEL=EVAL_DIR")
    rows = []
    for arg in a.evaluations:  # every folder read before the table begins: an error leaves no half table
        label, path = arg.split("=", 1)
        episodes = records.read_records(path, "episodes.csv", ("seed", "success"))
        behaviour = {r["seed"]: r for r in records.read_records(path, "behaviour.csv",
                                                                ("seed", "stuck", "oscillating", "rooms_unexplored"))}
        missing = [e["seed"] for e in episodes if e["success"] == "0" and e["seed"] not in behaviour]
        if missing:
            raise InputError(f"{path}/behaviour.csv has no row for seed {missing[0]} of episodes.csv")
        failed = [behaviour[e["seed"]] for e in episodes if e["success"] == "0"]
        stuck = sum(b["stuck"] == "1" for b in failed)
        oscillating = sum(b["oscillating"] == "1" for b in failed)
        unexplored = sum(b["rooms_unexplored"] != "0" for b in failed)
        none = sum(b["stuck"] == "0" and b["oscillating"] == "0" and b["rooms_unexplored"] == "0" for b in failed)
        cells = [f"{len(failed)} of {len(episodes)}"] + ([str(n) for n in (stuck, oscillating, unexplored, none)]
                                                         if failed else ["—"] * 4)
        rows.append(f"| {label} | " + " | ".join(cells) + " |")
    print("| scenario | policy, mode | failed of N | stuck | oscillating | room unexplored | none of these |")
    print("|---|---|---:|---:|---:|---:|---:|")
    print("\n".join(rows))
