#!/usr/bin/env bash
# Installs the Debian packages scincus needs to build, test and draw figures. Idempotent: packages
# already present are skipped, so a second run is quick and quiet. Must run as root (or via sudo).
set -euo pipefail

packages=(
  build-essential cmake pkg-config ninja-build ccache clang-format
  libopencv-dev libeigen3-dev libfftw3-dev libceres-dev
  libhdf5-dev libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev libtomlplusplus-dev libspdlog-dev libfmt-dev
  nlohmann-json3-dev gnuplot-nox lammps
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

as_root=()
[ "$(id -u)" -eq 0 ] || as_root=(sudo)
export DEBIAN_FRONTEND=noninteractive
log=$(mktemp)
if ! "${as_root[@]}" apt-get update -qq -o DPkg::Lock::Timeout=600 >"$log" 2>&1; then
  cat "$log" >&2; echo "setup: apt-get update failed" >&2; exit 1
fi
if ! "${as_root[@]}" apt-get install -y -qq -o DPkg::Lock::Timeout=600 --no-install-recommends "${missing[@]}" >"$log" 2>&1; then
  cat "$log" >&2
  # Name the package that failed, so the user knows what to fix.
  for p in "${missing[@]}"; do
    "${as_root[@]}" apt-get install -y -qq -o DPkg::Lock::Timeout=600 --no-install-recommends "$p" >/dev/null 2>&1 ||
      echo "setup: could not install Debian package '$p'" >&2
  done
  exit 1
fi
rm -f "$log"
echo "setup: installed ${missing[*]}"
