#!/usr/bin/env bash
# Every command line of the README and docs/ that starts one of our binaries (build/release/bin/NAME
# ..., in a code block) names only flags and commands that binary has: each is run as written with
# --help added, which the flag table parses (an unknown flag or command is a one-line error) before
# it prints the help. Lines with shell variables or placeholders in capitals are skipped and counted.
#   commands_test.sh SOURCE_DIR BIN_DIR
set -euo pipefail
src=$1 bin=$2
cd "$src"
ran=0 skipped=0 bad=0
while IFS= read -r line; do
  cmd=${line#"${line%%[![:space:]]*}"}          # leading blanks off
  cmd=${cmd%%  #*}                               # a trailing comment off
  cmd=${cmd%% | *}; cmd=${cmd%% && *}; cmd=${cmd%% &}; cmd=${cmd%% > *}
  name=${cmd%% *}; name=${name#build/release/bin/}
  [ -x "$bin/$name" ] || { echo "FAIL: $name (in: $line) is not a binary the build makes"; bad=1; continue; }
  if [[ $cmd == *'$'* || $cmd == *'<'* || $cmd =~ [[:space:]][A-Z][A-Z_]+([[:space:]]|$) ]]; then
    skipped=$((skipped + 1)); continue
  fi
  read -r -a argv <<<"${cmd#build/release/bin/}"
  if ! out=$("$bin/${argv[0]}" "${argv[@]:1}" --help 2>&1); then
    echo "FAIL: $cmd"; echo "  $(head -n 1 <<<"$out")"; bad=1
  fi
  ran=$((ran + 1))
done < <(awk '/^ *build\/release\/bin\/[a-z_-]+/ { cmd = $0; while (cmd ~ /\\$/ && (getline next_line) > 0) { sub(/\\$/, "", cmd); sub(/^ +/, "", next_line); cmd = cmd next_line } print cmd }' \
           README.md docs/*.md models/README.md)
((bad)) && exit 1
echo "docs commands: $ran run with --help, $skipped with placeholders skipped"
