#!/usr/bin/env python3
"""Learning curves of runs at matched env-step counts, as a markdown table.

  deploy/compare-curves.py [--at 0.5M,1M,...] [--window 100000] [--plot OUT.png] NAME=CURVE [NAME=CURVE ...]

CURVE is a run folder (its metrics.jsonl), a metrics.jsonl, or a CSV with columns env_steps,
mean_return, success_rate, mean_final_entropy (e.g. docs/reference/multi-room-baseline-curve.csv)
and optionally episodes (rows with 0 are skipped, as metrics.jsonl lines without episodes).
Each cell is the mean over the updates whose env_steps lie within +-window/2 of the point
(training episodes are few per update, so single updates are noisy); '-' where a run has not
got there. --plot also draws the curves (return, success rate, H_mu at episode end against env
steps; each point the same window's mean around an update) into one PNG with gnuplot.
Standard library only (and the gnuplot binary for --plot).
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

FIELDS = ("mean_return", "success_rate", "mean_final_entropy")


def load(path):
    if os.path.isdir(path):
        path = os.path.join(path, "metrics.jsonl")
    rows = []
    with open(path) as f:
        if path.endswith(".csv"):
            for r in csv.DictReader(line for line in f if not line.startswith("#")):
                if float(r.get("episodes") or 1) > 0:  # an update in which no episode ended has no means
                    rows.append({k: float(r[k]) for k in ("env_steps",) + FIELDS})
        else:
            for line in f:
                m = json.loads(line)
                if m.get("episodes", 0) > 0:
                    rows.append({k: float(m[k]) for k in ("env_steps",) + FIELDS})
    return rows


def steps(text):
    text = text.strip().upper()
    scale = {"K": 1e3, "M": 1e6}.get(text[-1:], 1)
    return int(float(text.rstrip("KM")) * scale)


def windowed(rows, window):
    """Each update's env_steps with the mean of the updates within +-window/2 of it."""
    out = []
    for r in rows:
        near = [q for q in rows if abs(q["env_steps"] - r["env_steps"]) <= window / 2]
        out.append((r["env_steps"], *(sum(q[k] for q in near) / len(near) for k in FIELDS)))
    return out


def plot(runs, window, png):
    with tempfile.TemporaryDirectory() as tmp:
        series = []
        for i, (name, rows) in enumerate(runs):
            data = os.path.join(tmp, f"{i}.dat")
            with open(data, "w") as f:
                for point in windowed(rows, window):
                    f.write(" ".join(f"{v:g}" for v in point) + "\n")
            series.append((name.replace('"', "'"), data))
        titles = ("mean episode return", "success rate", "H_μ at episode end")
        script = [f'set terminal pngcairo size 1500,420 font ",10"', f'set output "{png}"',
                  "set termoption noenhanced", "set multiplot layout 1,3", "set grid", "set key bottom right", 'set xlabel "env steps (millions)"']
        for col, title in enumerate(titles, start=2):
            script.append(f'set title "{title} (mean over {window:g} steps)"')
            if col == 3:
                script.append("set key top left")  # success rises to the right: the upper left is free
            if col == 4:
                script.append("set key top right")
            script.append("plot " + ", ".join(f'"{d}" using ($1/1e6):{col} with lines lw 2 title "{n}"' for n, d in series))
        script.append("unset multiplot")
        subprocess.run(["gnuplot"], input="\n".join(script), text=True, check=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--at", default="0.25M,0.5M,1M,1.5M,2M,2.5M,3M,3.5M,4M,5M")
    ap.add_argument("--window", type=int, default=100000)
    ap.add_argument("--plot", metavar="OUT.png", help="also draw the curves into this PNG (gnuplot)")
    ap.add_argument("curves", nargs="+", metavar="NAME=CURVE")
    a = ap.parse_args()
    runs = []
    for c in a.curves:
        name, _, path = c.partition("=")
        if not path:
            sys.exit(f"compare-curves.py: '{c}' is not NAME=CURVE")
        runs.append((name, load(path)))
    print("| env steps | " + " | ".join(f"{n}: return / success / H_mu" for n, _ in runs) + " |")
    print("|---:|" + "---|" * len(runs))
    for point in (steps(p) for p in a.at.split(",")):
        cells = []
        for _, rows in runs:
            near = [r for r in rows if abs(r["env_steps"] - point) <= a.window / 2]
            if not near:
                cells.append("-")
                continue
            mean = {k: sum(r[k] for r in near) / len(near) for k in FIELDS}
            cells.append(f"{mean['mean_return']:.1f} / {mean['success_rate']:.2f} / {mean['mean_final_entropy']:.3f}")
        print(f"| {point / 1e6:g} M | " + " | ".join(cells) + " |")
    if a.plot:
        plot(runs, a.window, a.plot)


if __name__ == "__main__":
    main()
