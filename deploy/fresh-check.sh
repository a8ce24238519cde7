#!/usr/bin/env bash
# Runs the README's set-up commands as a newcomer would: in a clean Debian 12 root (mmdebstrap,
# minbase, no recommends), on a clone of the committed HEAD, so that a package that earlier work
# left on this machine cannot hide a missing install step.
#   bash deploy/fresh-check.sh           full: `bash deploy/run.sh`, then `bash deploy/test.sh`;
#                                        fails if any test skips
#   bash deploy/fresh-check.sh --quick   deploy/setup.sh, configure every CMake preset the README
#                                        and CI use, build one small target, import the Python
#                                        module's dependencies, find the tools the tests call
# Needs root (mmdebstrap, mount, chroot) and the Debian mirror. Prints each step's time. On
# success the root is removed; on failure it is kept for inspection, and the script exits non-zero
# naming the step and its first failing line. QS_FRESH_ROOT=DIR puts the root elsewhere
# (default: a new folder under /var/tmp, which needs about 6 GB for the full check).
set -euo pipefail
cd "$(dirname "$0")/.."
repo="$PWD"

mode=full
case "${1:-}" in
  "") ;;
  --quick) mode=quick ;;
  *) echo "usage: bash deploy/fresh-check.sh [--quick]" >&2; exit 2 ;;
esac
if [[ $(id -u) -ne 0 ]]; then
  echo "fresh-check: needs root (mmdebstrap, mount and chroot)" >&2
  exit 2
fi
if ! git -C "$repo" rev-parse --verify -q HEAD >/dev/null; then
  echo "fresh-check: $repo has no commit to check" >&2
  exit 2
fi
if ! command -v mmdebstrap >/dev/null; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends mmdebstrap >/dev/null ||
    { apt-get update -q >/dev/null && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends mmdebstrap >/dev/null; }
fi

root="${QS_FRESH_ROOT:-$(mktemp -d /var/tmp/qs-fresh.XXXXXX)}"
logs="$root.logs"
mkdir -p "$logs"
start_all=$SECONDS

# One step: its output goes to $logs/NAME.log; on failure, the first line that looks like the
# error (else the last line) is printed, the root kept, and the script exits 1.
step() {
  local name="$1"; shift
  local t0=$SECONDS
  printf 'fresh-check: %-28s ' "$name"
  if "$@" >"$logs/$name.log" 2>&1; then
    printf '%4d s\n' $((SECONDS - t0))
    return 0
  fi
  printf 'FAILED after %d s\n' $((SECONDS - t0))
  local first
  first=$(grep -m1 -E 'CMake Error|[Ee]rror[: ]|FAILED|Could NOT|No such file|not found|Traceback|E: ' "$logs/$name.log" || true)
  [[ -n "$first" ]] || first=$(tail -n 1 "$logs/$name.log")
  echo "fresh-check: first failing line: $first"
  echo "fresh-check: log $logs/$name.log; the root is kept in $root"
  exit 1
}

# The host's apt sources (the same mirror and security suite), so that the root sees what a
# newcomer's Debian 12 sees.
make_root() {
  local sources=()
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.sources /etc/apt/sources.list.d/*.list; do
    [[ -s "$f" ]] && grep -qE '^[^#]*(deb|URIs:)' "$f" && grep -q 'debian' "$f" && sources+=("$f")
  done
  rmdir "$root" 2>/dev/null || true
  mmdebstrap --variant=minbase --include=ca-certificates bookworm "$root" "${sources[@]}"
  cp /etc/resolv.conf "$root/etc/resolv.conf"
}

# The committed HEAD, cloned as a newcomer would, with nothing of this work tree's build or runs.
clone_head() {
  mkdir -p "$root/work"
  git clone -q --no-hardlinks "$repo" "$root/work/quadsearch"
  git -C "$root/work/quadsearch" log -1 --format='HEAD %h %s'
}

# Runs a command in the root, as root, in the clone, in a mount namespace of its own: proc, sys,
# dev, a tmpfs /run (ip netns keeps its namespaces there) and /dev/shm (Cyclone's and OpenMP's
# shared memory) vanish when the command ends, whatever happens to it. The root is bound onto
# itself first, so that "/" is a mount point inside, as on a machine: ip netns and the disk-full
# tests change the propagation of "/" (mount --make-rslave /), which a plain directory refuses.
in_root() {
  unshare --mount --propagation private -- bash -c '
    set -e
    r="$1"; shift
    mount --bind "$r" "$r"
    mount -t proc proc "$r/proc"
    mount --rbind /sys "$r/sys"
    mount --rbind /dev "$r/dev"
    mount -t tmpfs -o mode=755 tmpfs "$r/run"
    mount -t tmpfs -o mode=1777 tmpfs "$r/dev/shm"
    exec chroot "$r" /usr/bin/env -i HOME=/root TERM=dumb LANG=C.UTF-8 \
      PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
      bash -c "cd /work/quadsearch && $*"
  ' bash "$root" "$*"
}

# The CMake presets that the README and CI name, configured with the tests as deploy/test.sh does.
configure_presets() {
  in_root 'for p in release debug asan; do cmake --preset "$p" -DBUILD_TESTING=ON >/dev/null || exit 1; echo "configured $p"; done'
}

# The tools and modules that the tests and scripts call at run time, which no CMake step checks.
check_runtime_deps() {
  in_root 'python3 -c "import numpy, pytest, json, gzip, statistics; print(\"python3:\", numpy.__version__, pytest.__version__)" &&
           for t in ip tc gnuplot openssl pgrep; do command -v "$t" >/dev/null || { echo "not found: $t"; exit 1; }; done &&
           echo "tools: ip tc gnuplot openssl pgrep"'
}

# Every test that ran: a skip fails the full check, naming each skipped test and its reason.
no_skips() {
  local log="$logs/test.log"
  local skipped
  skipped=$(grep -E '^ *[0-9]+/[0-9]+ Test +#[0-9]+: .*\*\*\*Skipped' "$log" || true)
  grep -E 'tests passed|tests failed' "$log" | tail -n 1
  if [[ -n "$skipped" ]]; then
    echo "skipped tests (the full check runs every test):"
    echo "$skipped"
    grep -E '^skipped: ' "$log" || true
    return 1
  fi
}

step make-root make_root
step clone-head clone_head
if [[ "$mode" == quick ]]; then
  step setup in_root 'bash deploy/setup.sh'
  step configure-presets configure_presets
  step build-small-target in_root 'cmake --build --preset release -j"$(nproc)" --target qs_proto'
  step runtime-deps check_runtime_deps
else
  step run in_root 'bash deploy/run.sh'
  step test in_root 'bash deploy/test.sh'
  step no-skipped-tests no_skips
fi
echo "fresh-check ($mode): passed in $((SECONDS - start_all)) s"
rm -rf "$root" "$logs"
