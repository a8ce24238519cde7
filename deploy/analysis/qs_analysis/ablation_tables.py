"""Writes the ablation study's tables (the thesis's Tables 5.2-5.5 layout, the thesis beside ours)
and checks its three qualitative findings, each with a one-sided test, from a campaign's results.

The study folder is what deploy/workflows/campaign.sh wrote: <row>/eval/<row>-<budget>-<mode>-multi-room/
(qs-eval's summary.json and episodes.csv) for each row, and compare-<mode>/tests.csv (every row
against the full policy). A study trained with --seeds has each training seed's run in
<row>/seed-S/ and the seeds' evaluations pooled in <row>/eval/: the tables and tests are the
pooled ones, and a table of each seed's row follows, to show the spread that comes from seeds. Rows are named as the presets in deploy/configs/ablations/. The
findings' tests that are not against the full policy (depth against each other ablation; the full
policy's invalid actions against each entropy-map ablation's) are run with `qs-eval compare`, the
one implementation of the tests, into a temporary folder. Writes FILE (default
<study>/README.md) whole, and prints where. The thesis's figures are read from this repository's
docs/reference/.
"""
import glob
import math
import os
import subprocess
import tempfile

from . import records
from .errors import InputError
from .fmt import mean_std, thesis_mean_std

NAME = "ablation-tables"
SUMMARY = "the ablation study's tables (thesis Tables 5.2-5.5) and its findings, tested"
MODES = ("sampled", "argmax")
# Preset name -> (thesis method name, row label); Table 5.2 is the observation rows, 5.4 the reward rows.
ROWS = {
    "full": ("rl", "full policy"),
    "no-local-map": ("ablate-local-map", "local entropy map removed"),
    "no-entropy-maps": ("ablate-entropy-maps", "both entropy maps removed"),
    "no-depth": ("ablate-depth", "depth image removed"),
    "no-action-vector": ("ablate-action-vector", "action vector removed"),
    "no-time-penalty": ("ablate-time-penalty", "time penalty removed"),
    "no-collision-penalty": ("ablate-collision-penalty", "collision penalty removed"),
}
OBSERVATION = ["full", "no-local-map", "no-entropy-maps", "no-depth", "no-action-vector"]
REWARD = ["full", "no-time-penalty", "no-collision-penalty"]
ENTROPY_MAP_ROWS = ["no-local-map", "no-entropy-maps"]
TEST_COLUMNS = ("success_p", "steps_to_success_p", "residual_entropy_p", "invalid_actions_p")
ALPHA = 0.05


def add_arguments(ap):
    ap.add_argument("--study", default="models/ablations", help="the campaign's results folder (default %(default)s)")
    ap.add_argument("--bin", default="build/release/bin", help="where qs-eval is (default %(default)s)")
    ap.add_argument("--out", default=None, metavar="FILE", help="the file to write (default STUDY/README.md)")


def read_tests(path):
    """qs-eval compare's tests.csv: [(method, {column_p: p})], one per row after the reference."""
    out = []
    for n, r in records.read_csv(path):
        if "method" not in r:
            raise InputError(f"{path}: no column method")
        out.append((r["method"], {k: records.number(v, f"{path}:{n}", k) for k, v in r.items() if k.endswith("_p")}))
    return out


def eval_dir(study, row, mode):
    hits = sorted(glob.glob(os.path.join(study, row, "eval", f"{row}-*-{mode}-multi-room")))
    return hits[0] if hits else None


def seed_dirs(study, row, mode):
    """[(seed, eval folder)] of a row trained with --seeds, in seed order; [] for a single run."""
    out = []
    for d in glob.glob(os.path.join(study, row, "seed-*", "eval", f"{row}-s*-*-{mode}-multi-room")):
        seed = os.path.basename(os.path.dirname(os.path.dirname(d)))[len("seed-"):]
        if seed.isdigit():
            out.append((int(seed), d))
    return sorted(out)


def p_text(p):
    if math.isnan(p):
        return "n/a"  # a test without data: no successes to compare steps of
    text = f"{p:.3g}" if p >= 1e-3 else f"{p:.2e}"
    return f"**{text}**" if p >= ALPHA else text  # bold: not significant, as the thesis marks them


class Compare:
    """One-sided tests through `qs-eval compare REF OTHER`: H1 is that OTHER is worse than REF."""

    def __init__(self, binary, tmp):
        self.binary, self.tmp, self.n = binary, tmp, 0

    def worse(self, ref_dir, other_dir):
        self.n += 1
        out = os.path.join(self.tmp, str(self.n))
        cmd = [self.binary, "compare", ref_dir, other_dir, "--out", out, "--no-plots"]
        try:
            subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        except FileNotFoundError:
            raise InputError(f"{self.binary} does not exist (--bin: where qs-eval is)") from None
        except subprocess.CalledProcessError as e:
            raise InputError(f"{' '.join(cmd)} failed (exit {e.returncode})") from None
        rows = read_tests(os.path.join(out, "tests.csv"))
        if not rows:
            raise InputError(f"{' '.join(cmd)} wrote no test row")
        return rows[0][1]


