#!/usr/bin/env bash
# The main job on the sample data: installs what is needed, builds, and runs `scincus analyze` on the
# synthetic sample trial in sample_data/, writing results.h5, index.html, figures and tables to
# out/sample/ (override with the first argument).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/sample}

scripts/setup.sh
scripts/build.sh
mkdir -p "$out"
build/apps/scincus analyze sample_data/trial.h5 --config sample_data/analysis.toml --out "$out"
echo "demo: report written to $out/index.html"
