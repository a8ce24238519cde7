#!/usr/bin/env bash
# The link graph of docs/design.md §7, checked on the sources: actor/ and learner/ are siblings
# over common/ (neither includes the other), and common/ includes neither nor deploy/. Prints
# every offending include and fails if there is one.
set -euo pipefail
cd "$(dirname "$0")/.."
bad=0
check() {  # check FOLDER PATTERN: no file under FOLDER includes a header matching PATTERN
  local hits
  hits=$(grep -rnE "#include \"($2)/" "$1" --include='*.h' --include='*.cpp' || true)
  if [[ -n "$hits" ]]; then
    echo "$1/ must not include $2/:"
    echo "$hits"
    bad=1
  fi
}
check actor learner
check learner actor
check common 'actor|learner|deploy'
if ((bad)); then exit 1; fi
echo "layering: actor/ and learner/ include only common/ of each other's layer; common/ includes neither"
