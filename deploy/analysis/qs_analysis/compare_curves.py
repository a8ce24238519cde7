"""Learning curves of runs at matched env-step counts, as a markdown table; with --plot, the
curves drawn too (the one plotter of metrics.jsonl).

CURVE is a run folder (its metrics.jsonl), a metrics.jsonl, or a CSV with columns env_steps,
mean_return, success_rate, mean_final_entropy (e.g. docs/reference/multi-room-baseline-curve.csv)
and optionally update and episodes (rows with 0 are skipped, as metrics.jsonl lines in whose
update no episode ended). Each cell is the mean over the updates whose env_steps lie within
+-window/2 of the point (training episodes are few per update, so single updates are noisy); '-'
where a run has not got there. --lengths adds the mean training episode length to each cell: the
window's env steps per episode that ended in it, which is how fast the policy finishes once
success is near 1 (a curve without per-update episode counts, as the reference CSV, gives '-').
--plot also draws the curves (return, success rate, H_mu at episode end against env steps, and
the episode length with --lengths; each point the same window's mean around an update) into one
PNG with gnuplot; one NAME=CURVE plots one run. --baseline adds a qs-eval evaluation's success
rate at the end of the budget and residual H_mu as dashed levels (e.g. greedy and random on the
same worlds: models/baselines/eval/greedy-multi-room).
"""
import os
import subprocess
import tempfile

from . import records
from .errors import InputError

NAME = "compare-curves"
SUMMARY = "learning curves at matched env steps (markdown), and their plot"
FIELDS = ("mean_return", "success_rate", "mean_final_entropy")


def add_arguments(ap):
    ap.add_argument("--at", default="0.25M,0.5M,1M,1.5M,2M,2.5M,3M,3.5M,4M,5M",
                    help="the env-step points of the table (K and M suffixes; default %(default)s)")
    ap.add_argument("--window", type=int, default=100000, help="env steps each mean is over (default %(default)s)")
    ap.add_argument("--plot", metavar="OUT.png", help="also draw the curves into this PNG (gnuplot)")
    ap.add_argument("--lengths", action="store_true", help="also the mean training episode length")
    ap.add_argument("--baseline", action="append", default=[], metavar="EVAL_DIR",
                    help="with --plot: a qs-eval evaluation's levels (its summary.json), dashed; may be repeated")
    ap.add_argument("curves", nargs="+", metavar="NAME=CURVE")


def _lines(path):
    """The curve's lines as flat dicts: env_steps, FIELDS, episodes (absent where the curve has
    no counts) and update (absent where the curve has no update numbers)."""
    if path.endswith(".csv"):
        lines = []
        for n, row in records.read_csv(path):
            where = f"{path}:{n}"
            missing = [k for k in ("env_steps",) + FIELDS if k not in row]
            if missing:
                raise InputError(f"{path}: no column {', '.join(missing)}")
            line = {"env_steps": records.number(row["env_steps"], where, "env_steps")}
            if row.get("episodes") not in (None, ""):
                line["episodes"] = records.number(row["episodes"], where, "episodes")
            if line.get("episodes") != 0:  # an update in which no episode ended has no means to read
                line.update({k: records.number(row[k], where, k) for k in FIELDS})
            if row.get("update") not in (None, ""):
                line["update"] = records.integer(row["update"], where, "update")
            lines.append(line)
        return lines
    lines = []
    for m in records.read_metrics(path):  # the curve's fields are in each line's EpisodeStats
        e = m["episodes"]
        line = {"env_steps": m["env_steps"], "episodes": e["episodes"], **{k: e[k] for k in FIELDS}}
        if "update" in m:
            line["update"] = m["update"]
        lines.append(line)
    return lines


def load(path):
    """One row per update that saw episodes: env_steps, FIELDS, `episodes` (None where the curve
    has no episode counts) and `steps`, the env steps since the previous line (which may have seen
    no episode; None for the first line, whose update's size is not known). A run resumed from a
    checkpoint writes the updates after it again: the last line of each update is kept."""
    if os.path.isdir(path):
        path = os.path.join(path, "metrics.jsonl")
    lines = _lines(path)
    if all("update" in m for m in lines):
        lines = sorted({m["update"]: m for m in lines}.values(), key=lambda m: m["update"])
    rows, previous = [], None
    for m in lines:
        env_steps = float(m["env_steps"])
        episodes = float(m["episodes"]) if "episodes" in m else None
        if episodes == 0:  # an update in which no episode ended has no means; its steps go to the next row
            previous = env_steps if previous is None else previous
            continue
        since, previous = (None if previous is None else env_steps - previous), env_steps
        row = {k: float(m[k]) for k in FIELDS}
        row["env_steps"], row["episodes"], row["steps"] = env_steps, episodes, since
        rows.append(row)
    return rows