def metrics_table(summaries, thesis, rows):
    lines = ["| row | mode | success t=256 / t=512 | steps to success | residual H_μ | invalid actions | "
             "thesis (10 M) t=256 / t=512 | thesis steps | thesis residual | thesis invalid |",
             "|---|---|---|---:|---:|---:|---|---:|---:|---:|"]
    for mode in MODES:
        for row in rows:
            s = summaries.get((row, mode))
            t = thesis[ROWS[row][0]]
            ours = ("not trained yet | | | |" if s is None else
                    f"{s['success_rate_mid']:.2f} / {s['success_rate_end']:.2f} | "
                    f"{mean_std(s['steps_to_success'], 1)} | {mean_std(s['residual_entropy'], 4, 'episode')} | "
                    f"{mean_std(s['invalid_actions'], 1, 'episode')} |")
            theirs = (f"{t['success_t256']} / {t['success_t512']} | {thesis_mean_std(t, 'steps_to_success')} | "
                      f"{thesis_mean_std(t, 'residual_entropy')} | {thesis_mean_std(t, 'invalid_actions')} |"
                      if mode == "sampled" else "| | | |")
            lines.append(f"| {ROWS[row][1]} | {mode} | {ours} {theirs}")
    return "\n".join(lines)


def seeds_table(per_seed, rows):
    """Each training seed's row (a study trained with --seeds): the spread the pooled rows hide."""
    lines = ["| row | mode | seed | success t=256 / t=512 | steps to success | residual H_μ | invalid actions |",
             "|---|---|---:|---|---:|---:|---:|"]
    for mode in MODES:
        for row in rows:
            for seed, s in per_seed.get((row, mode), []):
                lines.append(f"| {ROWS[row][1]} | {mode} | {seed} | {s['success_rate_mid']:.2f} / "
                             f"{s['success_rate_end']:.2f} | {mean_std(s['steps_to_success'], 1)} | "
                             f"{mean_std(s['residual_entropy'], 4, 'episode')} | "
                             f"{mean_std(s['invalid_actions'], 1, 'episode')} |")
    return "\n".join(lines)


def training_folders(study, row):
    """[(seed or None, folder)] of a row's trainings: <row>/seed-S/ of a study trained with
    --seeds, in seed order, else <row>/ itself; those with a metrics.jsonl."""
    out = []
    for d in glob.glob(os.path.join(study, row, "seed-*")):
        seed = os.path.basename(d)[len("seed-"):]
        if seed.isdigit() and os.path.exists(os.path.join(d, "metrics.jsonl")):
            out.append((int(seed), d))
    if not out and os.path.exists(os.path.join(study, row, "metrics.jsonl")):
        out.append((None, os.path.join(study, row)))
    return sorted(out, key=lambda x: x[0] or 0)


def cost_table(study, rows):
    """Each training's env steps and wall-clock (its metrics.jsonl, summed over the pieces it ran
    in), and the study's total; None when no row has a curve."""
    lines = ["| row | seed | env steps | training wall-clock (min) | env steps/s |", "|---|---:|---:|---:|---:|"]
    steps_total = wall_total = 0.0
    for row in rows:
        for seed, d in training_folders(study, row):
            path = os.path.join(d, "metrics.jsonl")
            curve = records.read_metrics(path)
            if not curve:
                continue
            steps, wall = curve[-1]["env_steps"], records.training_wall_s(curve, path)
            steps_total += steps
            wall_total += wall
            rate = f"{steps / wall:.0f}" if wall > 0 else "—"
            lines.append(f"| {ROWS[row][1]} | {'—' if seed is None else seed} | {steps:,} | {wall / 60:.1f} | {rate} |")
    if len(lines) == 2:
        return None
    lines.append(f"| **all** | | {steps_total:,.0f} | **{wall_total / 60:.1f}** ({wall_total / 3600:.1f} h) | |")
    return "\n".join(lines)


def tests_table(tests, thesis_tests, rows):
    lines = ["| row | mode | success p (binomial) | steps to success p (MWU) | residual H_μ p (MWU) | "
             "invalid actions p (MWU) | thesis: success, steps, residual, invalid |",
             "|---|---|---:|---:|---:|---:|---|"]
    for mode in MODES:
        for row in rows[1:]:
            p = tests.get((row, mode))
            t = thesis_tests[ROWS[row][0]]
            theirs = ", ".join(p_text(float(t[k])) for k in TEST_COLUMNS) if mode == "sampled" else ""
            ours = ("not trained yet | | | |" if p is None else " | ".join(p_text(p[k]) for k in TEST_COLUMNS) + " |")
            lines.append(f"| {ROWS[row][1]} | {mode} | {ours} {theirs} |")
    return "\n".join(lines)


