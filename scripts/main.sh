#!/usr/bin/env bash
# Set-up (packages + build), then the main job on its built-in default.
# Usage: bash scripts/main.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
mkdir -p out
# Solve a shipped example explicitly, certify it against the online QP, evaluate one state.
./build/plcbc solve configs/double_integrator_n10.yaml -o out/double_integrator_n10.json
./build/plcbc verify out/double_integrator_n10.json --samples 10000
./build/plcbc eval out/double_integrator_n10.json --x "2.5,-1"
