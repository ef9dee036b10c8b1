#!/bin/sh
# PROGRAM (plcbc built without MPI) under `MPIRUN --oversubscribe -np 2` exits 2 and says so.
# Usage: refused_under_mpirun.sh MPIRUN PROGRAM [ARGS...]
mpirun=$1
shift
out=$(OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "$mpirun" --oversubscribe -np 2 "$@" 2>&1)
status=$?
echo "$out"
[ "$status" -eq 2 ] || { echo "FAIL: exit status $status, expected 2"; exit 1; }
echo "$out" | grep -q "built without MPI" || { echo "FAIL: no 'built without MPI' message"; exit 1; }