def seed_range(per_seed, row, mode, figure, digits):
    """", seeds a–b": the range over a row's training seeds of one figure (a rate, or a statistic's
    mean); "" for a row of one run."""
    values = []
    for _, s in per_seed.get((row, mode), []):
        v = s[figure]["mean"] if isinstance(s[figure], dict) else s[figure]
        if v is not None and not (isinstance(v, float) and math.isnan(v)):
            values.append(v)
    return f", seeds {min(values):.{digits}f}–{max(values):.{digits}f}" if values else ""


def findings(summaries, tests, dirs, compare, mode, per_seed):
    """The thesis's three qualitative findings at this budget, each as (finding, holds, evidence);
    where the rows have training seeds, the evidence shows each figure's range over the seeds."""
    have = [r for r in ROWS if r != "full" and (r, mode) in summaries]
    out = []
    # 1. The depth ablation is the worst on success and residual entropy: depth is tested against
    #    every other ablation (H1: depth worse), on both columns.
    if "no-depth" in have:
        parts, holds = [], True
        for other in have:
            if other == "no-depth":
                continue
            p = compare.worse(dirs[(other, mode)], dirs[("no-depth", mode)])
            ok = p["success_p"] < ALPHA and p["residual_entropy_p"] < ALPHA
            holds = holds and ok
            parts.append(f"against {other}: success p = {p_text(p['success_p'])}, "
                         f"residual p = {p_text(p['residual_entropy_p'])}")
        if per_seed:
            parts.append(f"success at t=512{seed_range(per_seed, 'no-depth', mode, 'success_rate_end', 2)} for no-depth, "
                         + ", ".join(f"{r}{seed_range(per_seed, r, mode, 'success_rate_end', 2)}"
                                     for r in have if r != "no-depth"))
        out.append(("the depth ablation is the worst on success and on residual entropy", holds, "; ".join(parts)))
    # 2. Every ablation needs more steps to success than the full policy (MWU, p < 0.05); without
    #    an evaluated ablation there is nothing to decide, and the finding is left out.
    if not have:
        return out
    parts, holds = [], True
    for row in have:
        p = tests[(row, mode)]["steps_to_success_p"]
        holds = holds and p < ALPHA  # False for nan: without successes there is no evidence
        n = summaries[(row, mode)]["steps_to_success"]
        steps = (f"{n['mean']:.1f} steps, {n['n']} success{'es' if n['n'] != 1 else ''}" if n["n"] else "no successes")
        parts.append(f"{row}: p = {p_text(p)} ({steps}{seed_range(per_seed, row, mode, 'steps_to_success', 1)})")
    if per_seed:
        full_steps = summaries[("full", mode)]["steps_to_success"]["mean"]
        parts.append(f"full policy: {full_steps:.1f} steps{seed_range(per_seed, 'full', mode, 'steps_to_success', 1)}")
    out.append(("every ablation needs more steps to success than the full policy", holds, "; ".join(parts)))
    # 3. The entropy-map ablations take fewer invalid actions than the full policy: H1 is that the
    #    full policy takes more, so the full policy is the "worse" one in the test.
    parts, holds = [], True
    for row in [r for r in ENTROPY_MAP_ROWS if r in have]:
        p = compare.worse(dirs[(row, mode)], dirs[("full", mode)])["invalid_actions_p"]
        holds = holds and p < ALPHA
        parts.append(f"{row}: {summaries[(row, mode)]['invalid_actions']['mean']:.1f}"
                     f"{seed_range(per_seed, row, mode, 'invalid_actions', 1)} against "
                     f"{summaries[('full', mode)]['invalid_actions']['mean']:.1f}"
                     f"{seed_range(per_seed, 'full', mode, 'invalid_actions', 1)}, p = {p_text(p)}")
    if parts:
        out.append(("the entropy-map ablations take fewer invalid actions than the full policy", holds,
                    "; ".join(parts)))
    return out


