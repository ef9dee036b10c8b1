#!/usr/bin/env bash
# Reference figure for plcbc's TD3: the CPU time of RLtools' standalone Pendulum TD3 example
# (src/rl/environments/pendulum/td3/cpu/standalone.cpp) with its OpenBLAS backend, one thread.
# Setting: Pendulum-v1 dynamics, 200-step episodes, 20,000 environment steps, batch 100, actor
# 64x64 and two 64x64 critics (ReLU), 100 uniform-random warm-up steps, exploration noise 0.1,
# evaluation of 10 episodes every 1,000 steps (part of the example, so part of the time).
# The settings are checked at compile time (static_assert) in a wrapper that includes the
# example unchanged; the replay buffer is the example's (10,000 transitions, RLtools' default).
# Prints one line per seed and a median line (CPU-s = user + sys, GNU time):
#   rltools_td3_pendulum seed=S steps=20000 cpu_s=... wall_s=... steps_per_cpu_s=... return=...
#   rltools_td3_pendulum seed=median steps=20000 cpu_s=... steps_per_cpu_s=... return=...
# return = the mean return of the evaluation at step 20,000 (10 episodes, deterministic actor).
# RLtools is NOT a dependency of plcbc: RLTOOLS_DIR is a checkout of github.com/rl-tools/rl-tools
# that you provide (the figures in the commit used 9acdf5c8); nothing is downloaded.
# Needs g++ (C++17), Debian's libopenblas-dev (for -lopenblas) and GNU time (/usr/bin/time).
# Usage: bash bench/rltools_td3.sh RLTOOLS_DIR [SEEDS]    (SEEDS default "0 1 2")
#   env CXX (default g++), RLTOOLS_CXXFLAGS (default "-O3"; e.g. "-O3 -march=native").
set -euo pipefail
if [ $# -lt 1 ]; then
  echo "usage: bash bench/rltools_td3.sh RLTOOLS_DIR [SEEDS]" >&2
  exit 2
fi
RLT=$(cd "$1" && pwd)
SEEDS=${2:-"0 1 2"}
SEEDS=${SEEDS//,/ }
CXX=${CXX:-g++}
CXXFLAGS=${RLTOOLS_CXXFLAGS:--O3}
SRC="$RLT/src/rl/environments/pendulum/td3/cpu/standalone.cpp"
[ -f "$SRC" ] || { echo "no $SRC (is $RLT an rl-tools checkout?)" >&2; exit 2; }
[ -x /usr/bin/time ] || { echo "needs GNU time (/usr/bin/time, Debian package time)" >&2; exit 2; }

TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
cat > "$TMP/bench.cpp" <<EOF
#include "$SRC"
// The setting this benchmark stands for; a different rl-tools version fails here, not silently.
using BENCH_P = LOOP_CORE_PARAMETERS;
using BENCH_TD3 = BENCH_P::TD3_PARAMETERS;
static_assert(BENCH_P::STEP_LIMIT * BENCH_P::N_ENVIRONMENTS == 20000, "20,000 env steps");
static_assert(BENCH_P::N_ENVIRONMENTS == 1, "one environment");
static_assert(BENCH_TD3::ACTOR_BATCH_SIZE == 100 && BENCH_TD3::CRITIC_BATCH_SIZE == 100, "batch 100");
static_assert(BENCH_P::ACTOR_NUM_LAYERS == 3 && BENCH_P::ACTOR_HIDDEN_DIM == 64, "actor 64x64");
static_assert(BENCH_P::CRITIC_NUM_LAYERS == 3 && BENCH_P::CRITIC_HIDDEN_DIM == 64, "critics 64x64");
static_assert(BENCH_P::N_WARMUP_STEPS == 100, "100 random warm-up steps");
static_assert(BENCH_P::EXPLORATION_NOISE == (T)0.1, "exploration noise 0.1");
static_assert(BENCH_TD3::CRITIC_TRAINING_INTERVAL == 1 && BENCH_TD3::ACTOR_TRAINING_INTERVAL == 2, "TD3 delays");
static_assert(ENVIRONMENT::EPISODE_STEP_LIMIT == 200, "200-step episodes");
using BENCH_PEN = PENDULUM_SPEC::PARAMETERS;
static_assert(BENCH_PEN::g == 10 && BENCH_PEN::dt == (T)0.05 && BENCH_PEN::max_torque == 2 &&
              BENCH_PEN::max_speed == 8 && BENCH_PEN::m == 1 && BENCH_PEN::l == 1, "Pendulum-v1");
EOF
# shellcheck disable=SC2086  # CXXFLAGS is a list of flags
"$CXX" -std=c++17 $CXXFLAGS -I"$RLT/include" -DRL_TOOLS_BACKEND_ENABLE_OPENBLAS \
  "$TMP/bench.cpp" -o "$TMP/td3" -lopenblas

export OPENBLAS_NUM_THREADS=1
: > "$TMP/rows.txt"
for s in $SEEDS; do
  /usr/bin/time -o "$TMP/time.txt" -f "%U %S %e" "$TMP/td3" "$s" > "$TMP/out.txt" 2> "$TMP/err.txt" \
    || { cat "$TMP/err.txt" >&2; exit 1; }
  read -r u sy wall < "$TMP/time.txt"
  evalline=$(grep 'Mean return:' "$TMP/out.txt" | tail -1 || true)
  [ -n "$evalline" ] || { echo "seed $s: no 'Mean return:' line in the example's output" >&2; exit 1; }
  ret=${evalline##*Mean return: }; ret=${ret%% *}
  last=${evalline#Step: }; last=${last%%/*}
  [ "$last" = 20000 ] || echo "warning: seed $s: last evaluation at step $last, not 20000" >&2
  awk -v s="$s" -v u="$u" -v sy="$sy" -v w="$wall" -v r="$ret" 'BEGIN{c=u+sy;
    printf "rltools_td3_pendulum seed=%s steps=20000 cpu_s=%.2f wall_s=%.2f steps_per_cpu_s=%.0f return=%s\n",
      s, c, w, 20000/c, r}' | tee -a "$TMP/rows.txt"
done
# Median of each column over the seeds (mean of the middle two for an even count).
awk '
  function med(a, n,   i, j, t) { for (i = 2; i <= n; i++) { t = a[i]; for (j = i - 1; j >= 1 && a[j] > t; j--) a[j+1] = a[j]; a[j+1] = t }
                                  return n % 2 ? a[(n+1)/2] : (a[n/2] + a[n/2+1]) / 2 }
  { for (k = 2; k <= NF; k++) { split($k, kv, "="); v[kv[1], NR] = kv[2] } }
  END { for (i = 1; i <= NR; i++) { c[i] = v["cpu_s", i]; r[i] = v["return", i] }
        mc = med(c, NR); mr = med(r, NR)
        printf "rltools_td3_pendulum seed=median steps=20000 cpu_s=%.2f steps_per_cpu_s=%.0f return=%.1f (%d seeds)\n", mc, 20000/mc, mr, NR }
' "$TMP/rows.txt"
