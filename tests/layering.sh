#!/usr/bin/env bash
# The layering of docs/design.md ("Layering"), checked on the sources:
#   * actor/ and learner/ are siblings over common/: neither includes the other, and common/
#     includes neither, nor deploy/;
#   * their CMake targets link the same way: a qs_actor* target links no qs_learner* or
#     qs_replay* one and the reverse, a common/ target links none of them nor any deploy/ target;
#     deploy/apps/ may link both sides;
#   * no file outside tests/ includes a header of tests/;
#   * no CMake file outside tests/ and deploy/ reads a file from deploy/ (the DDS profiles that
#     qs_common compiles in live beside it, in common/transport/profiles/).
# Prints every offence and fails if there is one.
set -euo pipefail
cd "$(dirname "$0")/.."
bad=0
report() {  # report WHAT HITS
  if [[ -n "$2" ]]; then
    echo "$1:"
    echo "$2"
    bad=1
  fi
}
includes() {  # includes FOLDER PATTERN: no file under FOLDER includes a header matching PATTERN
  report "$1/ must not include $2/" "$(grep -rnE "#include \"($2)/" "$1" --include='*.h' --include='*.cpp' --include='*.c' || true)"
}
includes actor 'learner|deploy|tests'
includes learner 'actor|deploy|tests'
includes common 'actor|learner|deploy|tests'
includes deploy 'tests'
includes python 'tests'

# The libraries each side's targets link, from every target_link_libraries in its CMake files.
links() {  # links FOLDER PATTERN: no target_link_libraries under FOLDER names a target matching PATTERN
  report "CMake targets under $1/ must not link $2" "$(grep -rnE "target_link_libraries\(.*\b($2)\b" "$1" --include=CMakeLists.txt || true)"
}
links actor 'qs_learner|qs_replay|qs_train|qs_export|qs_replay_render'
links learner 'qs_actor|qs_actor_service|qs_actor_eval|qs_train|qs_export|qs_replay_render'
links common 'qs_actor|qs_actor_service|qs_actor_eval|qs_learner|qs_replay|qs_train|qs_export|qs_replay_render'
report "CMake files outside deploy/ and tests/ must not read deploy/" \
  "$(grep -rn 'PROJECT_SOURCE_DIR}/deploy' common actor learner proto python CMakeLists.txt --include=CMakeLists.txt 2>/dev/null || true)"
if ((bad)); then exit 1; fi
echo "layering: actor/ and learner/ include and link only common/ below them; common/ neither; nothing outside tests/ includes tests/"
