#!/usr/bin/env python3
"""Writes models/README.md's benchmark table from the evaluation summaries the shipped policies
carry (rl-baselines3-zoo style): one row per policy, scenario and action mode, beside the thesis's
RL row and our greedy and random baselines on the same worlds.

  deploy/models-table.py [--models models] [--out models/README.md]

Each policy folder models/NAME/ holds eval/<method>-<scenario>/summary.json as written by
`qs-eval --out models/NAME/eval --name <method>` (methods named rl-argmax, rl-sampled; the
baselines greedy and random may sit in models/baselines/eval/). The part of README.md between the
markers <!-- table --> and <!-- /table --> is replaced; the rest is kept. Standard library only.
"""
import argparse
import csv
import glob
import json
import os

THESIS = "docs/reference/thesis_results.csv"
ORDER = {"single-room": 0, "multi-room": 1, "varying-doorway": 2}


def mean_std(d, digits):
    if not d or d.get("n", 0) == 0:
        return "—"
    return f"{d['mean']:.{digits}f} ± {d['std']:.{digits}f}"


def thesis_rows(root):
    rows = {}
    with open(os.path.join(root, THESIS)) as f:
        for r in csv.reader(line for line in f if not line.startswith("#")):
            if r[0] == "5.1":
                rows[(r[1], r[2])] = r
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--models", default="models")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    root = os.path.dirname(os.path.abspath(a.models)) or "."
    out = a.out or os.path.join(a.models, "README.md")
    entries = []
    for path in glob.glob(os.path.join(a.models, "*", "eval", "*", "summary.json")):
        s = json.load(open(path))
        policy = os.path.basename(os.path.dirname(os.path.dirname(os.path.dirname(path))))
        entries.append((ORDER.get(s["scenario"], 9), s["scenario"], policy, s["method"], s))
    entries.sort(key=lambda e: (e[0], e[2] == "baselines", e[3]))
    thesis = thesis_rows(root)
    lines = ["| scenario | policy | method | episodes | success t=256 | success t=512 | steps to success | "
             "residual entropy | invalid actions |", "|---|---|---|---:|---:|---:|---:|---:|---:|"]
    last = None
    for _, scenario, policy, method, s in entries:
        if scenario != last and (scenario, "rl") in thesis:
            t = thesis[(scenario, "rl")]
            lines.append(f"| {scenario} | *thesis* | *RL, 10 M steps* | 200 | {t[3]} | {t[4]} | {t[5]} ± {t[6]} | "
                         f"{t[7]} ± {t[8]} | — |")
        last = scenario
        lines.append(f"| {scenario} | {policy} | {method} | {s['episodes']} | {s['success_rate_mid']:.2f} | "
                     f"{s['success_rate_end']:.2f} | {mean_std(s['steps_to_success'], 1)} | "
                     f"{mean_std(s['residual_entropy'], 4)} | {mean_std(s['invalid_actions'], 1)} |")
    table = "\n".join(lines)
    text = open(out).read() if os.path.exists(out) else "<!-- table -->\n<!-- /table -->\n"
    head, _, rest = text.partition("<!-- table -->")
    _, _, tail = rest.partition("<!-- /table -->")
    with open(out, "w") as f:
        f.write(head + "<!-- table -->\n" + table + "\n<!-- /table -->" + tail)
    print(f"wrote {out}: {len(entries)} rows")


if __name__ == "__main__":
    main()
