#!/usr/bin/env bash
# docs/design.md §5 lists the dependencies; this checks the lists against what the project really
# installs and finds, so that adding a package or a library on one side without the other fails:
#   - the first table under "### Debian packages" against deploy/setup.sh's `packages=( ... )`,
#     the second against what `deploy/setup.sh --reference` adds (`packages+=( ... )`), both ways;
#   - the first column of the table under "### Libraries" against every find_package(NAME ...) and
#     every pkg_check_modules / pkg_search_module module in the CMakeLists.txt and *.cmake files,
#     both ways; and each Debian package that table names against the package table.
# Package and library names are the `backticked` words of those columns. Prints every difference,
# naming the side it is missing from, and fails if there is one.
#   dependencies_test.sh SOURCE_DIR
set -euo pipefail
src=${1:?usage: dependencies_test.sh SOURCE_DIR}
design=$src/docs/design.md
setup=$src/deploy/setup.sh
for f in "$design" "$setup"; do
  [[ -f $f ]] || { echo "FAIL: $f: no such file"; exit 1; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
bad=0
fail() { echo "FAIL: $*"; bad=1; }

# section HEADING: the lines of design.md under "### HEADING", up to the next heading.
section() {
  awk -v h="### $1" '$0 == h { on = 1; next } on && /^#/ { exit } on' "$design"
}
# table_column N COLUMN: from a section on stdin, the given column of its Nth table (1-based),
# header and separator rows left out, one cell per line.
table_column() {
  awk -F'|' -v want="$1" -v col="$2" '
    /^\|/ { if (!in_table) { n++; in_table = 1; row = 0 } row++
            if (n == want && row > 2) print $(col + 1); next }
    { in_table = 0 }'
}
# names: the `backticked` words of each cell on stdin, one per line, sorted.
# shellcheck disable=SC2016  # the backticks are Markdown's, not the shell's
names() { grep -oE '`[^`]+`' | tr -d '`' | sort -u; }

# The design's lists.
section 'Debian packages' | table_column 1 1 | names > "$work/design_packages"
section 'Debian packages' | table_column 2 1 | names > "$work/design_reference"
section 'Libraries' | table_column 1 1 | names > "$work/design_libraries"
section 'Libraries' | table_column 1 3 | names > "$work/design_library_packages"
for list in packages reference libraries; do
  [[ -s $work/design_$list ]] || fail "docs/design.md: no $list found (§5, the tables under \"### Debian packages\" and \"### Libraries\")"
done

# deploy/setup.sh's lists: the words of the packages=( ... ) block, comments left out, and of the
# packages+=( ... ) line, less what the first list already has.
awk '/^packages=\(/ { on = 1; next } on && /^\)/ { exit } on' "$setup" |
  sed 's/#.*//' | tr -s ' \t' '\n' | sed '/^$/d' | sort -u > "$work/setup_packages"
grep -E '^\s*packages\+=\(' "$setup" | sed -E 's/.*\+=\(([^)]*)\).*/\1/' |
  tr -s ' \t' '\n' | sed '/^$/d' | sort -u | comm -23 - "$work/setup_packages" > "$work/setup_reference"
[[ -s $work/setup_packages ]] || fail "deploy/setup.sh: no packages=( ... ) list found"
[[ -s $work/setup_reference ]] || fail "deploy/setup.sh: no packages+=( ... ) list (--reference) found"

# compare A B WHERE_A WHERE_B: every name of file A missing from file B, and the other way.
compare() {
  local name
  while read -r name; do fail "$name: $3, not $4"; done < <(comm -23 "$1" "$2")
  while read -r name; do fail "$name: $4, not $3"; done < <(comm -13 "$1" "$2")
}
packages='in docs/design.md §5 "Debian packages" (its first table)'
reference='in docs/design.md §5 "Debian packages" (its second table, --reference)'
libraries='in docs/design.md §5 "Libraries"'
compare "$work/setup_packages" "$work/design_packages" "installed by deploy/setup.sh" "listed $packages"
compare "$work/setup_reference" "$work/design_reference" "added by deploy/setup.sh --reference" "listed $reference"

# What the CMake files find: NAME<TAB>CALL<TAB>FILE per find_package and per pkg-config module,
# from each file with its comments removed and its lines joined (a call may span lines).
find "$src" \( -name .git -o -name build -o -name 'build-*' -o -name runs -o -name _deps \) -prune -o \
  -type f \( -name CMakeLists.txt -o -name '*.cmake' \) -print | sort | while read -r f; do
  rel=${f#"$src"/}
  text=$(sed 's/#.*//' "$f" | tr '\n' ' ')
  grep -oE 'find_package\s*\(\s*[A-Za-z0-9_.+-]+' <<< "$text" | sed -E 's/.*\(\s*//' |
    awk -v f="$rel" '{ print $0 "\tfind_package\t" f }' || true
  # pkg_check_modules(PREFIX [options] module...): the modules, without version constraints.
  grep -oE 'pkg_(check_modules|search_module)\s*\([^)]*\)' <<< "$text" |
    sed -E 's/\s*\(\s*/ /; s/\)$//' | while read -r call _prefix modules; do
      for m in $modules; do
        case $m in REQUIRED|QUIET|NO_CMAKE_PATH|NO_CMAKE_ENVIRONMENT_PATH|IMPORTED_TARGET|GLOBAL) continue ;; esac
        printf '%s\t%s\t%s\n' "${m%%[<>=]*}" "$call" "$rel"
      done
    done || true
done > "$work/cmake_found"
cut -f1 "$work/cmake_found" | sort -u > "$work/cmake_libraries"
[[ -s $work/cmake_libraries ]] || fail "no find_package found in the CMake files under $src"
while read -r name; do
  where=$(awk -F'\t' -v n="$name" '$1 == n { print $2 " in " $3 }' "$work/cmake_found" | sort -u | paste -sd, - | sed 's/,/, /g')
  fail "$name: found by $where, not listed $libraries"
done < <(comm -23 "$work/cmake_libraries" "$work/design_libraries")
while read -r name; do
  fail "$name: listed $libraries, found by no find_package or pkg_check_modules of the CMake files"
done < <(comm -13 "$work/cmake_libraries" "$work/design_libraries")

# Each library comes from a package that the package table lists.
while read -r name; do
  fail "$name: named as a library's Debian package $libraries, not listed $packages"
done < <(comm -23 "$work/design_library_packages" "$work/design_packages")

if ((bad)); then exit 1; fi
echo "dependencies: docs/design.md lists the $(wc -l < "$work/design_packages") packages deploy/setup.sh installs" \
     "(and the $(wc -l < "$work/design_reference") --reference adds) and the $(wc -l < "$work/design_libraries")" \
     "libraries the CMake files find"
