"""The readers of what the commands analyse, one per format: qs-eval's evaluation folders
(summary.json; episodes.csv, behaviour.csv, steps.csv, plain or gzipped; docs/evaluation.md), a
run's metrics.jsonl (docs/training.md), and the CSV files of docs/reference/ (the thesis's figures
and tests, learning curves). Each raises InputError naming the file, and the line where one line
is at fault, so that a command never stops on a KeyError or a traceback from deep inside."""
import csv
import gzip
import json
import os
import re

from .errors import InputError

# The repository this package is in (deploy/analysis/qs_analysis/): the thesis's figures are read
# from its docs/reference/ whatever folder a command is pointed at.
REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
THESIS_RESULTS = os.path.join(REPO, "docs", "reference", "thesis_results.csv")
THESIS_TESTS = os.path.join(REPO, "docs", "reference", "thesis_ablation_tests.csv")


def _open(path, opener=open):
    try:
        return opener(path, "rt", newline="")
    except FileNotFoundError:
        raise InputError(f"{path} does not exist") from None
    except OSError as e:
        raise InputError(f"cannot read {path}: {e.strerror or e}") from None


def integer(value, where, name):
    """VALUE as an int. protobuf's JSON printer writes 64-bit integers as strings ("24576") and
    32-bit ones as numbers; CSV files hold text: all are read."""
    if isinstance(value, int) and not isinstance(value, bool):
        return value
    if isinstance(value, float) and value.is_integer():
        return int(value)
    if isinstance(value, str) and re.fullmatch(r"-?[0-9]+", value.strip()):
        return int(value)
    raise InputError(f'{where}: "{name}" is {json.dumps(value)}, not an integer')


