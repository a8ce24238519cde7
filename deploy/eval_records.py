"""Reading qs-eval's per-episode records (docs/evaluation.md) for the analysis scripts in deploy/:
episodes.csv, which the campaign and ship-policy.sh may have gzipped, behaviour.csv and steps.csv;
and the thesis's reference figures (docs/reference/thesis_results.csv)."""
import csv
import gzip
import os
import sys


def read_records(eval_dir, name, tool):
    """The rows of EVAL_DIR/NAME (or NAME.gz) as dicts; exits naming the file when neither exists."""
    plain = os.path.join(eval_dir, name)
    if os.path.exists(plain):
        return list(csv.DictReader(open(plain, newline="")))
    if os.path.exists(plain + ".gz"):
        return list(csv.DictReader(gzip.open(plain + ".gz", "rt", newline="")))
    sys.exit(f"{tool}: {plain} does not exist")


def read_thesis_table(path, table="5.1"):
    """The thesis's rows of one table in docs/reference/thesis_results.csv, keyed by (scenario,
    method), each a dict of the CSV's columns (named on its second comment line); empty fields
    are None, the rest floats."""
    with open(path) as f:
        lines = f.read().splitlines()
    header = next(line for line in lines if line.startswith("# table,")).lstrip("# ").split(",")
    rows = {}
    for r in csv.reader(line for line in lines if line and not line.startswith("#")):
        d = dict(zip(header, r))
        if d["table"] != table:
            continue
        rows[(d["scenario"], d["method"])] = {
            k: (None if v == "" else float(v)) if k not in ("table", "scenario", "method") else v for k, v in d.items()}
    return rows
