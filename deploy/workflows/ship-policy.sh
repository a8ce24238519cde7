#!/usr/bin/env bash
# Makes a trained policy folder (models/NAME/) fit the repository: the last step of shipping a
# policy (models/README.md, "Shipping a policy").
#   * every eval/*/episodes.csv is gzipped (gzip -9, about a quarter of the size; qs-eval compare
#     reads episodes.csv.gz where there is no episodes.csv);
#   * the SVG copies of the figures are removed: the PNGs stay, and so do each figure's gnuplot
#     script and data (curves.gp, curves.csv), from which the SVG can be drawn again;
#   * weights.pb must hold fp16 parameters (qs-export weights IN OUT --fp16: run it before the
#     evaluations, so that they evaluate what ships);
#   * the folder must then be at most 16 MB (16,000,000 bytes); otherwise it names its largest
#     files and exits 1 (what it gzipped and removed stays so).
#
#   deploy/workflows/ship-policy.sh [--bin DIR] models/NAME      (DIR: where qs-export is; build/release/bin)
set -euo pipefail

limit=16000000
bin="$(dirname "$0")/../../build/release/bin"
if [ "${1:-}" = --bin ]; then bin=$2; shift 2; fi
dir=${1:-}
[ -n "$dir" ] && [ $# -eq 1 ] || { sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//' >&2; exit 2; }
[ -f "$dir/weights.pb" ] || { echo "ship-policy: $dir/weights.pb does not exist" >&2; exit 1; }
[ -x "$bin/qs-export" ] || { echo "ship-policy: no $bin/qs-export (build it, or give --bin DIR)" >&2; exit 1; }
# qs-export, the owner of the weights format, says what the file holds.
info=$("$bin/qs-export" info "$dir/weights.pb" 2> /dev/null) ||
  { echo "ship-policy: $dir/weights.pb is not a PolicyWeights file" >&2; exit 1; }
case $info in
  *" in fp16,"*) ;;
  *) echo "ship-policy: $dir/weights.pb holds fp32 parameters; run qs-export weights $dir/weights.pb OUT --fp16 and evaluate again" >&2; exit 1 ;;
esac

shopt -s nullglob
for csv in "$dir"/eval/*/episodes.csv; do
  gzip -9 -f "$csv"
done
rm -f "$dir"/eval/*/*.svg
size=$(du -sb "$dir" | cut -f1)
if [ "$size" -gt "$limit" ]; then
  echo "ship-policy: $dir is $size bytes, over the $limit-byte limit; its largest files:" >&2
  find "$dir" -type f -printf '%s %p\n' | sort -rn | head -5 >&2
  exit 1
fi
echo "ship-policy: $dir is $size bytes (limit $limit)"
