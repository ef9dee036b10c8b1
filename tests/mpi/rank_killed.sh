#!/bin/sh
# `MPIRUN -np 2 PLCBC solve PROBLEM -o LAW` with rank VICTIM killed (SIGKILL) two seconds into
# the solve: the run fails (non-zero status), mpirun names the rank that died, rank 0 (when it
# is not the victim) says that no law was written, and no law file - nor a temporary one -
# is left. PROBLEM must take well over two seconds (mass_spring_2m_n10: about a minute).
# Usage: rank_killed.sh MPIRUN PLCBC PROBLEM DIR VICTIM
mpirun=$1 plcbc=$2 problem=$3 dir=$4 victim=$5
rm -rf "$dir" && mkdir -p "$dir" || exit 1
OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "$mpirun" --oversubscribe -np 2 \
  "$plcbc" solve "$problem" -o "$dir/law.bin" --threads 1 >"$dir/out" 2>"$dir/err" &
launcher=$!
# The rank's process: the child of mpirun whose environment gives it rank VICTIM.
pid=
for _ in $(seq 100); do
  for child in $(pgrep -P "$launcher"); do
    tr '\0' '\n' <"/proc/$child/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$victim" &&
      pid=$child
  done
  [ -n "$pid" ] && break
  sleep 0.1
done
[ -n "$pid" ] || { kill "$launcher"; echo "FAIL: rank $victim did not start"; exit 1; }
sleep 2
kill -9 "$pid"
wait "$launcher"
status=$?
cat "$dir/err"
[ "$status" -ne 0 ] || { echo "FAIL: exit status 0 with rank $victim killed"; exit 1; }
grep -q "rank $victim .*exited on signal 9" "$dir/err" ||
  { echo "FAIL: mpirun does not name the rank that died"; exit 1; }
if [ "$victim" -ne 0 ]; then
  grep -q "no law written" "$dir/err" || { echo "FAIL: rank 0 does not say so"; exit 1; }
fi
left=$(ls -A "$dir" | grep -v -x -e out -e err)
[ -z "$left" ] || { echo "FAIL: left in $dir: $left"; exit 1; }
echo "OK: exit status $status, no law written"
