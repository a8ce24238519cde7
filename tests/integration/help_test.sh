#!/usr/bin/env bash
# Every binary's --help (and every subcommand's): exit 0 and a usage; the binaries built on the
# one flag table (common/cli.h) share its vocabulary: --log-level everywhere, a default said once
# per flag, no default that depends on the machine that prints it (its core count).
#   help_test.sh BIN_DIR
set -euo pipefail
bin=$1
fail() { echo "FAIL: $*" >&2; exit 1; }
help_of() {  # help_of NAME ARGS...: the text, or a failure naming the command
  local out
  out=$("$@" --help 2>&1) || fail "'$* --help' exited $?: $out"
  [ -n "$out" ] || fail "'$* --help' printed nothing"
  printf '%s\n' "$out"
}
table() {  # table NAME ARGS...: --help of a command built on the flag table
  local out
  out=$(help_of "$@")
  grep -q -- '--log-level LEVEL' <<<"$out" || fail "'$* --help' has no --log-level"
  ! grep -E 'default.*\(default ' <<<"$out" || fail "'$* --help' states a default twice"
}
# Defaults that depend on the machine (its cores) are said in words, never printed as numbers.
for b in qs-train qs-eval; do
  ! grep -E -- '--(threads|actors) .*\(default [0-9]' <<<"$(help_of "$bin/$b")" ||
    fail "$b --help prints a core-count default as a number"
done
checked=0
for b in qs-train qs-learner qs-actor qs-eval qs-monitor qs-render qs-export; do table "$bin/$b"; checked=$((checked + 1)); done
for c in stats publish record render; do table "$bin/qs-replay" $c; checked=$((checked + 1)); done
for c in codec env nn onnx train transport; do table "$bin/qs-bench" $c; checked=$((checked + 1)); done
# Their own parsers: a usage, exit 0.
help_of "$bin/qs-replay" > /dev/null
help_of "$bin/qs-bench" > /dev/null
help_of "$bin/qs-keys" > /dev/null
help_of "$bin/onboard_policy" > /dev/null
# The shared names: one policy flag, one niceness flag, the env-step budget.
grep -q -- '--nice N' <<<"$(help_of "$bin/qs-train")" || fail "qs-train has no --nice"
grep -q -- '--env-steps N' <<<"$(help_of "$bin/qs-train")" || fail "qs-train has no --env-steps"
grep -q -- '--seed S' <<<"$(help_of "$bin/qs-train")" || fail "qs-train has no --seed"
for b in qs-eval qs-export; do grep -q -- '--policy P' <<<"$(help_of "$bin/$b")" || fail "$b has no --policy P"; done
grep -q -- '--policy' <<<"$(help_of "$bin/qs-bench" codec)" || fail "qs-bench codec has no --policy"
echo "help: $checked commands on the flag table, and qs-replay, qs-bench, qs-keys and onboard_policy, answer --help"
