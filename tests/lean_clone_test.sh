#!/usr/bin/env bash
# The repository stays lean to clone (docs/design.md, "Folders"): no tracked file over 16 MB (a
# policy's fp16 weights are 10 MB), models/ under 64 MB in all, no video over 1 MiB, and the
# evaluation records in models/ gzipped (qs-eval and qs-analysis read episodes.csv.gz).
#   lean_clone_test.sh SOURCE_DIR
set -euo pipefail
cd "$1"
bad=0
fail() { echo "FAIL: $*" >&2; bad=1; }
if ! git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  echo "lean clone: not a git checkout; nothing to check"   # a source tarball has no tracked files
  exit 0
fi
total=0
while IFS= read -r -d '' f; do
  [ -f "$f" ] || continue
  size=$(stat -c %s "$f")
  (( size > 16000000 )) && fail "$f is $size bytes, over the 16 MB limit of a tracked file"
  case $f in
    *.mp4|*.webm|*.gif) (( size > 1048576 )) && fail "$f is a video of $size bytes, over 1 MiB" ;;
  esac
  case $f in
    models/*) total=$((total + size)) ;;
  esac
  case $f in
    models/*/episodes.csv) fail "$f is not gzipped (gzip -9 it: readers take episodes.csv.gz)" ;;
  esac
done < <(git ls-files -z)
(( total > 64000000 )) && fail "models/ holds $total bytes, over its 64 MB limit"
((bad)) && exit 1
echo "lean clone: every tracked file under 16 MB, models/ $total bytes (limit 64000000), records gzipped"
