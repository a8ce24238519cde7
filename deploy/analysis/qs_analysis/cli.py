"""The subcommands of deploy/analysis/qs-analysis, one module each, and how bad input ends:
argparse's usage error (exit 2) for bad arguments, "COMMAND: what is wrong" (exit 1) for an
input file a command cannot use."""
import argparse
import sys

from . import (ablation_tables, compare_curves, entropy_milestones, failure_table, flight_profile, models_table,
               seed_test, time_to_result, world_calibration)
from .errors import InputError

COMMANDS = [compare_curves, ablation_tables, models_table, failure_table, entropy_milestones, flight_profile,
            world_calibration, time_to_result, seed_test]


def parser():
    ap = argparse.ArgumentParser(prog="qs-analysis", description="Tables and figures from quadsearch's evaluations "
                                 "(qs-eval) and learning curves (metrics.jsonl). Standard library only; gnuplot "
                                 "draws the figures. 'qs-analysis COMMAND --help' describes each command.")
    commands = ap.add_subparsers(title="commands", metavar="COMMAND", dest="command", required=True)
    for c in COMMANDS:
        p = commands.add_parser(c.NAME, help=c.SUMMARY, description=c.__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
        c.add_arguments(p)
        p.set_defaults(run=c.run, parser=p)  # parser: for the commands' own usage errors
    return ap


def main(argv=None):
    args = parser().parse_args(argv)
    try:
        args.run(args)
    except InputError as e:
        print(f"{args.command}: {e}", file=sys.stderr)
        return 1
    return 0
