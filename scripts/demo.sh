#!/usr/bin/env bash
# The main job on the sample data: installs what is needed, builds, generates the synthetic sample
# trial from its recipe (sample_data/make_sample.sh: deterministic from a seed; its 2 s of lossless
# video are ~90 MB, so the recipe is shipped rather than the file), and runs `scincus analyze` on
# it with sample_data/analysis.toml. Results: results.h5, index.html, figures/ and tables/ in
# out/sample/ (or the folder given as the first argument).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/sample}

scripts/setup.sh
scripts/build.sh
[ -f sample_data/trial/trial.h5 ] || sample_data/make_sample.sh build/apps/scincus sample_data/trial
mkdir -p "$(dirname "$out")"
build/apps/scincus analyze sample_data/trial/trial.h5 --config sample_data/analysis.toml --out "$out"
echo "demo: report written to $out/index.html"
