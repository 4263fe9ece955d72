#!/usr/bin/env bash
# Installs a built sges into a fresh prefix, builds a user's project against it (tests/install: examples/
# through find_package(sges)) and runs what it built, the MuJoCo example on the installed models.
# Usage: scripts/check_install.sh BUILD_DIR WORK_DIR [COMPONENTS [MPIEXEC...]]
#   COMPONENTS: semicolon-separated (mujoco;mpi), those the build has; MPIEXEC: the command that starts ranks.
set -euo pipefail
build=$1
work=$2
components=${3:-}
shift $(($# < 3 ? $# : 3))
src=$(cd "$(dirname "$0")/.." && pwd)

# Runs a step with its output in a log, printed if the step fails.
logged() {
  local log=$1
  shift
  if ! "$@" > "$log" 2>&1; then
    cat "$log"
    echo "check_install: failed: $*" >&2
    exit 1
  fi
}

rm -rf "$work"
mkdir -p "$work"
logged "$work/install.log" cmake --install "$build" --prefix "$work/prefix"
logged "$work/configure.log" cmake -S "$src/tests/install" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DSGES_EXAMPLES="$src/examples" "-DSGES_COMPONENTS=$components"
logged "$work/build.log" cmake --build "$work/build" -j2
"$work/build/consumer_minimize"
if [[ ";$components;" == *";mujoco;"* ]]; then
  SGES_MODEL_DIR="$work/prefix/share/sges/models" "$work/build/consumer_train"
fi
if [[ ";$components;" == *";mpi;"* ]]; then
  "$@" -np 2 "$work/build/consumer_ranks"
fi
echo "check_install: the installed sges built and ran a user's project in $work"
