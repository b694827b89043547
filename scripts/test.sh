#!/usr/bin/env bash
# The whole test suite from nothing: installs the Debian packages, builds, runs every test.
# Usage: scripts/test.sh [--sanitize]
#   (none)      Release build in build/, every suite through CTest
#   --sanitize  ASan + UBSan (leak detection on) build in build-asan/, every suite through CTest
set -euo pipefail
cd "$(dirname "$0")/.."

mode=${1:-}
scripts/setup.sh --for-tests
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
case "$mode" in
  "")
    scripts/build.sh
    ctest --test-dir build --output-on-failure --parallel "$(nproc)" --timeout 900 ;;
  --sanitize)
    scripts/build.sh --sanitize
    ctest --test-dir build-asan --output-on-failure --parallel "$(nproc)" --timeout 1800 ;;
  *) echo "test.sh: unknown option '$mode'" >&2; exit 2 ;;
esac
