#!/usr/bin/env bash
# Set-up (packages + build), then the main job on its built-in default: the pendulum study
# (Fig. 3a: DDPG, TD3, MPC, SP+DDPG, PLCBC, DPPO; M = 200 episodes of 200 steps; 5 seeds: with
# 2 the t-intervals (t = 12.7) cannot separate anything the 5-seed study separates), which
# prints its table and the paths of its figures and writes out/pendulum/REPORT.md.
# Interrupted? Run it again: finished runs are kept and the rest resume from their checkpoints.
# Usage: bash scripts/main.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
./build/plcbc reproduce pendulum --seeds 5 --out out/pendulum
