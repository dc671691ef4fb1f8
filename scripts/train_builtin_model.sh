#!/usr/bin/env bash
# Writes the GUI's built-in leaf diagnosis model, resources/diagnosis/sim_leaf_model.json:
# Gaussian naive Bayes on the Haralick features and whole-leaf colour features of simulated
# DSLR leaves (40 healthy and 40 infected plants, 2 leaves, 1 day, severities drawn from
# 0.05..1; cross-validated by plant: 92.5 % of plants, 93.1 % of images; temperature 15.8 fitted
# on those held-out plants, log loss 1.289 -> 0.147). It is right for the
# simulation only: a lab trains its own model from imaged plants ('phenoarm-cli train') and
# chooses it in Settings > Devices > Diagnosis model.
# Usage: scripts/train_builtin_model.sh [PATH/TO/phenoarm-cli]   (default build/bin/phenoarm-cli)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cli=${1:-$here/build/bin/phenoarm-cli}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$cli" simulate-leaves --out "$tmp/leaves" --count 40 --seed 7 --leaves 2 --days 1
"$cli" train --images "$tmp/leaves" --out "$here/resources/diagnosis/sim_leaf_model.json"