def episode_length(near):
    """Env steps per episode over a window's updates, or None without episode counts."""
    if any(r["episodes"] is None for r in near):
        return None
    counted = [r for r in near if r["steps"] is not None]
    return sum(r["steps"] for r in counted) / sum(r["episodes"] for r in counted) if counted else None


def steps(text):
    """An env-step count as --at gives it: 250000, 250K, 0.25M."""
    text = text.strip().upper()
    scale = {"K": 1e3, "M": 1e6}.get(text[-1:], 1)
    try:
        return int(float(text.rstrip("KM")) * scale)
    except ValueError:
        raise InputError(f"--at: '{text}' is not an env-step count (e.g. 250000, 250K, 0.25M)") from None


def windowed(rows, window):
    """Each update's env_steps with the mean of the updates within +-window/2 of it."""
    out = []
    for r in rows:
        near = [q for q in rows if abs(q["env_steps"] - r["env_steps"]) <= window / 2]
        length = episode_length(near)
        out.append((r["env_steps"], *(sum(q[k] for q in near) / len(near) for k in FIELDS),
                    float("nan") if length is None else length))
    return out


def baseline_levels(eval_dir):
    """(label, success rate at the end of the budget, residual H_mu mean) of an evaluation."""
    s = records.read_summary(os.path.join(eval_dir, "summary.json"))
    label = f"{os.path.basename(os.path.normpath(eval_dir))} (qs-eval, {s['budget']} steps)"
    return label.replace('"', "'"), s["success_rate_end"], s["residual_entropy"]["mean"]


def plot(runs, window, png, lengths, baselines=()):
    with tempfile.TemporaryDirectory() as tmp:
        series = []
        for i, (name, rows) in enumerate(runs):
            data = os.path.join(tmp, f"{i}.dat")
            with open(data, "w") as f:
                for point in windowed(rows, window):
                    f.write(" ".join(f"{v:g}" for v in point) + "\n")
            series.append((name.replace('"', "'"), data))
        titles = ("mean episode return", "success rate", "H_μ at episode end") + (("episode length (env steps)",) if lengths else ())
        # The panels (by their data column) a baseline has a level in: success rate, residual H_mu.
        levels = {3: [(label, s) for label, s, _ in baselines],
                  4: [(label, h) for label, _, h in baselines if h is not None]}
        script = [f'set terminal pngcairo size {500 * len(titles)},420 font ",10"', f'set output "{png}"',
                  "set termoption noenhanced", f"set multiplot layout 1,{len(titles)}", "set grid", "set key bottom right", 'set xlabel "env steps (millions)"']
        for col, title in enumerate(titles, start=2):
            script.append(f'set title "{title} (mean over {window:g} steps)"')
            if col == 3:
                script.append("set key top left")  # success rises to the right: the upper left is free
            if col in (4, 5):
                script.append("set key top right")  # entropy and length fall to the right
            curves = [f'"{d}" using ($1/1e6):{col} with lines lw 2 title "{n}"' for n, d in series]
            dashed = [f'{v:g} with lines dt 2 title "{label}"' for label, v in levels.get(col, [])]
            script.append("plot " + ", ".join(curves + dashed))
        script.append("unset multiplot")
        try:
            subprocess.run(["gnuplot"], input="\n".join(script), text=True, check=True)
        except FileNotFoundError:
            raise InputError("--plot: gnuplot is not installed (deploy/setup.sh installs it)") from None
        except subprocess.CalledProcessError as e:
            raise InputError(f"--plot: gnuplot failed (exit {e.returncode}) drawing {png}") from None


def run(a):
    if a.baseline and not a.plot:
        a.parser.error("--baseline draws levels into the plot: give --plot OUT.png too")
    runs = []
    for c in a.curves:
        name, _, path = c.partition("=")
        if not path:
            raise InputError(f"'{c}' is not NAME=CURVE")
        runs.append((name, load(path)))
    points = [steps(p) for p in a.at.split(",")]
    baselines = [baseline_levels(b) for b in a.baseline]
    what = "return / success / H_mu" + (" / episode length" if a.lengths else "")
    print("| env steps | " + " | ".join(f"{n}: {what}" for n, _ in runs) + " |")
    print("|---:|" + "---|" * len(runs))
    for point in points:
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
        plot(runs, a.window, a.plot, a.lengths, baselines)
