#!/usr/bin/env bash
# Configures and builds scincus. Usage: scripts/build.sh [--sanitize] [--no-bench]
#   default:    Release build in build/
#   --sanitize: AddressSanitizer + UndefinedBehaviorSanitizer build in build-asan/ (no benchmarks)
set -euo pipefail
cd "$(dirname "$0")/.."

build_dir=build
options=(-DCMAKE_BUILD_TYPE=Release -DSCINCUS_BUILD_TESTS=ON -DSCINCUS_BUILD_BENCH=ON)
for argument in "$@"; do
  case "$argument" in
    --sanitize)
      build_dir=build-asan
      options=(-DCMAKE_BUILD_TYPE=Debug -DSCINCUS_SANITIZE=ON -DSCINCUS_BUILD_TESTS=ON
               -DSCINCUS_BUILD_BENCH=OFF) ;;
    --no-bench) options+=(-DSCINCUS_BUILD_BENCH=OFF) ;;
    *) echo "build.sh: unknown option '$argument'" >&2; exit 2 ;;
  esac
done

generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
# ccache makes the second configuration (and a rebuild after a small change) cheap.
# CCACHE_BASEDIR makes paths relative, so a fresh clone in another folder reuses the cache.
if command -v ccache >/dev/null 2>&1; then
  options+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="$PWD"
  export CCACHE_NOHASHDIR=1  # -g builds too: the build folder's path does not enter the hash
fi
if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  cmake -S . -B "$build_dir" "${generator[@]}" "${options[@]}" >/dev/null
else
  cmake -S . -B "$build_dir" "${options[@]}" >/dev/null
fi
# SCINCUS_TARGETS (space-separated) builds only those targets.
targets=()
[ -n "${SCINCUS_TARGETS:-}" ] && targets=(--target ${SCINCUS_TARGETS})
cmake --build "$build_dir" --parallel "$(nproc)" "${targets[@]}"
