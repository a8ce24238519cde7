#!/usr/bin/env python3
"""The failure analysis table (thesis §5.2) from evaluation folders: of each evaluation's failed
episodes, how many got stuck, oscillated, left a room unexplored, or none of these (an episode may
be in several categories). Read from qs-eval's episodes.csv (or .csv.gz) and behaviour.csv, whose
criteria docs/evaluation.md defines; prints a markdown table.

  deploy/failure-table.py LABEL=EVAL_DIR [LABEL=EVAL_DIR ...]

LABEL is the row's first cells, e.g. "multi-room | multi-room, sampled". Standard library only.
"""
import sys

from eval_records import read_records


def main():
    if len(sys.argv) < 2 or any("=" not in a for a in sys.argv[1:]):
        sys.exit("usage: " + next(line.strip() for line in __doc__.splitlines() if "failure-table.py LABEL" in line))
    print("| scenario | policy, mode | failed of N | stuck | oscillating | room unexplored | none of these |")
    print("|---|---|---:|---:|---:|---:|---:|")
    for arg in sys.argv[1:]:
        label, path = arg.split("=", 1)
        episodes = read_records(path, "episodes.csv", "failure-table")
        behaviour = {r["seed"]: r for r in read_records(path, "behaviour.csv", "failure-table")}
        failed = [behaviour[e["seed"]] for e in episodes if e["success"] == "0"]
        stuck = sum(b["stuck"] == "1" for b in failed)
        oscillating = sum(b["oscillating"] == "1" for b in failed)
        unexplored = sum(b["rooms_unexplored"] != "0" for b in failed)
        none = sum(b["stuck"] == "0" and b["oscillating"] == "0" and b["rooms_unexplored"] == "0" for b in failed)
        cells = [f"{len(failed)} of {len(episodes)}"] + ([str(n) for n in (stuck, oscillating, unexplored, none)]
                                                         if failed else ["—"] * 4)
        print(f"| {label} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
