#!/usr/bin/env bash
# qs-analysis world-calibration and flight-profile (deploy/analysis):
#  - the distance on made-up evaluations with known answers: the thesis's own figures give D = 0,
#    one figure moved by exactly 2 of the thesis's standard errors gives D = 2 and names it;
#  - real qs-eval runs of two points (2 episodes each), read back instead of run again;
#  - a step trace of the random policy, whose invalid moves flight-profile counts by what
#    they hit, as many as qs-eval counted;
#  - the errors: seeds 1-200, a bad point, no qs-eval, a folder without steps.csv.
#   world_calibration_test.sh SOURCE_DIR BIN_DIR
set -euo pipefail
src=$1
bin=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
qsa() { python3 "$src/deploy/analysis/qs-analysis" "$@"; }
cal() { qsa world-calibration --bin "$bin" "$@"; }

# 1. Known answers: summaries made from the thesis's rows (docs/reference/thesis_results.csv).
python3 - "$src" "$work" <<'PY'
import csv, json, math, os, sys
src, work = sys.argv[1], sys.argv[2]
rows = {}
for r in csv.reader(l for l in open(f"{src}/docs/reference/thesis_results.csv") if not l.startswith("#")):
    if r[0] == "5.1":
        rows[(r[1], r[2])] = r
def summary(s, m, shift_greedy_multi_residual=0.0):
    r = rows[(s, m)]
    f = lambda x: float(x) if x else None
    s512 = f(r[4])
    res = f(r[7])
    if m == "greedy" and s == "multi-room":
        res += shift_greedy_multi_residual * f(r[8]) / math.sqrt(200)
    return {"success_rate_mid": f(r[3]), "success_rate_end": s512, "successes": round(s512 * 200),
            "steps_to_success": {"mean": f(r[5]), "std": f(r[6]), "n": round(s512 * 200)},
            "residual_entropy": {"mean": res, "std": f(r[8]), "n": 200}}
for name, shift in (("thesis", 0.0), ("moved", 2.0)):
    for s in ("single-room", "multi-room", "varying-doorway"):
        for m in ("greedy", "random"):
            d = f"{work}/known/{name}/e200-s50001/{m}-{s}"
            os.makedirs(d)
            json.dump(summary(s, m, shift), open(f"{d}/summary.json", "w"))
PY
cal --episodes 200 --out "$work/known" thesis moved > "$work/known.md" 2> "$work/known.err" ||
  { cat "$work/known.md" "$work/known.err"; fail "world-calibration failed on made-up summaries"; }
cat "$work/known.md"
[[ ! -s "$work/known.err" ]] || { cat "$work/known.err"; fail "it ran qs-eval although every summary was there"; }
grep -q "^| thesis | 0.0 | 15 | " "$work/known.md" || fail "the thesis's own figures are not at D = 0 over 15 figures"
grep -q "^| moved | 2.0 | 15 | multi-room greedy residual 2.0 | " "$work/known.md" ||
  fail "a residual moved by 2 s.e. is not D = 2, named as the largest term"
[[ -f "$work/known/calibration-e200-s50001.md" ]] || fail "no table file"
grep -q "^moved: .*multi-room greedy residual .* (2.0)" "$work/known/calibration-e200-s50001.md" || fail "no terms per point"

# 2. Real evaluations, 2 episodes per method and scenario; the second call reads them back.
cal --episodes 2 --seed-base 50001 --out "$work/real" defaults "narrow:scenario.door_width=1.0" \
  > "$work/real.md" 2> "$work/real.err" || { cat "$work/real.err"; fail "world-calibration failed"; }
[[ $(grep -c "world-calibration: " "$work/real.err") -eq 12 ]] || { cat "$work/real.err"; fail "not 2 x 6 evaluations"; }
grep -q "^| defaults | [0-9.]* | " "$work/real.md" || fail "no defaults row"
grep -q "^| narrow (\`scenario.door_width=1.0\`) | [0-9.]* | " "$work/real.md" || fail "no row for the override"
grep -q "door_width: 1" "$work/real/narrow/e2-s50001/greedy-multi-room/config.pbtxt" || fail "the override did not reach qs-eval"
cal --episodes 2 --seed-base 50001 --out "$work/real" defaults > /dev/null 2> "$work/again.err"
[[ ! -s "$work/again.err" ]] || fail "evaluations that exist were run again"

# 3. Errors: one line each, exit 2 (argparse) with the reason.
expect_error() {
  local what="$1"; shift
  if "$@" > "$work/out" 2>&1; then fail "$what: accepted"; fi
  grep -q "$what" "$work/out" || { cat "$work/out"; fail "error does not say '$what'"; }
}
expect_error "seeds 1-200 are the evaluation worlds" cal --episodes 10 --seed-base 195 --out "$work/x" defaults
expect_error "is not key=value" cal --out "$work/x" "bad:scenario.door_width"
expect_error "no qs-eval there" qsa world-calibration --bin "$work/nowhere" --out "$work/x" defaults

# 4. A step trace: random takes invalid moves; flight-profile counts all of them.
"$bin/qs-eval" --policy random --scenario single-room --episodes 2 --seed-base 50001 --threads 2 --media 0 \
  --no-plots --trace --out "$work/trace" > /dev/null
steps="$work/trace/random-single-room/steps.csv"
[[ $(($(wc -l < "$steps") - 1)) -eq 1024 ]] || fail "steps.csv has not 2 x 512 steps"
qsa flight-profile --every 128 random="$work/trace/random-single-room" > "$work/profile.md"
cat "$work/profile.md"
invalid=$(python3 -c "import json; print(json.load(open('$work/trace/random-single-room/summary.json'))['invalid_actions']['mean'])")
python3 - "$work/profile.md" "$invalid" <<'PY'
import re, sys
text, want = open(sys.argv[1]).read(), float(sys.argv[2])
got = float(re.search(r"\((\d+) episodes, ([0-9.]+) per episode\)", text).group(2))
assert abs(got - want) < 0.05 + 1e-9, f"flight-profile counts {got} invalid actions per episode, qs-eval {want}"
rows = re.findall(r"^\| (floor|ceiling|outer-wall|wall|blocker|box|unknown) \| ([0-9.]+) \|", text, re.M)
assert rows, "no row by what was hit"
assert all(k != "unknown" for k, _ in rows), "a refused move touched nothing (the two collision checks disagree)"
assert abs(sum(float(v) for _, v in rows) - got) < 0.05, "the rows do not add up to the total"
assert re.search(r"^\| step \| 1 \| 128 \| 256 \| 384 \| 512 \|$", text, re.M), "no height profile at 1, 128, ..., 512"
PY
expect_error "no steps (was the evaluation run with --trace?)" bash -c \
  "printf 'seed,t,action,invalid,x,y,z,yaw,hit\n' > '$work/trace/random-single-room/steps.csv' &&
   python3 '$src/deploy/analysis/qs-analysis' flight-profile r='$work/trace/random-single-room'"
expect_error "does not exist" qsa flight-profile r="$work/missing"
echo "world calibration and flight profile: ok"
