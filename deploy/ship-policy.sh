#!/usr/bin/env bash
# Makes a trained policy folder (models/NAME/) fit the repository: the last step of shipping a
# policy (models/README.md, "Shipping a policy").
#   * every eval/*/episodes.csv is gzipped (gzip -9, about a quarter of the size; qs-eval compare
#     reads episodes.csv.gz where there is no episodes.csv);
#   * the SVG copies of the figures are removed: the PNGs stay, and so do each figure's gnuplot
#     script and data (curves.gp, curves.csv), from which the SVG can be drawn again;
#   * weights.pb must hold fp16 parameters (deploy/half-weights.py: run it before the evaluations,
#     so that they evaluate what ships);
#   * the folder must then be at most 16 MB (16,000,000 bytes); otherwise it names its largest
#     files and exits 1 (what it gzipped and removed stays so).
#
#   deploy/ship-policy.sh models/NAME
set -euo pipefail

limit=16000000
dir=${1:-}
[ -n "$dir" ] && [ $# -eq 1 ] || { sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//' >&2; exit 2; }
[ -f "$dir/weights.pb" ] || { echo "ship-policy: $dir/weights.pb does not exist" >&2; exit 1; }
# fp16 weights carry PolicyWeights field 5 (parameters_fp16), read with the deploy scripts' one
# protobuf wire reader.
fp16=$(python3 -c '
import sys
sys.path.insert(0, sys.argv[1])
from protowire import fields
print(int(any(number == 5 for number, _, _, _ in fields(open(sys.argv[2], "rb").read()))))
' "$(dirname "$0")" "$dir/weights.pb" 2> /dev/null) ||
  { echo "ship-policy: $dir/weights.pb is not a PolicyWeights file" >&2; exit 1; }
[ "$fp16" = 1 ] || { echo "ship-policy: $dir/weights.pb holds fp32 parameters; run deploy/half-weights.py on it and evaluate again" >&2; exit 1; }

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
