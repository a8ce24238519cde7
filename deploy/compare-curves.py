#!/usr/bin/env python3
"""Learning curves of runs at matched env-step counts, as a markdown table.

  deploy/compare-curves.py [--at 0.5M,1M,...] [--window 100000] [--plot OUT.png] NAME=CURVE [NAME=CURVE ...]

CURVE is a run folder (its metrics.jsonl), a metrics.jsonl, or a CSV with columns env_steps,
mean_return, success_rate, mean_final_entropy (e.g. docs/reference/multi-room-baseline-curve.csv)
and optionally episodes (rows with 0 are skipped, as metrics.jsonl lines without episodes).
Each cell is the mean over the updates whose env_steps lie within +-window/2 of the point
(training episodes are few per update, so single updates are noisy); '-' where a run has not
got there. --lengths adds the mean training episode length to each cell: the window's env steps
per episode that ended in it, which is how fast the policy finishes once success is near 1 (a
curve without per-update episode counts, as the reference CSV, gives '-'). --plot also draws the
curves (return, success rate, H_mu at episode end against env steps, and the episode length with
--lengths; each point the same window's mean around an update) into one PNG with gnuplot.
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
    """One row per update that saw episodes: env_steps, FIELDS, `episodes` (None where the curve
    has no episode counts) and `steps`, the env steps since the previous line (which may have seen
    no episode; None for the first line, whose update's size is not known). A run resumed from a
    checkpoint writes the updates after it again: the last line of each update is kept."""
    if os.path.isdir(path):
        path = os.path.join(path, "metrics.jsonl")
    with open(path) as f:
        if path.endswith(".csv"):
            lines = list(csv.DictReader(line for line in f if not line.startswith("#")))
        else:
            lines = [json.loads(line) for line in f if line.strip()]
    if all("update" in m for m in lines):
        lines = sorted({int(m["update"]): m for m in lines}.values(), key=lambda m: int(m["update"]))
    rows, previous = [], None
    for m in lines:
        env_steps = float(m["env_steps"])
        episodes = float(m["episodes"]) if m.get("episodes") not in (None, "") else None
        if episodes == 0:  # an update in which no episode ended has no means; its steps go to the next row
            previous = env_steps if previous is None else previous
            continue
        since, previous = (None if previous is None else env_steps - previous), env_steps
        row = {k: float(m[k]) for k in ("env_steps",) + FIELDS}
        row["episodes"], row["steps"] = episodes, since
        rows.append(row)
    return rows


def episode_length(near):
    """Env steps per episode over a window's updates, or None without episode counts."""
    if any(r["episodes"] is None for r in near):
        return None
    counted = [r for r in near if r["steps"] is not None]
    return sum(r["steps"] for r in counted) / sum(r["episodes"] for r in counted) if counted else None


def steps(text):
    text = text.strip().upper()
    scale = {"K": 1e3, "M": 1e6}.get(text[-1:], 1)
    return int(float(text.rstrip("KM")) * scale)


def windowed(rows, window):
    """Each update's env_steps with the mean of the updates within +-window/2 of it."""
    out = []
    for r in rows:
        near = [q for q in rows if abs(q["env_steps"] - r["env_steps"]) <= window / 2]
        length = episode_length(near)
        out.append((r["env_steps"], *(sum(q[k] for q in near) / len(near) for k in FIELDS),
                    float("nan") if length is None else length))
    return out


def plot(runs, window, png, lengths):
    with tempfile.TemporaryDirectory() as tmp:
        series = []
        for i, (name, rows) in enumerate(runs):
            data = os.path.join(tmp, f"{i}.dat")
            with open(data, "w") as f:
                for point in windowed(rows, window):
                    f.write(" ".join(f"{v:g}" for v in point) + "\n")
            series.append((name.replace('"', "'"), data))
        titles = ("mean episode return", "success rate", "H_μ at episode end") + (("episode length (env steps)",) if lengths else ())
        script = [f'set terminal pngcairo size {500 * len(titles)},420 font ",10"', f'set output "{png}"',
                  "set termoption noenhanced", f"set multiplot layout 1,{len(titles)}", "set grid", "set key bottom right", 'set xlabel "env steps (millions)"']
        for col, title in enumerate(titles, start=2):
            script.append(f'set title "{title} (mean over {window:g} steps)"')
            if col == 3:
                script.append("set key top left")  # success rises to the right: the upper left is free
            if col in (4, 5):
                script.append("set key top right")  # entropy and length fall to the right
            script.append("plot " + ", ".join(f'"{d}" using ($1/1e6):{col} with lines lw 2 title "{n}"' for n, d in series))
        script.append("unset multiplot")
        subprocess.run(["gnuplot"], input="\n".join(script), text=True, check=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--at", default="0.25M,0.5M,1M,1.5M,2M,2.5M,3M,3.5M,4M,5M")
    ap.add_argument("--window", type=int, default=100000)
    ap.add_argument("--plot", metavar="OUT.png", help="also draw the curves into this PNG (gnuplot)")
    ap.add_argument("--lengths", action="store_true", help="also the mean training episode length")
    ap.add_argument("curves", nargs="+", metavar="NAME=CURVE")
    a = ap.parse_args()
    runs = []
    for c in a.curves:
        name, _, path = c.partition("=")
        if not path:
            sys.exit(f"compare-curves.py: '{c}' is not NAME=CURVE")
        runs.append((name, load(path)))
    what = "return / success / H_mu" + (" / episode length" if a.lengths else "")
    print("| env steps | " + " | ".join(f"{n}: {what}" for n, _ in runs) + " |")
    print("|---:|" + "---|" * len(runs))
    for point in (steps(p) for p in a.at.split(",")):
        cells = []
        for _, rows in runs:
            near = [r for r in rows if abs(r["env_steps"] - point) <= a.window / 2]
            if not near:
                cells.append("-")
                continue
            mean = {k: sum(r[k] for r in near) / len(near) for k in FIELDS}
            cell = f"{mean['mean_return']:.1f} / {mean['success_rate']:.2f} / {mean['mean_final_entropy']:.3f}"
            if a.lengths:
                length = episode_length(near)
                cell += " / -" if length is None else f" / {length:.1f}"
            cells.append(cell)
        print(f"| {point / 1e6:g} M | " + " | ".join(cells) + " |")
    if a.plot:
        plot(runs, a.window, a.plot, a.lengths)


if __name__ == "__main__":
    main()
