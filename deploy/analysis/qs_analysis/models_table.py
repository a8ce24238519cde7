"""Writes models/README.md's benchmark table from the evaluation summaries the shipped policies
carry (rl-baselines3-zoo style): one row per policy, scenario and action mode, beside the thesis's
RL row and our greedy and random baselines on the same worlds.

Each policy folder models/NAME/ holds eval/<method>-<scenario>/summary.json as written by
`qs-eval --out models/NAME/eval --name <method>` (methods named rl-argmax, rl-sampled; the
baselines greedy and random may sit in models/baselines/eval/). The part of README.md between the
markers <!-- table --> and <!-- /table --> is replaced; the rest is kept. The thesis's figures are
read from this repository's docs/reference/.
"""
import glob
import os

from . import records
from .errors import InputError
from .fmt import mean_std, thesis_mean_std

NAME = "models-table"
SUMMARY = "models/README.md's benchmark table from the shipped policies' evaluations"
ORDER = {"single-room": 0, "multi-room": 1, "varying-doorway": 2}


def add_arguments(ap):
    ap.add_argument("--models", default="models", help="the folder of policy folders (default %(default)s)")
    ap.add_argument("--out", default=None, help="the README to write the table into (default MODELS/README.md)")


def table(entries, thesis):
    """The markdown table of ENTRIES [(scenario, policy, method, summary)], in their order, with
    the thesis's RL row (Table 5.1) above each scenario's first."""
    lines = ["| scenario | policy | method | episodes | success t=256 | success t=512 | steps to success | "
             "residual entropy | invalid actions |", "|---|---|---|---:|---:|---:|---:|---:|---:|"]
    last = None
    for scenario, policy, method, s in entries:
        if scenario != last and (scenario, "rl") in thesis:
            t = thesis[(scenario, "rl")]
            lines.append(f"| {scenario} | *thesis* | *RL, 10 M steps* | 200 | {t['success_t256']} | "
                         f"{t['success_t512']} | {thesis_mean_std(t, 'steps_to_success')} | "
                         f"{thesis_mean_std(t, 'residual_entropy')} | — |")
        last = scenario
        lines.append(f"| {scenario} | {policy} | {method} | {s['episodes']} | {s['success_rate_mid']:.2f} | "
                     f"{s['success_rate_end']:.2f} | {mean_std(s['steps_to_success'], 1)} | "
                     f"{mean_std(s['residual_entropy'], 4, 'episode')} | "
                     f"{mean_std(s['invalid_actions'], 1, 'episode')} |")
    return "\n".join(lines)


def run(a):
    out = a.out or os.path.join(a.models, "README.md")
    entries = []
    # sorted: policies that tie on the order below come out alphabetically, not in the file system's order
    for path in sorted(glob.glob(os.path.join(a.models, "*", "eval", "*", "summary.json"))):
        s = records.read_summary(path)
        policy = os.path.basename(os.path.dirname(os.path.dirname(os.path.dirname(path))))
        entries.append((ORDER.get(s["scenario"], 9), s["scenario"], policy, s["method"], s))
    if not entries:
        raise InputError(f"{a.models}: no */eval/*/summary.json")
    entries.sort(key=lambda e: (e[0], e[2] == "baselines", e[3]))
    thesis = {(r["scenario"], r["method"]): r
              for r in records.read_thesis(records.THESIS_RESULTS) if r["table"] == "5.1"}
    text = table([e[1:] for e in entries], thesis)
    try:
        with open(out) as f:
            readme = f.read()
    except FileNotFoundError:
        readme = "<!-- table -->\n<!-- /table -->\n"
    head, _, rest = readme.partition("<!-- table -->")
    _, _, tail = rest.partition("<!-- /table -->")
    with open(out, "w") as f:
        f.write(head + "<!-- table -->\n" + text + "\n<!-- /table -->" + tail)
    print(f"wrote {out}: {len(entries)} rows")