def number(value, where, name):
    """VALUE as a float: a JSON number, or a string, as protobuf prints a non-finite float ("NaN",
    "Infinity", "-Infinity") and as CSV files hold every value."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return float(value)
    if isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            pass
    raise InputError(f'{where}: "{name}" is {json.dumps(value)}, not a number')


class Record(dict):
    """An object of a JSON file: a key it lacks is an InputError naming the file and the key."""

    def __init__(self, where, pairs):
        super().__init__(pairs)
        self.where = where

    def __missing__(self, key):
        raise InputError(f'{self.where}: no "{key}"')


def read_summary(path):
    """qs-eval's summary.json of one evaluation (docs/evaluation.md) as a Record (its nested
    objects, such as steps_to_success {mean, std, n}, too; mean and std are None where qs-eval
    wrote null: no values)."""
    with _open(path) as f:
        try:
            data = json.load(f, object_pairs_hook=lambda pairs: Record(path, pairs))
        except json.JSONDecodeError as e:
            raise InputError(f"{path}:{e.lineno}: not JSON ({e.msg})") from None
        except UnicodeDecodeError as e:
            raise InputError(f"cannot read {path}: {e}") from None
    if not isinstance(data, dict):
        raise InputError(f"{path}: not a JSON object")
    return data


def read_records(eval_dir, name, columns=()):
    """The rows of one of qs-eval's CSV files in EVAL_DIR, as dicts of strings: NAME, or NAME.gz
    where there is no NAME (ship-policy.sh and the campaign gzip episodes.csv). COLUMNS are the
    ones the caller reads; a file without one of them is refused, as is a row of a different
    length from the header."""
    path = os.path.join(eval_dir, name)
    opener = open
    if not os.path.exists(path) and os.path.exists(path + ".gz"):
        path, opener = path + ".gz", gzip.open
    elif not os.path.exists(path):
        raise InputError(f"{path} does not exist")  # the name the user knows, not the .gz
    rows = []
    with _open(path, opener) as f:
        try:
            reader = csv.DictReader(f)
            for row in reader:
                if None in row or None in row.values():
                    raise InputError(f"{path}:{reader.line_num}: not the {len(reader.fieldnames)} fields of "
                                     "the header")
                rows.append(row)
        except (OSError, EOFError, csv.Error, UnicodeDecodeError) as e:  # a corrupt .gz, a broken quote
            raise InputError(f"cannot read {path}: {e}") from None
    missing = [c for c in columns if c not in (reader.fieldnames or [])]
    if missing:
        raise InputError(f"{path}: no column {', '.join(missing)}")
    return rows


def read_csv(path, header_comment=None):
    """[(line number, row)] of a CSV file whose lines that start with '#' are comments; each row a
    dict of strings by the header. The header is the first line that is not a comment, or, with
    HEADER_COMMENT, the comment line that starts with '# ' + HEADER_COMMENT (docs/reference's
    thesis files name their columns so). A row of a different length from the header is refused."""
    with _open(path) as f:
        try:
            lines = f.read().splitlines()
        except UnicodeDecodeError as e:
            raise InputError(f"cannot read {path}: {e}") from None
    header = None
    if header_comment is not None:
        header = next((next(csv.reader([line[2:]])) for line in lines if line.startswith("# " + header_comment)), None)
        if header is None:
            raise InputError(f"{path}: no header comment '# {header_comment}...'")
    rows = []
    for n, line in enumerate(lines, start=1):
        if not line or line.startswith("#"):
            continue
        cells = next(csv.reader([line]))
        if header is None:
            header = cells
            continue
        if len(cells) != len(header):
            raise InputError(f"{path}:{n}: {len(cells)} fields where the header has {len(header)}")
        rows.append((n, dict(zip(header, cells))))
    return rows


def read_thesis(path):
    """The rows of docs/reference/thesis_results.csv or thesis_ablation_tests.csv, keyed by the
    column names of their '# table,...' comment line. The figures stay the strings the thesis
    printed ("1.00", "4.09e-4"), so that a table beside ours shows them as the thesis does."""
    return [row for _, row in read_csv(path, header_comment="table,")]


def thesis_figures(path, table="5.1"):
    """One table of thesis_results.csv keyed by (scenario, method), each a dict of its columns:
    the figures as floats, None where the field is empty (not in that table)."""
    rows = {}
    for r in read_thesis(path):
        if r["table"] != table:
            continue
        rows[(r["scenario"], r["method"])] = {
            k: v if k in ("table", "scenario", "method") else None if v == "" else number(v, path, k)
            for k, v in r.items()}
    return rows


# metrics.jsonl: each line a qs.TrainingMetrics (proto/metrics.proto) as protobuf's JSON printer
# writes it, with the proto field names and every primitive field. The fields below are read
# into Python's types: the 64-bit integers (JSON strings there) and the episode means; the rest
# stay as JSON has them.
METRICS_INT64 = ("update", "policy_version", "env_steps")
EPISODE_MEANS = ("mean_return", "success_rate", "mean_final_entropy", "mean_invalid_actions", "mean_steps")
# The nested messages' 64-bit counters (None: every field of that message is one).
NESTED_INT64 = {"dropped": None, "rejected": None, "recording": ("chunks", "episodes", "bytes", "bytes_removed"),
                "validation": ("policy_version", "env_steps", "seed_base")}
VALIDATION_NUMBERS = ("wall_time_s", "success_256", "success_512", "mean_steps_to_success", "mean_final_entropy",
                      "mean_invalid_actions")


def read_metrics(path):
    """The lines of a metrics.jsonl (blank ones skipped) as dicts: update, policy_version and
    env_steps as ints (env_steps is required: every line has it), "episodes" the EpisodeStats
    object {episodes: int, mean_return, success_rate, mean_final_entropy, mean_invalid_actions,
    mean_steps: float; a field protobuf left out is at its default, 0}, "validation" (where a line
    has one) with its integers and numbers read, the counters of dropped, rejected and recording
    as ints."""
    with _open(path) as f:
        try:
            return [_metrics_line(text, f"{path}:{n}") for n, text in enumerate(f, start=1) if text.strip()]
        except UnicodeDecodeError as e:
            raise InputError(f"cannot read {path}: {e}") from None


def training_wall_s(lines, where):
    """The wall-clock seconds a training took, from its metrics.jsonl lines (read_metrics): each
    learner process logs wall_time_s from its own start, so a run that went on in pieces (--resume,
    --warm-start, a campaign's next session) restarts it; the pieces' last values are summed. Time
    the processes were stopped (SIGSTOP) counts, as the learner cannot tell it from work."""
    total, last = 0.0, None
    for n, m in enumerate(lines, start=1):
        if "wall_time_s" not in m:
            raise InputError(f'{where}:{n}: no "wall_time_s"')
        w = number(m["wall_time_s"], f"{where}:{n}", "wall_time_s")
        if last is not None and w < last:
            total += last  # a new learner process: the piece before it ended at `last`
        last = w
    return total + (last or 0.0)


def _metrics_line(text, where):
    try:
        m = json.loads(text)
    except json.JSONDecodeError as e:
        raise InputError(f"{where}: not JSON ({e.msg}, column {e.colno})") from None
    if not isinstance(m, dict):
        raise InputError(f"{where}: not a JSON object")
    if "env_steps" not in m:
        raise InputError(f'{where}: no "env_steps"')
    for k in METRICS_INT64:
        if k in m:
            m[k] = integer(m[k], where, k)
    e = m.get("episodes")
    if not isinstance(e, dict):
        # The one object every reader of the curve needs; a line of the writer before protobuf's
        # printer had "episodes" as a count and the means beside it.
        what = 'no "episodes"' if e is None else f'"episodes" is {json.dumps(e)}'
        raise InputError(f"{where}: {what}, not the EpisodeStats object "
                         "{\"episodes\": N, \"mean_return\": ..., \"success_rate\": ..., ...}")
    m["episodes"] = dict(e, episodes=integer(e.get("episodes", 0), where, "episodes.episodes"),
                         **{k: number(e.get(k, 0), where, "episodes." + k) for k in EPISODE_MEANS})
    for name, fields in NESTED_INT64.items():
        if name not in m:
            continue
        sub = m[name]
        if not isinstance(sub, dict):
            raise InputError(f'{where}: "{name}" is {json.dumps(sub)}, not an object')
        for k in (sub if fields is None else [f for f in fields if f in sub]):
            sub[k] = integer(sub[k], where, f"{name}.{k}")
    if "validation" in m:
        v = m["validation"]
        for k in VALIDATION_NUMBERS:
            if k in v:
                v[k] = number(v[k], where, "validation." + k)
    return m
