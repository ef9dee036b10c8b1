#!/bin/sh
# Time per call of a `plcbc deploy` header's PREFIX_control (state map, locator, h or the actor,
# clip and the safety filter when the header holds it): compiles a driver with
# cc -std=c99 -O2, calls PREFIX_control on CALLS float32 observations, each timed with
# clock_gettime (its own cost, ~20 ns, included), and prints the median, 99th and 99.9th
# percentiles and the maximum in microseconds (the maximum is the machine's scheduling more
# than the header's work).
# Usage: bench/deploy_call_time.sh HEADER PREFIX pendulum|quadcopter [CALLS=200000]
# Observations: pendulum (cos th, sin th, thdot), th uniform over two turns, thdot uniform in
# [-8, 8] (what the env reaches); quadcopter: the 12 tracking errors uniform in +-0.5
# (components 0-2 and 6-8) and +-0.3 (3-5 and 9-11), inside the law's parameter box.
set -e
header=$(realpath "$1"); prefix=$2; env=$3; calls=${4:-200000}
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
cat > "$dir/main.c" <<C
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "$header"
static int cmp(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}
static double uniform(double lo, double hi) { return lo + (hi - lo) * (rand() / (RAND_MAX + 1.0)); }
int main(void) {
  const int n = $calls;
  double *t = malloc(sizeof(double) * n), obs[64], u[64], sink = 0.0;
  int i, j;
  srand(1);
  for (i = 0; i < n; ++i) {
    struct timespec a, b;
    if ($( [ "$env" = pendulum ] && echo 1 || echo 0 )) {
      const double th = uniform(-6.283185307179586, 6.283185307179586);
      obs[0] = (float)cos(th); obs[1] = (float)sin(th); obs[2] = (float)uniform(-8.0, 8.0);
    } else {
      for (j = 0; j < 12; ++j) obs[j] = uniform(-1, 1) * ((j % 6) < 3 ? 0.5 : 0.3);
    }
    clock_gettime(CLOCK_MONOTONIC, &a);
    ${prefix}_control(obs, u);
    clock_gettime(CLOCK_MONOTONIC, &b);
    sink += u[0];
    t[i] = (b.tv_sec - a.tv_sec) * 1e6 + (b.tv_nsec - a.tv_nsec) * 1e-3;
  }
  qsort(t, n, sizeof(double), cmp);
  printf("calls %d: median %.3f us, p99 %.3f us, p99.9 %.3f us, max %.1f us (sink %g)\n", n,
         t[n / 2], t[(int)(n * 0.99)], t[(int)(n * 0.999)], t[n - 1], sink);
  return 0;
}
C
cc -std=c99 -O2 -o "$dir/main" "$dir/main.c" -lm
"$dir/main"
