#!/usr/bin/env python3
"""Watch a run's training from Python with nothing but the standard library (docs/metrics.md).

Runs `qs-monitor --run NAME --json` as a subprocess and reads its JSON lines: one object per DDS
message, {"topic": ..., "source": ..., "message": {...}}. For each qs/metrics message (one per PPO
update) it prints

    update U  env_steps S  success X  return R

and exits 0 after --updates N of them. The other kinds (qs/episode, qs/status) are read and
ignored, as is any kind a later qs-monitor may add. Errors are one line on stderr, exit 1.

    deploy/examples/python/metrics_subscriber.py --run single-room --updates 10
"""
import argparse
import json
import os
import pathlib
import selectors
import shutil
import subprocess
import sys
import tempfile
import time

PROG = "metrics_subscriber.py"


class Failure(Exception):
    """Ends the program with one line on stderr and exit status 1."""


class OneLineParser(argparse.ArgumentParser):
    def error(self, message):
        # argparse's default is the usage and exit 2; here, as for every error, one line and 1.
        raise Failure(f"{message} (see --help)")


def parse_args(argv):
    p = OneLineParser(prog=PROG, description="Prints one line per PPO update of a run, read from qs-monitor --json.")
    p.add_argument("--run", required=True, metavar="NAME", help="run id to watch")
    p.add_argument("--updates", type=int, metavar="N", help="exit after N updates (default: until interrupted)")
    p.add_argument("--timeout", type=float, metavar="S", help="with --updates: exit 1 if the N updates have not arrived after S seconds")
    p.add_argument("--monitor", metavar="PATH", help="the qs-monitor binary (default: build/release/bin/qs-monitor of this checkout, else qs-monitor on PATH)")
    p.add_argument("--domain", metavar="ID", help="passed to qs-monitor: the run's DDS domain")
    p.add_argument("--profile", metavar="P", help="passed to qs-monitor: the run's Cyclone profile")
    p.add_argument("--peers", metavar="LIST", help="passed to qs-monitor: extra unicast peers")
    args = p.parse_args(argv)
    if args.updates is not None and args.updates < 1:
        raise Failure(f"--updates {args.updates}: must be at least 1")
    if args.timeout is not None:
        if args.updates is None:
            raise Failure("--timeout: needs --updates (the updates to wait for)")
        if not args.timeout > 0:
            raise Failure(f"--timeout {args.timeout}: must be a number of seconds above 0")
    return args


def find_monitor(path):
    if path is not None:
        if not (os.path.isfile(path) and os.access(path, os.X_OK)):
            raise Failure(f"--monitor {path}: not an executable file")
        return path
    # This file is deploy/examples/python/ in the checkout; the build puts binaries in build/release/bin.
    built = pathlib.Path(__file__).resolve().parents[3] / "build" / "release" / "bin" / "qs-monitor"
    if os.access(built, os.X_OK):
        return str(built)
    found = shutil.which("qs-monitor")
    if found is None:
        raise Failure("qs-monitor not found: build it (cmake --build --preset release --target qs-monitor) or pass --monitor PATH")
    return found


def on_metrics(message):
    """qs/metrics: a TrainingMetrics. A field the learner did not set is absent (its default is 0).
    protobuf's JSON printer writes 64-bit integers as strings ("env_steps": "8192") and non-finite
    floats as "NaN" / "Infinity": int() and float() read those as well as plain numbers."""
    episodes = message.get("episodes", {})
    update = int(message.get("update", 0))
    env_steps = int(message.get("env_steps", 0))
    success = float(episodes.get("success_rate", 0))
    ret = float(episodes.get("mean_return", 0))
    print(f"update {update}  env_steps {env_steps}  success {success:.3f}  return {ret:.3f}", flush=True)
    return 1


def on_ignored(message):
    """qs/episode (an EpisodeSummary per finished episode) and qs/status (a Heartbeat with either
    "learner" or "actor"): read, not used here."""
    return 0


HANDLERS = {"qs/metrics": on_metrics, "qs/episode": on_ignored, "qs/status": on_ignored}


def handle_line(line):
    """The updates one line of qs-monitor --json counts for (0 or 1)."""
    try:
        obj = json.loads(line)
    except ValueError:
        # Not one of qs-monitor's lines; skipped rather than ending the watch.
        print(f"{PROG}: skipped a line that is not JSON: {line[:80]!r}", file=sys.stderr)
        return 0
    if not isinstance(obj, dict) or not isinstance(obj.get("message"), dict):
        print(f"{PROG}: skipped a line without a message object: {line[:80]!r}", file=sys.stderr)
        return 0
    return HANDLERS.get(obj.get("topic"), on_ignored)(obj["message"])


def last_line(f):
    f.seek(0)
    lines = [l.strip() for l in f.read().decode("utf-8", "replace").splitlines() if l.strip()]
    return lines[-1] if lines else "(nothing on stderr)"


def watch(args):
    cmd = [find_monitor(args.monitor), "--run", args.run, "--json"]
    for flag in ("domain", "profile", "peers"):
        if getattr(args, flag) is not None:
            cmd += [f"--{flag}", getattr(args, flag)]
    deadline = None if args.timeout is None else time.monotonic() + args.timeout
    seen = 0
    # qs-monitor's stderr goes to a file, not a pipe nobody drains, and is quoted if it fails.
    with tempfile.TemporaryFile() as err:
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=err, stdin=subprocess.DEVNULL)
        try:
            fd = proc.stdout.fileno()
            sel = selectors.DefaultSelector()
            sel.register(fd, selectors.EVENT_READ)
            pending = b""
            while args.updates is None or seen < args.updates:
                wait = None if deadline is None else deadline - time.monotonic()
                if wait is not None and wait <= 0:
                    raise Failure(f"{seen} of {args.updates} updates of run '{args.run}' within {args.timeout:g} s: "
                                  "is the run up, on this domain and profile?")
                if not sel.select(wait):
                    continue
                chunk = os.read(fd, 65536)
                if not chunk:  # qs-monitor ended
                    proc.wait()
                    raise Failure(f"qs-monitor exited with status {proc.returncode} after {seen} updates: {last_line(err)}")
                pending += chunk
                *lines, pending = pending.split(b"\n")
                for line in lines:
                    if line.strip() and (args.updates is None or seen < args.updates):
                        seen += handle_line(line.decode("utf-8", "replace"))
        finally:
            if proc.poll() is None:
                proc.terminate()  # qs-monitor stops on SIGTERM and leaves the domain in order
                try:
                    proc.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    proc.kill()
                    proc.wait()
            proc.stdout.close()


def main(argv):
    try:
        watch(parse_args(argv))
    except Failure as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return 1
    except BrokenPipeError:
        # stdout closed by the reader (e.g. `| head`): nothing more to print to.
        sys.stderr.write(f"{PROG}: writing stdout: broken pipe\n")
        # No second error when Python flushes stdout at exit.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    except KeyboardInterrupt:
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
