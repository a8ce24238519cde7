"""Reading qs-eval's per-episode records (docs/evaluation.md) for the analysis scripts in deploy/:
episodes.csv, which the campaign and ship-policy.sh may have gzipped, and behaviour.csv."""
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