def run(a):
    out = a.out or os.path.join(a.study, "README.md")
    thesis = {r["method"]: r for r in records.read_thesis(records.THESIS_RESULTS) if r["table"] in ("5.2", "5.4")}
    thesis_tests = {r["method"]: r for r in records.read_thesis(records.THESIS_TESTS)}

    summaries, dirs, tests, per_seed = {}, {}, {}, {}
    for mode in MODES:
        for row in ROWS:
            d = eval_dir(a.study, row, mode)
            if d:
                dirs[(row, mode)] = d
                summaries[(row, mode)] = records.read_summary(os.path.join(d, "summary.json"))
            seeds = [(seed, records.read_summary(os.path.join(sd, "summary.json")))
                     for seed, sd in seed_dirs(a.study, row, mode)]
            if seeds:
                per_seed[(row, mode)] = seeds
        path = os.path.join(a.study, f"compare-{mode}", "tests.csv")
        if os.path.exists(path):
            for method, p in read_tests(path):
                row = next((n for n in ROWS if (n, mode) in summaries and summaries[(n, mode)]["method"] == method),
                           None)
                if row:
                    tests[(row, mode)] = p
    if ("full", "sampled") not in summaries:
        raise InputError(f"{a.study}/full/eval has no sampled multi-room evaluation")
    for key in summaries:
        if key[0] != "full" and key not in tests:
            raise InputError(f"{a.study}/compare-{key[1]}/tests.csv has no row for {key[0]}; "
                             "run the campaign again to redo the comparison")

    # eval/<row>-<budget>-<mode>-multi-room: the budget label the campaign gave (e.g. 1M)
    budget = os.path.basename(dirs[("full", "sampled")])[len("full-"):-len("-sampled-multi-room")]
    text = [
        "# The ablation study at a matched budget (generated)",
        "",
        "Written by `deploy/analysis/qs-analysis ablation-tables` from this folder's evaluations; do not edit by hand.",
        f"Every row was trained for the same budget ({budget} env steps) on multi-room and evaluated on "
        "the 200 evaluation worlds (seeds 1–200, 512 steps); the thesis's rows are its 10 M-step policies. "
        "Tests are one-sided (H1: the ablation is worse than the full policy); **bold**: not significant at 0.05. "
        "The sampled policy is the headline (docs/results.md says why); the thesis's figures are beside it.",
        "",
        "## Observation ablations (Table 5.2)",
        "",
        metrics_table(summaries, thesis, OBSERVATION),
        "",
        "## Their tests against the full policy (Table 5.3)",
        "",
        tests_table(tests, thesis_tests, OBSERVATION),
        "",
        "## Reward ablations (Table 5.4)",
        "",
        metrics_table(summaries, thesis, REWARD),
        "",
        "## Their tests against the full policy (Table 5.5)",
        "",
        tests_table(tests, thesis_tests, REWARD),
        "",
    ]
    if per_seed:
        n = sorted({len(v) for v in per_seed.values()})
        text += [
            "## Each training seed's row",
            "",
            f"Rows trained with {' or '.join(map(str, n))} seeds: the tables above pool the seeds' evaluations "
            "(every seed played the same evaluation worlds); these are the seeds one by one.",
            "",
            seeds_table(per_seed, list(ROWS)),
            "",
        ]
    cost = cost_table(a.study, list(ROWS))
    if cost:
        text += [
            "## Cost",
            "",
            "Each training's env steps and wall-clock, from its metrics.jsonl (the learner's clock, summed "
            "over the sessions a training ran in; time it was stopped counts), on the machine it ran on; "
            "evaluation is not included.",
            "",
            cost,
            "",
        ]
    text += [
        "## The thesis's findings at this budget",
        "",
    ]
    decided = []
    with tempfile.TemporaryDirectory() as tmp:
        compare = Compare(os.path.join(a.bin, "qs-eval"), tmp)
        for mode in MODES:
            if ("full", mode) not in summaries:
                continue
            for finding, holds, evidence in findings(summaries, tests, dirs, compare, mode, per_seed):
                decided.append(f"| {mode} | {finding} | {'yes' if holds else '**no**'} | {evidence} |")
    if decided:
        text += ["| mode | finding | holds | evidence (one-sided tests) |", "|---|---|---|---|"] + decided
    else:
        text.append("None decided yet: each compares ablations with the full policy, and no ablation row is evaluated.")
    missing = [r for r in ROWS if (r, "sampled") not in summaries]
    if missing:
        text += ["", "Rows not trained yet: " + ", ".join(missing) + "."]
    # A row whose campaign has trained some of its seeds: in the seeds' table, not yet pooled.
    partial = [f"{r} (seed{'s' if len(per_seed[(r, 'sampled')]) > 1 else ''} "
               f"{', '.join(str(seed) for seed, _ in per_seed[(r, 'sampled')])})"
               for r in missing if (r, "sampled") in per_seed]
    if partial:
        text += ["", "Of these, trained for some seeds and not pooled yet: " + ", ".join(partial) + "."]
    with open(out, "w") as f:
        f.write("\n".join(text) + "\n")
    print(f"wrote {out}")
