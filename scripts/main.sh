#!/usr/bin/env bash
# Set-up (packages + build), then the main job on its built-in default: the pendulum study
# (Fig. 3a: DDPG, MPC, SP+DDPG, PLCBC, DPPO; M = 200 episodes of 200 steps; 2 seeds), which
# prints its table and the paths of its figures and writes out/pendulum/REPORT.md.
# Interrupted? Run it again: finished runs are kept and the rest resume from their checkpoints.
# Usage: bash scripts/main.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
./build/plcbc reproduce pendulum --seeds 2 --out out/pendulum
